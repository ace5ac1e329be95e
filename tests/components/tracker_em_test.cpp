// EM estimation of the tracker's Kalman noise (seed 003 section 2.5): recovers known q and R from
// trajectories simulated with the tracker's own model, never lowers the likelihood, and refuses
// malformed input.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/tracker/core/em.hpp"

namespace ptg::tracking {
namespace {

constexpr std::int64_t kFramePeriodNs = 33'333'333;  // 30 Hz

// The truth the simulations draw from: q = 0.5 m^2/s^3, R with 5 cm and 8 cm deviations and
// correlation 0.3 (an oblique camera smears the floor position along its line of sight).
NoiseModel truth_model() {
  constexpr double kSigmaX = 0.05;
  constexpr double kSigmaY = 0.08;
  constexpr double kCorrelation = 0.3;
  NoiseModel truth;
  truth.accel_density = 0.5;
  truth.measurement_cov << kSigmaX * kSigmaX, kCorrelation * kSigmaX * kSigmaY,
      kCorrelation * kSigmaX * kSigmaY, kSigmaY * kSigmaY;
  return truth;
}

// People walking under the model, written independently of em.cpp: each axis's (position,
// velocity) picks up N(0, q [[dt^3/3, dt^2/2], [dt^2/2, dt]]) per step; measurements add
// N(0, R). Stamps are 30 Hz with +-3 ms jitter, and each frame is dropped with probability
// `drop_probability`, so dt varies from ~30 ms to several periods.
std::vector<Trajectory> simulate(const NoiseModel& truth, int count, int samples,
                                 std::uint32_t seed, double drop_probability = 0.2) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_int_distribution<std::int64_t> jitter_ns(-3'000'000, 3'000'000);
  // Draws in a fixed order: function arguments are evaluated in an unspecified order (GCC and
  // Clang differ), so Vector2d(normal(rng), normal(rng)) would give compiler-dependent data.
  const auto draw = [&rng](auto& distribution) {
    const double first = distribution(rng);
    const double second = distribution(rng);
    return Eigen::Vector2d(first, second);
  };
  const Eigen::Matrix2d measurement_chol = truth.measurement_cov.llt().matrixL();

  std::vector<Trajectory> trajectories(static_cast<std::size_t>(count));
  for (int t = 0; t < count; ++t) {
    Trajectory& trajectory = trajectories[static_cast<std::size_t>(t)];
    Eigen::Vector2d position = 10.0 * draw(uniform) - Eigen::Vector2d(5.0, 5.0);
    Eigen::Vector2d velocity = draw(normal);
    const std::int64_t start_ns = 1'700'000'000'000'000'000 + t * 1'000'000'000'000LL;
    std::int64_t frame = 0;
    std::int64_t previous_ns = 0;
    for (int k = 0; k < samples; ++k) {
      if (k > 0) {
        ++frame;
        while (uniform(rng) < drop_probability) ++frame;
      }
      const std::int64_t stamp_ns = start_ns + frame * kFramePeriodNs + jitter_ns(rng);
      if (k > 0) {
        const double dt = static_cast<double>(stamp_ns - previous_ns) * 1e-9;
        Eigen::Matrix2d axis_cov;
        axis_cov << dt * dt * dt / 3.0, dt * dt / 2.0, dt * dt / 2.0, dt;
        const Eigen::Matrix2d axis_chol = (truth.accel_density * axis_cov).llt().matrixL();
        for (int axis = 0; axis < 2; ++axis) {
          const Eigen::Vector2d noise = axis_chol * draw(normal);
          position(axis) += velocity(axis) * dt + noise(0);
          velocity(axis) += noise(1);
        }
      }
      previous_ns = stamp_ns;
      trajectory.stamps_ns.push_back(stamp_ns);
      trajectory.positions.push_back(position + measurement_chol * draw(normal));
    }
  }
  return trajectories;
}

double relative_error(double estimate, double truth) {
  return std::abs(estimate - truth) / truth;
}

double correlation(const Eigen::Matrix2d& cov) {
  return cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1));
}

