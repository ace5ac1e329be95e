// Expectation-maximisation (EM) estimate of the tracker's Kalman noise: the white-noise
// acceleration density q behind Q(dt) and the measurement covariance R, learnt from recorded
// trajectories (seed 003 section 2.5). Plain C++ and Eigen, so a CLI or a test can run it offline.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace ptg::tracking {

// The model, the same as the tracker's. State (x, y, vx, vy): floor position in metres and
// velocity in m/s. Between stamps dt seconds apart the state moves at constant velocity,
// F(dt) = [[1,0,dt,0],[0,1,0,dt],[0,0,1,0],[0,0,0,1]], and picks up process noise from
// continuous white-noise acceleration of spectral density q (m^2/s^3), independent per axis:
// Q_axis(dt) = q * [[dt^3/3, dt^2/2], [dt^2/2, dt]]. A measurement is z = (x, y) + v, v ~ N(0, R).

// One person's measured floor positions, at strictly increasing stamps (nanoseconds; gaps of any
// length are fine: cameras drop frames).
struct Trajectory {
  std::vector<std::int64_t> stamps_ns;
  std::vector<Eigen::Vector2d> positions;  // metres, one per stamp
};

// What EM estimates: Q(dt) follows from accel_density as above; R is used as is.
struct NoiseModel {
  double accel_density = 1.0;                                     // q, m^2/s^3
  Eigen::Matrix2d measurement_cov = Eigen::Matrix2d::Identity();  // R, m^2, symmetric
};

// Where the filter starts each trajectory. The data say nothing about a person before their first
// measurement, so the prior is wide: centred on the first measured position with velocity 0, and
// standard deviations well above the measurement noise (a few cm) and a walking speed (1.4 m/s).
// It is part of the model whose likelihood EM maximises, and it is held fixed (not estimated).
struct StartPrior {
  double position_std = 1.0;  // metres
  double velocity_std = 3.0;  // m/s
};

// Trajectories with fewer samples than this give EM no transition pair to smooth across and are
// skipped (and counted in EmResult::skipped_trajectories).
inline constexpr std::size_t kMinimumTrajectorySamples = 3;

struct EmOptions {
  int max_iterations = 100;
  // Stop when |L_i - L_{i-1}| / max(|L_{i-1}|, 1) falls below this (L: log-likelihood). The
  // max(., 1) keeps a log-likelihood near zero from demanding an impossible absolute change.
  // EM converges linearly and slowest along q: at 1e-6, q can still be a few per cent above the
  // maximum-likelihood value (R is settled long before); 1e-9 costs about twice the iterations.
  double tolerance = 1e-6;
  // Seed 003 section 2.5 step 1 starts Q and R at identity: q = 1, R = I.
  NoiseModel initial{1.0, Eigen::Matrix2d::Identity()};
  StartPrior start_prior{};
  // Called after every iteration with its number (1-based) and the log-likelihood of the model
  // that iteration produced, e.g. for a CLI's progress line. May be empty.
  std::function<void(int iteration, double log_likelihood)> on_iteration;
};

struct EmResult {
  NoiseModel model;  // after the last iteration (options.initial if no iteration ran)
  int iterations = 0;
  bool converged = false;  // the tolerance was met within max_iterations
  // log_likelihood[0] is of options.initial, log_likelihood[i] of the model after iteration i;
  // so iterations + 1 entries, and back() belongs to `model`. EM never lets it decrease.
  // Empty when no trajectory was long enough.
  std::vector<double> log_likelihood;
  std::size_t samples = 0;               // measurements in the trajectories used
  std::size_t skipped_trajectories = 0;  // shorter than kMinimumTrajectorySamples
};

// Runs EM (Shumway & Stoffer 1982) over all trajectories together: one q and one R for everyone.
// E-step: Kalman filter and Rauch-Tung-Striebel smoother, with lag-one cross covariances, on each
// trajectory; M-step: the closed-form maximisers of q and R.
// Throws std::invalid_argument for malformed input (naming the trajectory and sample index) or
// options (non-positive q, R not symmetric positive definite, negative limits), and
// std::runtime_error if a covariance turns numerically singular. When every trajectory is too
// short the result keeps options.initial, with no iterations and converged == false.
EmResult estimate_noise(const std::vector<Trajectory>& trajectories, const EmOptions& options);

// The log-likelihood of `model` for the trajectories (the Kalman filter's innovations: natural
// log, in the units above), skipping the same short trajectories estimate_noise skips. Lets a
// caller compare a hand-tuned model against the estimate on held-out data.
double log_likelihood(const std::vector<Trajectory>& trajectories, const NoiseModel& model,
                      const StartPrior& start_prior = {});

}  // namespace ptg::tracking
