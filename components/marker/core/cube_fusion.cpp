#include "components/marker/core/cube_fusion.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace ptg::marker {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kNsPerS = 1e9;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

double seconds(std::int64_t ns) {
  return static_cast<double>(ns) / kNsPerS;
}

// Symmetric, finite and positive definite (a Cholesky factor exists).
bool usable_covariance(const Matrix6d& c) {
  if (!c.allFinite() || (c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1 + c.norm())) {
    return false;
  }
  return Eigen::LLT<Matrix6d>(c).info() == Eigen::Success;
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return log_rotation(a * b.transpose()).norm();
}

// The error state of a pose measurement against (position, rotation): (dp, dr).
Eigen::Matrix<double, 6, 1> pose_residual(const Eigen::Vector3d& measured_p,
                                          const Eigen::Matrix3d& measured_r,
                                          const Eigen::Vector3d& p, const Eigen::Matrix3d& r) {
  Eigen::Matrix<double, 6, 1> y;
  y.head<3>() = measured_p - p;
  y.tail<3>() = log_rotation(measured_r * r.transpose());
  return y;
}

Eigen::Matrix3d orthonormal(const Eigen::Matrix3d& r) {
  return Eigen::Quaterniond(r).normalized().toRotationMatrix();
}

}  // namespace

Eigen::Matrix3d exp_rotation(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skew(r);
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

Eigen::Vector3d log_rotation(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(rotation).normalized());
  double angle = aa.angle();
  Eigen::Vector3d axis = aa.axis();
  if (angle > std::numbers::pi) {  // the shorter way round
    angle = 2 * std::numbers::pi - angle;
    axis = -axis;
  }
  return angle * axis;
}

Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& r) {
  const double a = r.norm();
  const Eigen::Matrix3d k = skew(r);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * k;
  return Eigen::Matrix3d::Identity() + (1 - std::cos(a)) / (a * a) * k +
         (a - std::sin(a)) / (a * a * a) * k * k;
}

Matrix6d covariance_through_lever(const Matrix6d& covariance, const Eigen::Vector3d& lever) {
  Matrix6d j = Matrix6d::Identity();
  j.topRightCorner<3, 3>() = -skew(lever);
  return j * covariance * j.transpose();
}

Matrix6d world_covariance(const Eigen::Isometry3d& world_T_camera,
                          const Eigen::Isometry3d& camera_T_tag,
                          const Matrix6d& camera_covariance) {
  const Eigen::Matrix3d rw = world_T_camera.linear();
  const Eigen::Vector3d rvec = log_rotation(camera_T_tag.linear());
  Matrix6d t = Matrix6d::Zero();
  t.topLeftCorner<3, 3>() = rw;
  t.bottomRightCorner<3, 3>() = rw * left_jacobian(rvec);
  Matrix6d c = t * camera_covariance * t.transpose();
  return 0.5 * (c + c.transpose());
}

std::vector<std::string> CubeFusionConfig::problems() const {
  std::vector<std::string> out;
  const auto positive = [&](double v, const char* name, const char* unit) {
    if (!(std::isfinite(v) && v > 0)) {
      std::ostringstream s;
      s << name << ": " << v << ", expected a positive number" << (unit[0] ? " (" : "") << unit
        << (unit[0] ? ")" : "");
      out.push_back(s.str());
    }
  };
  positive(tag_position_noise, "tag_position_noise", "m/sqrt(s)");
  positive(tag_rotation_noise, "tag_rotation_noise", "rad/sqrt(s)");
  positive(acceleration_noise, "acceleration_noise", "m/s^2/sqrt(Hz)");
  positive(angular_acceleration_noise, "angular_acceleration_noise", "rad/s^2/sqrt(Hz)");
  positive(min_position_sigma_m, "min_position_sigma_m", "m");
  positive(min_rotation_sigma_deg, "min_rotation_sigma_deg", "deg");
  positive(max_disagreement_m, "max_disagreement_m", "m");
  positive(max_disagreement_deg, "max_disagreement_deg", "deg");
  positive(gate_chi2, "gate_chi2", "");
  positive(max_speed_mps, "max_speed_mps", "m/s");
  positive(max_turn_rate_deg_s, "max_turn_rate_deg_s", "deg/s");
  positive(max_lag_s, "max_lag_s", "s");
  positive(reacquire_after_s, "reacquire_after_s", "s");
  positive(tag_timeout_s, "tag_timeout_s", "s");
  positive(lost_after_s, "lost_after_s", "s");
  if (reacquire_after_s > 0 && lost_after_s > 0 && reacquire_after_s >= lost_after_s) {
    out.emplace_back("reacquire_after_s must be below lost_after_s");
  }
  return out;
}