// 20 people x 300 samples (about 12 s each at 30 Hz with drops): enough for 10-15% bounds.
const std::vector<Trajectory>& large_set() {
  static const std::vector<Trajectory> trajectories = simulate(truth_model(), 20, 300, 20240603);
  return trajectories;
}

TEST(TrackerEm, RecoversKnownNoiseFromIdentityStart) {
  const NoiseModel truth = truth_model();
  const EmResult result = estimate_noise(large_set(), EmOptions{});
  ASSERT_TRUE(result.converged) << result.iterations << " iterations";
  EXPECT_EQ(result.samples, 20u * 300u);
  EXPECT_EQ(result.skipped_trajectories, 0u);
  const Eigen::Matrix2d& r = result.model.measurement_cov;
  std::cout << "q " << result.model.accel_density << " (truth " << truth.accel_density
            << "), sigma_x " << std::sqrt(r(0, 0)) << ", sigma_y " << std::sqrt(r(1, 1))
            << ", correlation " << correlation(r) << ", " << result.iterations << " iterations\n";
  // q is the harder parameter (and the default tolerance stops EM a few per cent short of its
  // maximum-likelihood value along q), so it gets the wider bound.
  EXPECT_LT(relative_error(result.model.accel_density, truth.accel_density), 0.15);
  EXPECT_LT(relative_error(r(0, 0), truth.measurement_cov(0, 0)), 0.10);
  EXPECT_LT(relative_error(r(1, 1), truth.measurement_cov(1, 1)), 0.10);
  EXPECT_NEAR(correlation(r), correlation(truth.measurement_cov), 0.05);
  EXPECT_DOUBLE_EQ(r(0, 1), r(1, 0));
}

// The straightforward 4-state Kalman filter's log-likelihood, written here independently of
// em.cpp (which splits the floor into R's eigenbasis): the two must agree for a correlated R.
double four_state_log_likelihood(const std::vector<Trajectory>& trajectories,
                                 const NoiseModel& model, const StartPrior& prior) {
  using Matrix4 = Eigen::Matrix4d;
  using Vector4 = Eigen::Vector4d;
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h(0, 0) = h(1, 1) = 1.0;
  double total = 0.0;
  for (const Trajectory& trajectory : trajectories) {
    if (trajectory.positions.size() < kMinimumTrajectorySamples) continue;
    Vector4 x(trajectory.positions[0].x(), trajectory.positions[0].y(), 0.0, 0.0);
    const double pos_var = prior.position_std * prior.position_std;
    const double vel_var = prior.velocity_std * prior.velocity_std;
    Matrix4 p = Vector4(pos_var, pos_var, vel_var, vel_var).asDiagonal();
    for (std::size_t k = 0; k < trajectory.positions.size(); ++k) {
      if (k > 0) {
        const double dt =
            static_cast<double>(trajectory.stamps_ns[k] - trajectory.stamps_ns[k - 1]) * 1e-9;
        Matrix4 f = Matrix4::Identity();
        f(0, 2) = f(1, 3) = dt;
        Matrix4 q = Matrix4::Zero();
        for (int axis = 0; axis < 2; ++axis) {
          q(axis, axis) = dt * dt * dt / 3.0;
          q(axis, axis + 2) = q(axis + 2, axis) = dt * dt / 2.0;
          q(axis + 2, axis + 2) = dt;
        }
        x = f * x;
        p = f * p * f.transpose() + model.accel_density * q;
      }
      const Eigen::Matrix2d s = h * p * h.transpose() + model.measurement_cov;
      const Eigen::Vector2d innovation = trajectory.positions[k] - h * x;
      const Eigen::Matrix<double, 4, 2> gain = p * h.transpose() * s.inverse();
      x += gain * innovation;
      p = (Matrix4::Identity() - gain * h) * p;
      total += -0.5 * (2.0 * std::log(2.0 * std::numbers::pi) + std::log(s.determinant()) +
                       innovation.dot(s.inverse() * innovation));
    }
  }
  return total;
}

