// The constant-velocity Kalman filter of one person on the floor (seed 003 section 2.4.3.2):
// state (x, y, vx, vy), measurement (x, y). Process noise is white acceleration of spectral
// density q, so one prediction over dT equals n predictions over dT / n (seed 003 section
// 2.4.3.3 repeats the prediction n times across lost frames; here dT comes from the stamps).
#pragma once

#include <Eigen/Core>

namespace ptg::tracking {

using State = Eigen::Matrix<double, 4, 1>;
using StateCov = Eigen::Matrix<double, 4, 4>;

struct NoiseParams {
  double accel_density = 2.0;  // q, m^2/s^3: how hard people change velocity
  Eigen::Matrix2d measurement_cov = Eigen::Matrix2d::Identity() * 0.01;  // R, m^2
};

// The innovation of a measurement against the predicted state.
struct Innovation {
  Eigen::Vector2d residual = Eigen::Vector2d::Zero();  // z - H x, m
  Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();   // S = H P H^T + R, m^2
  double mahalanobis2 = 0;                             // residual^T S^-1 residual
  double log_det = 0;                                  // ln |S|
};

class ConstantVelocityFilter {
 public:
  // Starts at `position` with zero velocity known to within `initial_speed_sigma` m/s.
  ConstantVelocityFilter(const Eigen::Vector2d& position, const NoiseParams& noise,
                         double initial_speed_sigma);

  void predict(double dt_s);
  Innovation innovation(const Eigen::Vector2d& measured) const;
  void update(const Eigen::Vector2d& measured);

  const State& state() const { return x_; }
  const StateCov& covariance() const { return p_; }
  Eigen::Vector2d position() const { return x_.head<2>(); }
  Eigen::Vector2d velocity() const { return x_.tail<2>(); }

 private:
  NoiseParams noise_;
  State x_ = State::Zero();
  StateCov p_ = StateCov::Identity();
};

// Q(dT) of the white-acceleration model, per axis q [[dT^3/3, dT^2/2], [dT^2/2, dT]].
StateCov process_noise(double accel_density, double dt_s);

}  // namespace ptg::tracking