CubeFusion::CubeFusion(CubeModel model, CubeFusionConfig config)
    : model_(std::move(model)), config_(config) {
  auto problems = model_.problems();
  for (auto& p : config_.problems()) problems.push_back(std::move(p));
  if (!problems.empty()) {
    std::string text = "marker fusion: ";
    for (std::size_t i = 0; i < problems.size(); ++i) text += (i ? "; " : "") + problems[i];
    throw std::invalid_argument(text);
  }
}

ViewOutcome CubeFusion::add(const TagView& view) {
  ++stats_.views;
  if (model_.tag(view.id) == nullptr) {
    ++stats_.unknown_tags;
    return ViewOutcome::kUnknownTag;
  }
  if (!is_rigid(view.world_T_tag) || !usable_covariance(view.covariance)) {
    ++stats_.malformed;
    return ViewOutcome::kMalformed;
  }
  Matrix6d noise = view.covariance;
  const double sp = config_.min_position_sigma_m, sr = config_.min_rotation_sigma_deg * kDeg;
  noise.diagonal() +=
      (Eigen::Matrix<double, 6, 1>() << sp * sp, sp * sp, sp * sp, sr * sr, sr * sr, sr * sr)
          .finished();
  const Eigen::Vector3d p = view.world_T_tag.translation();
  const Eigen::Matrix3d r = orthonormal(view.world_T_tag.linear());
  Eigen::Matrix<double, 6, 1> q;
  q << Eigen::Vector3d::Constant(config_.tag_position_noise * config_.tag_position_noise),
      Eigen::Vector3d::Constant(config_.tag_rotation_noise * config_.tag_rotation_noise);

  auto it = tags_.find(view.id);
  const auto start = [&](ViewOutcome outcome) {
    TagFilter f;
    f.stamp_ns = view.stamp_ns;
    f.position = p;
    f.rotation = r;
    f.covariance = noise;
    f.fresh = true;
    f.cameras = {view.camera};
    tags_[view.id] = std::move(f);
    ++stats_.fused_views;
    return outcome;
  };
  if (it == tags_.end() || seconds(view.stamp_ns - it->second.stamp_ns) > config_.tag_timeout_s) {
    return start(ViewOutcome::kFused);
  }
  TagFilter& f = it->second;
  const double dt = seconds(view.stamp_ns - f.stamp_ns);
  if (dt < -config_.max_lag_s) {
    ++stats_.late_views;
    return ViewOutcome::kLate;
  }
  Matrix6d prior = f.covariance;
  if (dt >= 0) {
    prior.diagonal() += q * dt;
  } else {
    noise.diagonal() += q * -dt;  // the tag may have moved since: the late view counts less
  }
  const auto y = pose_residual(p, r, f.position, f.rotation);
  const Matrix6d s = prior + noise;
  const Eigen::LLT<Matrix6d> llt(s);
  if (y.dot(llt.solve(y)) > config_.gate_chi2) {
    ++stats_.rejected_views;
    if (f.rejecting_since_ns < 0) f.rejecting_since_ns = view.stamp_ns;
    // The evidence against the cube's state starts here: a relocated cube is reacquired
    // reacquire_after_s after its first rejected view, not after the tags' and the cube's turns.
    if (cube_ && rejecting_since_ns_ < 0) rejecting_since_ns_ = view.stamp_ns;
    // Views that keep disagreeing are right and the filter wrong (it began on a flipped pose).
    if (seconds(view.stamp_ns - f.rejecting_since_ns) >= config_.reacquire_after_s) {
      return start(ViewOutcome::kRestarted);
    }
    return ViewOutcome::kInconsistent;
  }
  f.rejecting_since_ns = -1;
  const Matrix6d gain = prior * llt.solve(Matrix6d::Identity());
  const Eigen::Matrix<double, 6, 1> dx = gain * y;
  f.position += dx.head<3>();
  f.rotation = orthonormal(exp_rotation(dx.tail<3>()) * f.rotation);
  const Matrix6d i_k = Matrix6d::Identity() - gain;
  f.covariance = i_k * prior * i_k.transpose() + gain * noise * gain.transpose();
  f.covariance = 0.5 * (f.covariance + f.covariance.transpose());
  if (dt > 0) f.stamp_ns = view.stamp_ns;
  f.fresh = true;
  if (std::find(f.cameras.begin(), f.cameras.end(), view.camera) == f.cameras.end()) {
    f.cameras.push_back(view.camera);
  }
  ++stats_.fused_views;
  return ViewOutcome::kFused;
}