TEST(TrackerEm, LogLikelihoodMatchesAFourStateFilter) {
  // Lengths 50, 3 (the shortest used) and 120, in that order, so buffers grow and shrink.
  std::vector<Trajectory> trajectories = simulate(truth_model(), 1, 50, 23);
  for (const int length : {3, 120}) {
    trajectories.push_back(simulate(truth_model(), 1, length, 29 + length).front());
  }
  trajectories.push_back(Trajectory{});  // skipped by both
  const StartPrior prior{0.5, 2.0};
  NoiseModel strongly_correlated{0.8, Eigen::Matrix2d::Zero()};
  strongly_correlated.measurement_cov << 0.004, -0.003, -0.003, 0.009;
  const std::vector<NoiseModel> models{truth_model(), strongly_correlated,
                                       NoiseModel{1.0, Eigen::Matrix2d::Identity()}};
  for (const NoiseModel& model : models) {
    const double reference = four_state_log_likelihood(trajectories, model, prior);
    EXPECT_NEAR(log_likelihood(trajectories, model, prior), reference, 1e-9 * std::abs(reference));
  }
  EmOptions options;
  options.max_iterations = 1;
  EXPECT_EQ(estimate_noise(trajectories, options).samples, 50u + 3u + 120u);
}

TEST(TrackerEm, LogLikelihoodNeverDecreases) {
  const std::vector<Trajectory> trajectories = simulate(truth_model(), 6, 200, 7);
  EmOptions options;
  options.tolerance = 0.0;  // run every iteration: the property must hold all the way
  options.max_iterations = 60;
  const EmResult result = estimate_noise(trajectories, options);
  ASSERT_EQ(result.iterations, 60);
  EXPECT_FALSE(result.converged);
  ASSERT_EQ(result.log_likelihood.size(), 61u);
  for (std::size_t i = 1; i < result.log_likelihood.size(); ++i) {
    const double previous = result.log_likelihood[i - 1];
    EXPECT_GE(result.log_likelihood[i], previous - 1e-9 * std::abs(previous)) << "iteration " << i;
  }
  // From identity the first iterations must climb a long way, not merely not fall.
  EXPECT_GT(result.log_likelihood.back(), result.log_likelihood.front() + 1000.0);
  // The last entry is the returned model's, as the public log_likelihood computes it.
  EXPECT_NEAR(result.log_likelihood.back(), log_likelihood(trajectories, result.model),
              1e-9 * std::abs(result.log_likelihood.back()));
}

TEST(TrackerEm, DifferentStartsConvergeToTheSameEstimate) {
  const std::vector<Trajectory> trajectories = simulate(truth_model(), 6, 200, 11);
  std::vector<NoiseModel> starts(3);
  starts[0] = NoiseModel{1.0, Eigen::Matrix2d::Identity()};
  starts[1] = NoiseModel{0.01, 1e-4 * Eigen::Matrix2d::Identity()};
  starts[2].accel_density = 20.0;
  starts[2].measurement_cov << 0.5, -0.05, -0.05, 0.02;
  std::vector<NoiseModel> estimates;
  for (const NoiseModel& start : starts) {
    EmOptions options;
    options.initial = start;
    options.tolerance = 1e-10;
    options.max_iterations = 1000;
    const EmResult result = estimate_noise(trajectories, options);
    ASSERT_TRUE(result.converged) << "start q " << start.accel_density;
    estimates.push_back(result.model);
  }
  for (std::size_t i = 1; i < estimates.size(); ++i) {
    EXPECT_LT(relative_error(estimates[i].accel_density, estimates[0].accel_density), 0.01);
    for (int e = 0; e < 4; ++e) {
      EXPECT_NEAR(estimates[i].measurement_cov(e), estimates[0].measurement_cov(e),
                  0.01 * estimates[0].measurement_cov.diagonal().minCoeff())
          << "start " << i << ", entry " << e;
    }
  }
}

