#include "components/tracker/core/em.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace ptg::tracking {
namespace {

using Vector2 = Eigen::Vector2d;
using Matrix2 = Eigen::Matrix2d;

constexpr double kSecondsPerNanosecond = 1e-9;

double seconds_between(std::int64_t earlier_ns, std::int64_t later_ns) {
  return static_cast<double>(later_ns - earlier_ns) * kSecondsPerNanosecond;
}

// Why the E-step runs two 2-state filters and not one 4-state filter: F(dt), Q(dt) = q B(dt) and
// the start prior treat the two floor axes alike and independently; only R couples them. With
// R = U D U^T (U orthogonal, D diagonal), rotating every measurement and state by U^T leaves F,
// Q and the prior as they are and makes R diagonal, so in R's eigenbasis the axes are two
// independent problems, each with state (position, velocity) and a scalar measurement. The
// rotation has unit Jacobian, so the log-likelihood is the same; the axes' posteriors are
// independent, which gives the cross terms of E[(z - Hx)(z - Hx)^T]; and trace(B^{-1} E[ww^T])
// does not change under the rotation because B acts as the identity across axes. So the E-step
// below is exact, and a quarter of the arithmetic of the 4-state form.
struct Eigenbasis {
  Matrix2 axes;       // U: column a is floor axis a of the eigenbasis
  Vector2 variances;  // D: the measurement variance along each
};

Eigenbasis eigenbasis(const Matrix2& measurement_cov) {
  const Eigen::SelfAdjointEigenSolver<Matrix2> solver(measurement_cov);
  return {solver.eigenvectors(), solver.eigenvalues()};
}

// The per-axis algebra below is written out in scalars on purpose. Every quantity is a 2x2
// matrix or a 2-vector, and under the sanitizer build (ASan + UBSan) Eigen's expression templates
// for such sizes are not inlined: the same E-step written with Eigen::Matrix2d ran ~50x slower
// (5.5 s against 0.11 s for the 20 x 300 sample test at -O1). The formulas are the textbook
// ones, each named where it is computed.

// A symmetric covariance of one axis's (position, velocity).
struct AxisCov {
  double pp = 0.0;  // Var(position)
  double pv = 0.0;  // Cov(position, velocity)
  double vv = 0.0;  // Var(velocity)
};

// A Gaussian estimate of one axis's (position, velocity).
struct AxisEstimate {
  double position = 0.0;
  double velocity = 0.0;
  AxisCov cov;
};

// A general 2x2 matrix (the smoother gain and the lag-one cross covariance are not symmetric).
struct Matrix2x2 {
  double m00 = 0.0, m01 = 0.0, m10 = 0.0, m11 = 0.0;
};

// The constant-velocity prediction over dt: mean F x, covariance F P F^T + q B_axis(dt), with
// F = [[1, dt], [0, 1]] and B_axis(dt) = [[dt^3/3, dt^2/2], [dt^2/2, dt]].
AxisEstimate predict(const AxisEstimate& from, double dt, double accel_density) {
  const AxisCov& p = from.cov;
  AxisEstimate to;
  to.position = from.position + dt * from.velocity;
  to.velocity = from.velocity;
  to.cov.pp = p.pp + dt * (2.0 * p.pv + dt * p.vv) + accel_density * dt * dt * dt / 3.0;
  to.cov.pv = p.pv + dt * p.vv + accel_density * dt * dt / 2.0;
  to.cov.vv = p.vv + accel_density * dt;
  return to;
}

// trace(B_axis(dt)^{-1} E) for a symmetric E. B_axis has determinant dt^4 / 12 and the closed-
// form inverse [[12/dt^3, -6/dt^2], [-6/dt^2, 4/dt]]: exact, where a numeric inverse of a matrix
// whose entries span dt^3 .. dt would lose digits at 30 Hz.
double trace_process_structure_inverse_times(const AxisCov& e, double dt) {
  return 12.0 / (dt * dt * dt) * e.pp - 12.0 / (dt * dt) * e.pv + 4.0 / dt * e.vv;
}

// The forward and backward passes of one axis of one trajectory.
struct AxisPass {
  std::vector<double> measured;           // the axis's coordinate of each measurement
  std::vector<AxisEstimate> predicted;    // x_{k|k-1}, P_{k|k-1}; for k = 0 the start prior
  std::vector<AxisEstimate> filtered;     // x_{k|k}, P_{k|k}
  std::vector<double> smoothed_position;  // E[position_k | all measurements]