void CubeFusion::predict_in_place(CubeFilter& f, double dt) const {
  if (dt <= 0) return;
  f.position += f.velocity * dt;
  f.rotation = orthonormal(exp_rotation(f.angular_velocity * dt) * f.rotation);
  Matrix12d a = Matrix12d::Identity();
  a.block<3, 3>(0, 3) = Eigen::Matrix3d::Identity() * dt;
  a.block<3, 3>(6, 9) = Eigen::Matrix3d::Identity() * dt;
  Matrix12d q = Matrix12d::Zero();
  const auto white = [&](int at, double density) {
    const double s = density * density;
    q.block<3, 3>(at, at) = Eigen::Matrix3d::Identity() * s * dt * dt * dt / 3;
    q.block<3, 3>(at, at + 3) = Eigen::Matrix3d::Identity() * s * dt * dt / 2;
    q.block<3, 3>(at + 3, at) = Eigen::Matrix3d::Identity() * s * dt * dt / 2;
    q.block<3, 3>(at + 3, at + 3) = Eigen::Matrix3d::Identity() * s * dt;
  };
  white(0, config_.acceleration_noise);
  white(6, config_.angular_acceleration_noise);
  f.covariance = a * f.covariance * a.transpose() + q;
  f.covariance = 0.5 * (f.covariance + f.covariance.transpose());
}

bool CubeFusion::update(CubeFilter& f, const Centre& c, const Matrix6d& extra_noise,
                        bool gated) const {
  Eigen::Matrix<double, 6, 12> h = Eigen::Matrix<double, 6, 12>::Zero();
  h.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity();
  h.block<3, 3>(3, 6) = Eigen::Matrix3d::Identity();
  const Matrix6d noise = c.covariance + extra_noise;
  const auto y = pose_residual(c.position, c.rotation, f.position, f.rotation);
  const Matrix6d s = h * f.covariance * h.transpose() + noise;
  const Eigen::LLT<Matrix6d> llt(s);
  if (gated && y.dot(llt.solve(y)) > config_.gate_chi2) return false;
  const Eigen::Matrix<double, 12, 6> gain =
      f.covariance * h.transpose() * llt.solve(Matrix6d::Identity());
  const Eigen::Matrix<double, 12, 1> dx = gain * y;
  f.position += dx.segment<3>(0);
  f.velocity += dx.segment<3>(3);
  f.rotation = orthonormal(exp_rotation(dx.segment<3>(6)) * f.rotation);
  f.angular_velocity += dx.segment<3>(9);
  // A gated update may still pull the velocities beyond what the robot can do (a fix after a
  // gap): keep them physical, or the prediction runs away.
  if (const double v = f.velocity.norm(); v > config_.max_speed_mps) {
    f.velocity *= config_.max_speed_mps / v;
  }
  if (const double w = f.angular_velocity.norm(); w > config_.max_turn_rate_deg_s * kDeg) {
    f.angular_velocity *= config_.max_turn_rate_deg_s * kDeg / w;
  }
  const Matrix12d i_kh = Matrix12d::Identity() - gain * h;
  f.covariance = i_kh * f.covariance * i_kh.transpose() + gain * noise * gain.transpose();
  f.covariance = 0.5 * (f.covariance + f.covariance.transpose());  // rounding, not asymmetry
  return true;
}