// EM's fixed point is a stationary point of the likelihood, so with an E-step and an M-step
// that agree with each other, nudging any estimated parameter must not raise the likelihood.
TEST(TrackerEm, EstimateIsALocalMaximumOfTheLikelihood) {
  const std::vector<Trajectory> trajectories = simulate(truth_model(), 6, 200, 5);
  EmOptions options;
  options.tolerance = 1e-10;
  options.max_iterations = 1000;
  const EmResult result = estimate_noise(trajectories, options);
  ASSERT_TRUE(result.converged);
  const double best = log_likelihood(trajectories, result.model);
  for (const double factor : {0.97, 1.03}) {
    NoiseModel q_nudged = result.model;
    q_nudged.accel_density *= factor;
    EXPECT_LT(log_likelihood(trajectories, q_nudged), best) << "q x " << factor;
    for (int entry = 0; entry < 3; ++entry) {  // R(0,0), R(1,1), R(0,1) = R(1,0)
      NoiseModel r_nudged = result.model;
      Eigen::Matrix2d& r = r_nudged.measurement_cov;
      if (entry < 2) {
        r(entry, entry) *= factor;
      } else {
        r(0, 1) = r(1, 0) = r(0, 1) + (factor - 1.0) * std::sqrt(r(0, 0) * r(1, 1));
      }
      EXPECT_LT(log_likelihood(trajectories, r_nudged), best)
          << "R entry " << entry << " x " << factor;
    }
  }
}

TEST(TrackerEm, ProgressCallbackSeesEveryIteration) {
  const std::vector<Trajectory> trajectories = simulate(truth_model(), 3, 100, 3);
  std::vector<int> iterations_seen;
  std::vector<double> values_seen;
  EmOptions options;
  options.max_iterations = 15;
  options.on_iteration = [&](int iteration, double value) {
    iterations_seen.push_back(iteration);
    values_seen.push_back(value);
  };
  const EmResult result = estimate_noise(trajectories, options);
  ASSERT_EQ(iterations_seen.size(), static_cast<std::size_t>(result.iterations));
  for (std::size_t i = 0; i < iterations_seen.size(); ++i) {
    EXPECT_EQ(iterations_seen[i], static_cast<int>(i) + 1);
    EXPECT_EQ(values_seen[i], result.log_likelihood[i + 1]);
  }
}

TEST(TrackerEm, ZeroIterationsKeepsTheInitialModel) {
  const std::vector<Trajectory> trajectories = simulate(truth_model(), 2, 50, 9);
  EmOptions options;
  options.max_iterations = 0;
  options.initial.accel_density = 2.5;
  const EmResult result = estimate_noise(trajectories, options);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_FALSE(result.converged);
  EXPECT_EQ(result.model.accel_density, 2.5);
  EXPECT_EQ(result.model.measurement_cov, Eigen::Matrix2d::Identity());
  ASSERT_EQ(result.log_likelihood.size(), 1u);
  EXPECT_DOUBLE_EQ(result.log_likelihood[0], log_likelihood(trajectories, options.initial));
  EXPECT_EQ(result.samples, 100u);
}

TEST(TrackerEm, SingleShortTrajectoryIsSkippedAndReported) {
  Trajectory short_one;
  short_one.stamps_ns = {0, kFramePeriodNs};
  short_one.positions = {Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(1.05, 2.0)};
  const EmResult result = estimate_noise({short_one}, EmOptions{});
  EXPECT_EQ(result.skipped_trajectories, 1u);
  EXPECT_EQ(result.samples, 0u);
  EXPECT_EQ(result.iterations, 0);
  EXPECT_FALSE(result.converged);
  EXPECT_TRUE(result.log_likelihood.empty());
  EXPECT_EQ(result.model.accel_density, EmOptions{}.initial.accel_density);
  EXPECT_EQ(result.model.measurement_cov, Eigen::Matrix2d::Identity());
}