  void resize(std::size_t n) {
    measured.resize(n);
    predicted.resize(n);
    filtered.resize(n);
    smoothed_position.resize(n);
  }
};

// Buffers kept across trajectories and iterations, so that the E-step stops allocating once it
// has seen the longest trajectory.
struct Workspace {
  std::vector<double> dt;  // dt[k]: seconds from sample k - 1 to k (dt[0] unused)
  std::array<AxisPass, 2> axes;
};

// What one E-step gathers over all trajectories: the expected complete-data sufficient
// statistics the M-step needs, and the log-likelihood of the model the E-step ran with.
struct Statistics {
  Matrix2 measurement_residual_sum = Matrix2::Zero();  // sum_k E[(z_k - Hx_k)(z_k - Hx_k)^T]
  double process_residual_sum = 0.0;                   // sum_k trace(B_k^{-1} E[w_k w_k^T])
  std::size_t samples = 0;
  std::size_t transitions = 0;
  double log_likelihood = 0.0;
};

std::runtime_error numerical_failure(std::size_t trajectory_index, std::size_t sample,
                                     const char* what) {
  return std::runtime_error("Kalman filter: trajectory " + std::to_string(trajectory_index) +
                            ", sample " + std::to_string(sample) + ": " + what);
}

// Kalman filter along one axis with measurement variance r; returns the log-likelihood, the sum
// over samples of log N(innovation; 0, S) (the prediction error decomposition).
double filter_axis(const std::vector<double>& dt, double accel_density, double r,
                   const StartPrior& prior, std::size_t trajectory_index, AxisPass& pass) {
  const double log_two_pi = std::log(2.0 * std::numbers::pi);
  double log_likelihood = 0.0;
  for (std::size_t k = 0; k < pass.measured.size(); ++k) {
    AxisEstimate& predicted = pass.predicted[k];
    if (k == 0) {
      predicted.position = pass.measured[0];
      predicted.velocity = 0.0;
      predicted.cov = {prior.position_std * prior.position_std, 0.0,
                       prior.velocity_std * prior.velocity_std};
    } else {
      predicted = predict(pass.filtered[k - 1], dt[k], accel_density);
    }
    // H = [1 0]: S = P_pp + r, gain K = (P_pp, P_pv) / S.
    const AxisCov& p = predicted.cov;
    const double innovation_var = p.pp + r;
    if (!(innovation_var > 0.0) || !std::isfinite(innovation_var)) {
      throw numerical_failure(trajectory_index, k, "innovation variance is not positive");
    }
    const double innovation = pass.measured[k] - predicted.position;
    const double gain_p = p.pp / innovation_var;
    const double gain_v = p.pv / innovation_var;
    AxisEstimate& filtered = pass.filtered[k];
    filtered.position = predicted.position + gain_p * innovation;
    filtered.velocity = predicted.velocity + gain_v * innovation;
    // P - S K K^T, entry by entry; r / S factors out of the first row, which keeps Var(position)
    // positive without cancellation.
    filtered.cov.pp = p.pp * (r / innovation_var);
    filtered.cov.pv = p.pv * (r / innovation_var);
    filtered.cov.vv = p.vv - gain_v * p.pv;
    log_likelihood +=
        -0.5 * (log_two_pi + std::log(innovation_var) + innovation * innovation / innovation_var);
  }
  return log_likelihood;
}

// Rauch-Tung-Striebel smoother along one axis, after filter_axis: fills smoothed_position and
// adds the axis's posterior position variances and its trace(B_k^{-1} E[w_k w_k^T]) terms.
void smooth_axis(const std::vector<double>& dt, std::size_t trajectory_index, AxisPass& pass,
                 double& position_variance_sum, double& process_residual_sum) {
  const std::size_t n = pass.measured.size();
  AxisEstimate next = pass.filtered[n - 1];  // x_{k+1|N}, P_{k+1|N}, carried down the loop
  pass.smoothed_position[n - 1] = next.position;
  position_variance_sum += next.cov.pp;
  for (std::size_t k = n - 1; k-- > 0;) {
    const double step = dt[k + 1];
    const AxisEstimate& filtered = pass.filtered[k];
    const AxisEstimate& predicted = pass.predicted[k + 1];
    const AxisCov& pf = filtered.cov;
    const AxisCov& pp = predicted.cov;

    // Gain J = P_{k|k} F^T P_{k+1|k}^{-1}.
    const double det = pp.pp * pp.vv - pp.pv * pp.pv;
    if (!(det > 0.0) || !std::isfinite(det)) {
      throw numerical_failure(trajectory_index, k + 1, "predicted covariance is singular");
    }
    const Matrix2x2 pf_ft{pf.pp + step * pf.pv, pf.pv, pf.pv + step * pf.vv, pf.vv};
    const Matrix2x2 gain{(pf_ft.m00 * pp.vv - pf_ft.m01 * pp.pv) / det,
                         (pf_ft.m01 * pp.pp - pf_ft.m00 * pp.pv) / det,
                         (pf_ft.m10 * pp.vv - pf_ft.m11 * pp.pv) / det,
                         (pf_ft.m11 * pp.pp - pf_ft.m10 * pp.pv) / det};

    // x_{k|N} = x_{k|k} + J (x_{k+1|N} - x_{k+1|k}).
    const double d_position = next.position - predicted.position;
    const double d_velocity = next.velocity - predicted.velocity;
    AxisEstimate smoothed;
    smoothed.position = filtered.position + gain.m00 * d_position + gain.m01 * d_velocity;
    smoothed.velocity = filtered.velocity + gain.m10 * d_position + gain.m11 * d_velocity;

    // P_{k|N} = P_{k|k} + J M J^T with M = P_{k+1|N} - P_{k+1|k}.
    const AxisCov m{next.cov.pp - pp.pp, next.cov.pv - pp.pv, next.cov.vv - pp.vv};
    const Matrix2x2 jm{gain.m00 * m.pp + gain.m01 * m.pv, gain.m00 * m.pv + gain.m01 * m.vv,
                       gain.m10 * m.pp + gain.m11 * m.pv, gain.m10 * m.pv + gain.m11 * m.vv};
    smoothed.cov.pp = pf.pp + jm.m00 * gain.m00 + jm.m01 * gain.m01;
    smoothed.cov.pv = pf.pv + jm.m00 * gain.m10 + jm.m01 * gain.m11;
    smoothed.cov.vv = pf.vv + jm.m10 * gain.m10 + jm.m11 * gain.m11;

    // Lag-one cross covariance C = Cov(x_{k+1}, x_k | all data) = P_{k+1|N} J^T, a closed form of
    // the quantity Shumway & Stoffer (1982) obtain by a backward recursion.
    const AxisCov& pn = next.cov;
    const Matrix2x2 cross{pn.pp * gain.m00 + pn.pv * gain.m01, pn.pp * gain.m10 + pn.pv * gain.m11,
                          pn.pv * gain.m00 + pn.vv * gain.m01, pn.pv * gain.m10 + pn.vv * gain.m11};

    // w_k = x_{k+1} - F x_k. E[w w^T] = E[w] E[w]^T + Cov(w), with
    // Cov(w) = P_{k+1|N} - C F^T - F C^T + F P_{k|N} F^T.
    const Matrix2x2 c_ft{cross.m00 + step * cross.m01, cross.m01, cross.m10 + step * cross.m11,
                         cross.m11};
    const AxisCov& ps = smoothed.cov;
    const AxisCov f_ps_ft{ps.pp + step * (2.0 * ps.pv + step * ps.vv), ps.pv + step * ps.vv, ps.vv};
    const double w_position = next.position - (smoothed.position + step * smoothed.velocity);
    const double w_velocity = next.velocity - smoothed.velocity;
    const AxisCov expected_ww{w_position * w_position + pn.pp - 2.0 * c_ft.m00 + f_ps_ft.pp,
                              w_position * w_velocity + pn.pv - c_ft.m01 - c_ft.m10 + f_ps_ft.pv,
                              w_velocity * w_velocity + pn.vv - 2.0 * c_ft.m11 + f_ps_ft.vv};
    process_residual_sum += trace_process_structure_inverse_times(expected_ww, step);

    pass.smoothed_position[k] = smoothed.position;
    position_variance_sum += smoothed.cov.pp;
    next = smoothed;
  }
}

// Fills the workspace's dt and each axis's measurements in R's eigenbasis, runs both filters and
// returns the trajectory's log-likelihood.
double filter_trajectory(const Trajectory& trajectory, double accel_density,
                         const Eigenbasis& basis, const StartPrior& prior,
                         std::size_t trajectory_index, Workspace& work) {
  const std::size_t n = trajectory.positions.size();
  work.dt.assign(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    work.dt[k] = seconds_between(trajectory.stamps_ns[k - 1], trajectory.stamps_ns[k]);
  }
  double log_likelihood = 0.0;
  for (int a = 0; a < 2; ++a) {
    AxisPass& pass = work.axes[static_cast<std::size_t>(a)];
    pass.resize(n);
    const double ux = basis.axes(0, a);
    const double uy = basis.axes(1, a);
    for (std::size_t k = 0; k < n; ++k) {
      const Vector2& z = trajectory.positions[k];
      pass.measured[k] = ux * z.x() + uy * z.y();
    }
    log_likelihood +=
        filter_axis(work.dt, accel_density, basis.variances(a), prior, trajectory_index, pass);
  }
  return log_likelihood;
}

// E-step for one trajectory: the filters, then the smoothers, adding the expected residuals of
// both noise terms under the smoothed posterior to `stats`.
void accumulate_trajectory(const Trajectory& trajectory, double accel_density,
                           const Eigenbasis& basis, const StartPrior& prior,
                           std::size_t trajectory_index, Workspace& work, Statistics& stats) {
  stats.log_likelihood +=
      filter_trajectory(trajectory, accel_density, basis, prior, trajectory_index, work);
  const std::size_t n = trajectory.positions.size();
  std::array<double, 2> position_variance_sums{0.0, 0.0};
  for (std::size_t a = 0; a < 2; ++a) {
    smooth_axis(work.dt, trajectory_index, work.axes[a], position_variance_sums[a],
                stats.process_residual_sum);
  }
  // E[e e^T] for e = z - Hx in the eigenbasis: E[e] E[e]^T plus the posterior position
  // covariance, which is diagonal there because the axes' posteriors are independent.
  const AxisPass& first = work.axes[0];
  const AxisPass& second = work.axes[1];
  double sum_00 = 0.0, sum_01 = 0.0, sum_11 = 0.0;  // sum_k E[e_k] E[e_k]^T, entry by entry
  for (std::size_t k = 0; k < n; ++k) {
    const double e0 = first.measured[k] - first.smoothed_position[k];
    const double e1 = second.measured[k] - second.smoothed_position[k];
    sum_00 += e0 * e0;
    sum_01 += e0 * e1;
    sum_11 += e1 * e1;
  }
  Matrix2 residual_sum;
  residual_sum << sum_00 + position_variance_sums[0], sum_01, sum_01,
      sum_11 + position_variance_sums[1];
  stats.measurement_residual_sum += basis.axes * residual_sum * basis.axes.transpose();
  stats.samples += n;
  stats.transitions += n - 1;
}

// M-step: the exact maximiser of the expected complete-data log-likelihood.
//  - R: the Gaussian covariance MLE, the mean expected outer product of measurement residuals.
//  - q: Q_k = q B_k with B_k known, so the w_k-terms are
//      -1/2 sum_k [log det(q B_k) + tr((q B_k)^{-1} E[w_k w_k^T])]
//      = -1/2 sum_k [4 log q + log det B_k + tr(B_k^{-1} E[w_k w_k^T]) / q].
//    Setting d/dq to zero: 4K / q = sum_k tr(B_k^{-1} E[w_k w_k^T]) / q^2, a single maximum at
//    q = sum_k tr(B_k^{-1} E[w_k w_k^T]) / (4K), K the number of transitions. A free 4x4 Q
//    would not fit: it is not one matrix across irregular dt.
NoiseModel maximise(const Statistics& stats) {
  NoiseModel next;
  next.accel_density = stats.process_residual_sum / (4.0 * static_cast<double>(stats.transitions));
  const Matrix2 r = stats.measurement_residual_sum / static_cast<double>(stats.samples);
  next.measurement_cov = 0.5 * (r + r.transpose());
  if (!std::isfinite(next.accel_density) || next.accel_density <= 0.0 ||
      !next.measurement_cov.allFinite() ||
      Eigen::LLT<Matrix2>(next.measurement_cov).info() != Eigen::Success) {
    throw std::runtime_error("estimate_noise: the M-step produced a degenerate noise model");
  }
  return next;
}

void validate_trajectories(const std::vector<Trajectory>& trajectories, const char* what) {
  for (std::size_t t = 0; t < trajectories.size(); ++t) {
    const std::string prefix = std::string(what) + ": trajectory " + std::to_string(t);
    const Trajectory& trajectory = trajectories[t];
    if (trajectory.stamps_ns.size() != trajectory.positions.size()) {
      throw std::invalid_argument(prefix + ": " + std::to_string(trajectory.stamps_ns.size()) +
                                  " stamps but " + std::to_string(trajectory.positions.size()) +
                                  " positions");
    }
    for (std::size_t k = 0; k < trajectory.positions.size(); ++k) {
      if (!trajectory.positions[k].allFinite()) {
        throw std::invalid_argument(prefix + ", sample " + std::to_string(k) +
                                    ": position is not finite");
      }
      if (k > 0 && trajectory.stamps_ns[k] <= trajectory.stamps_ns[k - 1]) {
        throw std::invalid_argument(prefix + ", sample " + std::to_string(k) + ": stamp " +
                                    std::to_string(trajectory.stamps_ns[k]) +
                                    " ns is not after the previous stamp " +
                                    std::to_string(trajectory.stamps_ns[k - 1]) + " ns");
      }
    }
  }
}

void validate_model(const NoiseModel& model, const char* what) {
  if (!std::isfinite(model.accel_density) || model.accel_density <= 0.0) {
    throw std::invalid_argument(std::string(what) + ": accel_density must be positive and finite");
  }
  const Matrix2& r = model.measurement_cov;
  const double scale = r.cwiseAbs().maxCoeff();
  if (!r.allFinite() || std::abs(r(0, 1) - r(1, 0)) > 1e-12 * scale ||
      Eigen::LLT<Matrix2>(r).info() != Eigen::Success) {
    throw std::invalid_argument(std::string(what) +
                                ": measurement_cov must be symmetric positive definite");
  }
}

void validate_prior(const StartPrior& prior, const char* what) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(prior.position_std) || !positive(prior.velocity_std)) {
    throw std::invalid_argument(std::string(what) + ": start prior deviations must be positive");
  }
}