std::vector<CubeFusion::Centre> CubeFusion::consistent_subset(std::vector<Centre> centres) {
  if (centres.size() < 2) return centres;
  const double max_angle = config_.max_disagreement_deg * kDeg;
  const auto agree = [&](const Centre& a, const Centre& b) {
    return (a.position - b.position).norm() <= config_.max_disagreement_m &&
           angle_between(a.rotation, b.rotation) <= max_angle;
  };
  // The largest group agreeing with one centre; ties go to the group nearer the filter's
  // prediction, or, before the first fix, to the most certain centre.
  const auto prediction = cube_ ? predict(centres.front().stamp_ns) : std::nullopt;
  std::size_t best = 0;
  std::size_t best_size = 0;
  double best_score = 0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    std::size_t size = 0;
    for (const auto& other : centres) size += agree(centres[i], other) ? 1 : 0;
    const double score =
        prediction ? (centres[i].position - prediction->world_T_cube.translation()).norm() +
                         angle_between(centres[i].rotation, prediction->world_T_cube.linear())
                   : centres[i].covariance.trace();
    if (size > best_size || (size == best_size && score < best_score)) {
      best = i;
      best_size = size;
      best_score = score;
    }
  }
  std::vector<Centre> kept;
  for (const auto& c : centres) {
    if (agree(centres[best], c))
      kept.push_back(c);
    else
      ++stats_.inconsistent_tags;
  }
  return kept;
}

bool CubeFusion::plausible(const Centre& c) const {
  const double dt = std::abs(seconds(c.stamp_ns - cube_->stamp_ns));
  const double moved = (c.position - cube_->position).norm();
  const double turned = angle_between(c.rotation, cube_->rotation);
  return moved <= config_.max_speed_mps * dt + config_.max_disagreement_m &&
         turned <= (config_.max_turn_rate_deg_s * dt + config_.max_disagreement_deg) * kDeg;
}

void CubeFusion::restart_from(const std::vector<Centre>& centres) {
  const auto first = std::min_element(
      centres.begin(), centres.end(),
      [](const auto& a, const auto& b) { return a.covariance.trace() < b.covariance.trace(); });
  CubeFilter f;
  f.stamp_ns = first->stamp_ns;
  f.position = first->position;
  f.rotation = first->rotation;
  f.covariance = Matrix12d::Zero();
  f.covariance.block<3, 3>(0, 0) = first->covariance.topLeftCorner<3, 3>();
  f.covariance.block<3, 3>(6, 6) = first->covariance.bottomRightCorner<3, 3>();
  f.covariance.block<3, 3>(0, 6) = first->covariance.topRightCorner<3, 3>();
  f.covariance.block<3, 3>(6, 0) = first->covariance.bottomLeftCorner<3, 3>();
  // Unknown motion: about a robot's top speed, 1 m/s and 1 rad/s, one sigma.
  f.covariance.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity();
  f.covariance.block<3, 3>(9, 9) = Eigen::Matrix3d::Identity();
  for (const auto& c : centres) {
    if (&c != &*first) update(f, c, Matrix6d::Zero(), false);
  }
  cube_ = f;
  ++stats_.restarts;
}