TEST(TrackerEm, ShortTrajectoriesAmongLongOnesAreSkipped) {
  std::vector<Trajectory> trajectories = simulate(truth_model(), 2, 80, 13);
  const std::vector<Trajectory> only_long = trajectories;
  trajectories.insert(trajectories.begin() + 1, Trajectory{});  // empty
  Trajectory two_samples;
  two_samples.stamps_ns = {5, 6};
  two_samples.positions = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(50.0, -50.0)};
  trajectories.push_back(two_samples);
  EmOptions options;
  options.max_iterations = 10;
  const EmResult with_short = estimate_noise(trajectories, options);
  const EmResult without = estimate_noise(only_long, options);
  EXPECT_EQ(with_short.skipped_trajectories, 2u);
  EXPECT_EQ(with_short.samples, 160u);
  // Skipped means no influence at all: the wild two-sample jump changes nothing.
  EXPECT_EQ(with_short.model.accel_density, without.model.accel_density);
  EXPECT_EQ(with_short.model.measurement_cov, without.model.measurement_cov);
}

std::string invalid_argument_message(const std::vector<Trajectory>& trajectories) {
  try {
    (void)estimate_noise(trajectories, EmOptions{});
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  ADD_FAILURE() << "no std::invalid_argument";
  return {};
}

TEST(TrackerEm, MalformedTrajectoriesNameTheirTrajectoryAndSample) {
  const std::vector<Trajectory> good = simulate(truth_model(), 2, 10, 17);

  std::vector<Trajectory> repeated_stamp = good;
  repeated_stamp[1].stamps_ns[2] = repeated_stamp[1].stamps_ns[1];
  std::string message = invalid_argument_message(repeated_stamp);
  EXPECT_NE(message.find("trajectory 1, sample 2"), std::string::npos) << message;

  std::vector<Trajectory> backwards = good;
  backwards[0].stamps_ns[5] = backwards[0].stamps_ns[4] - 1;
  message = invalid_argument_message(backwards);
  EXPECT_NE(message.find("trajectory 0, sample 5"), std::string::npos) << message;

  std::vector<Trajectory> not_a_number = good;
  not_a_number[1].positions[7].y() = std::numeric_limits<double>::quiet_NaN();
  message = invalid_argument_message(not_a_number);
  EXPECT_NE(message.find("trajectory 1, sample 7"), std::string::npos) << message;

  std::vector<Trajectory> infinite = good;
  infinite[0].positions[0].x() = std::numeric_limits<double>::infinity();
  message = invalid_argument_message(infinite);
  EXPECT_NE(message.find("trajectory 0, sample 0"), std::string::npos) << message;

  std::vector<Trajectory> mismatched = good;
  mismatched[1].positions.pop_back();
  message = invalid_argument_message(mismatched);
  EXPECT_NE(message.find("trajectory 1"), std::string::npos) << message;

  // A malformed short trajectory is still an error, not silently skipped.
  Trajectory short_bad;
  short_bad.stamps_ns = {10, 10};
  short_bad.positions = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  message = invalid_argument_message({good[0], short_bad});
  EXPECT_NE(message.find("trajectory 1, sample 1"), std::string::npos) << message;
}

TEST(TrackerEm, InvalidOptionsAreRefused) {
  const std::vector<Trajectory> trajectories = simulate(truth_model(), 1, 10, 19);
  const auto refused = [&](const EmOptions& options) {
    EXPECT_THROW((void)estimate_noise(trajectories, options), std::invalid_argument);
  };
  EmOptions options;
  options.initial.accel_density = 0.0;
  refused(options);
  options = EmOptions{};
  options.initial.accel_density = std::numeric_limits<double>::quiet_NaN();
  refused(options);
  options = EmOptions{};
  options.initial.measurement_cov << 1.0, 2.0, 2.0, 1.0;  // indefinite
  refused(options);
  options = EmOptions{};
  options.initial.measurement_cov << 1.0, 0.1, 0.0, 1.0;  // not symmetric
  refused(options);
  options = EmOptions{};
  options.max_iterations = -1;
  refused(options);
  options = EmOptions{};
  options.tolerance = -1e-3;
  refused(options);
  options = EmOptions{};
  options.start_prior.velocity_std = 0.0;
  refused(options);
  EXPECT_THROW((void)log_likelihood(trajectories, NoiseModel{-1.0, Eigen::Matrix2d::Identity()}),
               std::invalid_argument);
}

}  // namespace
}  // namespace ptg::tracking