bool usable(const Trajectory& trajectory) {
  return trajectory.positions.size() >= kMinimumTrajectorySamples;
}

Statistics expectation(const std::vector<Trajectory>& trajectories, const NoiseModel& model,
                       const StartPrior& prior, Workspace& work) {
  const Eigenbasis basis = eigenbasis(model.measurement_cov);
  Statistics stats;
  for (std::size_t t = 0; t < trajectories.size(); ++t) {
    if (usable(trajectories[t])) {
      accumulate_trajectory(trajectories[t], model.accel_density, basis, prior, t, work, stats);
    }
  }
  return stats;
}

}  // namespace

EmResult estimate_noise(const std::vector<Trajectory>& trajectories, const EmOptions& options) {
  validate_trajectories(trajectories, "estimate_noise");
  validate_model(options.initial, "estimate_noise: initial");
  validate_prior(options.start_prior, "estimate_noise");
  if (options.max_iterations < 0 || !(options.tolerance >= 0.0)) {
    throw std::invalid_argument(
        "estimate_noise: max_iterations and tolerance must not be negative");
  }

  EmResult result;
  result.model = options.initial;
  result.skipped_trajectories = static_cast<std::size_t>(
      std::count_if(trajectories.begin(), trajectories.end(),
                    [](const Trajectory& trajectory) { return !usable(trajectory); }));
  if (result.skipped_trajectories == trajectories.size()) return result;

  // Seed 003 section 2.5: alternate an expectation step (here the Kalman filter plus the RTS
  // smoother, which the M-step needs: it takes expectations given all the data, not just the
  // past) and a maximisation step recomputing Q and R, until the likelihood stops moving.
  // Each iteration's E-step also gives the log-likelihood of the model it ran with, so the one
  // after the last M-step costs nothing extra to report.
  Workspace work;
  Statistics stats = expectation(trajectories, result.model, options.start_prior, work);
  result.samples = stats.samples;
  result.log_likelihood.push_back(stats.log_likelihood);
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    result.model = maximise(stats);
    const double previous = stats.log_likelihood;
    stats = expectation(trajectories, result.model, options.start_prior, work);
    result.log_likelihood.push_back(stats.log_likelihood);
    result.iterations = iteration;
    if (options.on_iteration) options.on_iteration(iteration, stats.log_likelihood);
    const double relative_change =
        std::abs(stats.log_likelihood - previous) / std::max(std::abs(previous), 1.0);
    if (relative_change < options.tolerance) {
      result.converged = true;
      break;
    }
  }
  return result;
}

double log_likelihood(const std::vector<Trajectory>& trajectories, const NoiseModel& model,
                      const StartPrior& start_prior) {
  validate_trajectories(trajectories, "log_likelihood");
  validate_model(model, "log_likelihood");
  validate_prior(start_prior, "log_likelihood");
  const Eigenbasis basis = eigenbasis(model.measurement_cov);
  Workspace work;
  double total = 0.0;
  for (std::size_t t = 0; t < trajectories.size(); ++t) {
    if (usable(trajectories[t])) {
      total += filter_trajectory(trajectories[t], model.accel_density, basis, start_prior, t, work);
    }
  }
  return total;
}

}  // namespace ptg::tracking