std::optional<CubeEstimate> CubeFusion::step() {
  std::vector<Centre> centres;
  std::vector<std::string> cameras;
  for (auto& [id, f] : tags_) {
    if (!f.fresh) continue;
    f.fresh = false;
    const CubeTag& tag = *model_.tag(id);
    const Eigen::Isometry3d tag_T_cube = tag.cube_T_tag.inverse();
    Centre c;
    c.id = id;
    c.stamp_ns = f.stamp_ns;
    c.rotation = orthonormal(f.rotation * tag_T_cube.linear());
    const Eigen::Vector3d lever = f.rotation * tag_T_cube.translation();
    c.position = f.position + lever;
    c.covariance = covariance_through_lever(f.covariance, lever);
    centres.push_back(c);
    for (const auto& cam : f.cameras) {
      if (std::find(cameras.begin(), cameras.end(), cam) == cameras.end()) cameras.push_back(cam);
    }
    f.cameras.clear();
  }
  if (centres.empty()) return std::nullopt;
  ++stats_.steps;
  std::int64_t stamp = centres.front().stamp_ns;
  for (const auto& c : centres) stamp = std::max(stamp, c.stamp_ns);
  for (auto& c : centres) c.stamp_ns = stamp;

  if (cube_ && seconds(stamp - last_fix_ns_) > config_.lost_after_s) cube_.reset();
  centres = consistent_subset(std::move(centres));
  bool restarted = false;
  int used = 0;
  if (!cube_) {
    restart_from(centres);
    restarted = true;
    used = static_cast<int>(centres.size());
  } else {
    CubeFilter f = *cube_;
    const double dt = seconds(stamp - f.stamp_ns);
    if (dt < -config_.max_lag_s) {
      stats_.late_views += centres.size();
      return std::nullopt;
    }
    Matrix6d extra = Matrix6d::Zero();
    if (dt >= 0) {
      predict_in_place(f, dt);
      f.stamp_ns = stamp;
    } else {
      // A step older than the filter: its centres count as if at the filter's time, with the
      // motion the filter allows in between added to their noise.
      CubeFilter grown = f;
      predict_in_place(grown, -dt);
      const Matrix12d growth = grown.covariance - f.covariance;
      extra.topLeftCorner<3, 3>() = growth.block<3, 3>(0, 0);
      extra.bottomRightCorner<3, 3>() = growth.block<3, 3>(6, 6);
    }
    for (const auto& c : centres) {
      if (plausible(c) && update(f, c, extra, true))
        ++used;
      else
        ++stats_.pose_jumps;
    }
    if (used == 0) {
      if (rejecting_since_ns_ < 0) rejecting_since_ns_ = stamp;
      if (seconds(stamp - rejecting_since_ns_) < config_.reacquire_after_s) return std::nullopt;
      restart_from(centres);  // the views have agreed with each other, not with us, for long
      restarted = true;
      used = static_cast<int>(centres.size());
    } else {
      cube_ = f;
    }
  }
  rejecting_since_ns_ = -1;
  last_fix_ns_ = stamp;
  ++stats_.fixes;
  last_tags_ = used;
  last_cameras_ = static_cast<int>(cameras.size());
  auto e = estimate_of(*cube_);
  e.restarted = restarted;
  return e;
}

CubeEstimate CubeFusion::estimate_of(const CubeFilter& f) const {
  CubeEstimate e;
  e.stamp_ns = f.stamp_ns;
  e.world_T_cube = Eigen::Isometry3d::Identity();
  e.world_T_cube.linear() = f.rotation;
  e.world_T_cube.translation() = f.position;
  e.covariance.topLeftCorner<3, 3>() = f.covariance.block<3, 3>(0, 0);
  e.covariance.topRightCorner<3, 3>() = f.covariance.block<3, 3>(0, 6);
  e.covariance.bottomLeftCorner<3, 3>() = f.covariance.block<3, 3>(6, 0);
  e.covariance.bottomRightCorner<3, 3>() = f.covariance.block<3, 3>(6, 6);
  e.velocity = f.velocity;
  e.angular_velocity = f.angular_velocity;
  e.tags = last_tags_;
  e.cameras = last_cameras_;
  return e;
}

std::optional<CubeEstimate> CubeFusion::predict(std::int64_t stamp_ns) const {
  if (!cube_ || seconds(stamp_ns - last_fix_ns_) > config_.lost_after_s) return std::nullopt;
  CubeFilter f = *cube_;
  if (stamp_ns > f.stamp_ns) {
    predict_in_place(f, seconds(stamp_ns - f.stamp_ns));
    f.stamp_ns = stamp_ns;
  }
  auto e = estimate_of(f);
  e.tags = 0;
  e.cameras = 0;
  return e;
}

std::optional<CubeEstimate> CubeFusion::last() const {
  if (!cube_) return std::nullopt;
  return estimate_of(*cube_);
}

}  // namespace ptg::marker
