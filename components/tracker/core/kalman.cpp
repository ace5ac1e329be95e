#include "components/tracker/core/kalman.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

namespace ptg::tracking {

StateCov process_noise(double accel_density, double dt_s) {
  const double t = dt_s;
  const double a = accel_density * t * t * t / 3.0;
  const double b = accel_density * t * t / 2.0;
  const double c = accel_density * t;
  StateCov q = StateCov::Zero();
  for (int axis = 0; axis < 2; ++axis) {
    q(axis, axis) = a;
    q(axis, axis + 2) = b;
    q(axis + 2, axis) = b;
    q(axis + 2, axis + 2) = c;
  }
  return q;
}

ConstantVelocityFilter::ConstantVelocityFilter(const Eigen::Vector2d& position,
                                               const NoiseParams& noise, double initial_speed_sigma)
    : noise_(noise) {
  x_.head<2>() = position;
  p_.setZero();
  p_.topLeftCorner<2, 2>() = noise.measurement_cov;
  p_(2, 2) = initial_speed_sigma * initial_speed_sigma;
  p_(3, 3) = initial_speed_sigma * initial_speed_sigma;
}

void ConstantVelocityFilter::predict(double dt_s) {
  if (!(dt_s > 0)) return;
  x_.head<2>() += dt_s * x_.tail<2>();
  // P <- F P F^T without forming F: F adds dT times the velocity rows/columns.
  StateCov fp = p_;
  fp.topRows<2>() += dt_s * p_.bottomRows<2>();
  StateCov fpf = fp;
  fpf.leftCols<2>() += dt_s * fp.rightCols<2>();
  p_ = fpf + process_noise(noise_.accel_density, dt_s);
}

Innovation ConstantVelocityFilter::innovation(const Eigen::Vector2d& measured) const {
  Innovation in;
  in.residual = measured - x_.head<2>();
  in.cov = p_.topLeftCorner<2, 2>() + noise_.measurement_cov;
  const Eigen::LLT<Eigen::Matrix2d> llt(in.cov);
  in.mahalanobis2 = in.residual.dot(llt.solve(in.residual));
  const Eigen::Matrix2d l = llt.matrixL();
  in.log_det = 2.0 * (std::log(l(0, 0)) + std::log(l(1, 1)));
  return in;
}

void ConstantVelocityFilter::update(const Eigen::Vector2d& measured) {
  const Innovation in = innovation(measured);
  const Eigen::Matrix<double, 4, 2> pht = p_.leftCols<2>();
  const Eigen::Matrix<double, 4, 2> gain = pht * in.cov.inverse();
  x_ += gain * in.residual;
  // Joseph form keeps P symmetric and positive definite under round-off.
  Eigen::Matrix<double, 4, 4> i_kh = Eigen::Matrix<double, 4, 4>::Identity();
  i_kh.leftCols<2>() -= gain;
  p_ = i_kh * p_ * i_kh.transpose() + gain * noise_.measurement_cov * gain.transpose();
}

}  // namespace ptg::tracking
