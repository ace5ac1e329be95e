#include "components/sim/core/motion.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

namespace ptg::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStrideM = 1.4;  // one full gait cycle (two steps)

void walk_to(std::vector<TimedPoint>& keys, const Eigen::Vector2d& to, double speed) {
  const auto& last = keys.back();
  const double d = (to - last.xy).norm();
  keys.push_back({last.t + d / speed, to, last.walked_m + d});
}
void stand(std::vector<TimedPoint>& keys, double seconds) {
  if (seconds <= 0) return;
  const auto last = keys.back();
  keys.push_back({last.t + seconds, last.xy, last.walked_m});
}

// The turn from one heading to another, the shorter way round; a reversal turns left (+pi), so
// that the same path always turns the same way.
double turn_angle(double from, double to) {
  double d = std::remainder(to - from, 2 * kPi);
  if (d < -kPi + 1e-9) d += 2 * kPi;
  return d;
}

// The keys of a path whose walker stops at each corner and turns on the spot at `rate` to the
// next moving segment's heading, then stands the pause it has there and drives on: every key
// after a turn comes that much later. A looped path also turns back to its first heading at
// the end of each lap, so that laps join without a jump. Headings are unwrapped (linear in t).
std::vector<TimedPoint> with_turns(const std::vector<TimedPoint>& keys, bool periodic,
                                   double rate) {
  const auto direction = [&](std::size_t i) -> std::optional<double> {
    const Eigen::Vector2d d = keys[i + 1].xy - keys[i].xy;
    if (d.norm() <= 1e-9) return std::nullopt;
    return std::atan2(d.y(), d.x());
  };
  std::optional<double> first;
  for (std::size_t i = 0; i + 1 < keys.size() && !first; ++i) first = direction(i);
  double heading = first.value_or(0), turned = 0, delay = 0;
  std::vector<TimedPoint> out;
  out.reserve(keys.size() * 2);
  out.push_back(keys.front());
  out.back().heading_rad = heading;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    TimedPoint k = keys[i + 1];
    k.t += delay;
    k.heading_rad = heading;
    k.turned_rad = turned;
    out.push_back(k);
    if (!direction(i)) continue;  // turns follow motion: standing keys only carry the delay
    std::optional<double> next;
    for (std::size_t j = i + 1; j + 1 < keys.size() && !next; ++j) next = direction(j);
    if (!next && periodic) next = first;
    if (!next) continue;
    const double turn = turn_angle(heading, *next);
    if (std::fabs(turn) < 1e-12) continue;
    const double seconds = std::fabs(turn) / rate;
    heading += turn;
    turned += std::fabs(turn);
    delay += seconds;
    k.t += seconds;
    k.heading_rad = heading;
    k.turned_rad = turned;
    out.push_back(k);
  }
  return out;
}

}  // namespace

Trajectory::Trajectory(std::vector<TimedPoint> keys, bool periodic, Heading heading)
    : keys_(std::move(keys)), periodic_(periodic && keys_.size() > 1), heading_(heading) {}

Trajectory Trajectory::from_path(const PathSpec& path, double start_s, double duration_s,
                                 std::uint64_t seed) {
  std::vector<TimedPoint> keys;
  const double end = start_s + duration_s;
  const double v = path.speed_mps;
  bool periodic = false;
  switch (path.kind) {
    case PathSpec::Kind::kStand:
      keys.push_back(
          {start_s, path.points.empty() ? Eigen::Vector2d::Zero() : path.points[0].xy, 0});
      break;
    case PathSpec::Kind::kWaypoints: {
      keys.push_back({start_s, path.points[0].xy, 0});
      stand(keys, path.points[0].pause_s);
      for (std::size_t i = 1; i < path.points.size(); ++i) {
        walk_to(keys, path.points[i].xy, v);
        stand(keys, path.points[i].pause_s);
      }
      if (path.loop) {
        walk_to(keys, path.points[0].xy, v);
        periodic = true;
      }
      break;
    }
    case PathSpec::Kind::kRandomWalk: {
      // Targets drawn uniformly in the region (kept 0.25 m inside), sometimes a pause.
      std::mt19937_64 rng(seed);
      const auto& r = path.region;
      const double margin = std::min({0.25, (r[2] - r[0]) / 4, (r[3] - r[1]) / 4});
      std::uniform_real_distribution<double> ux(r[0] + margin, r[2] - margin);
      std::uniform_real_distribution<double> uy(r[1] + margin, r[3] - margin);
      std::uniform_real_distribution<double> u(0, 1);
      keys.push_back({start_s, {ux(rng), uy(rng)}, 0});
      while (keys.back().t < end) {
        Eigen::Vector2d next(ux(rng), uy(rng));
        for (int tries = 0; tries < 8 && (next - keys.back().xy).norm() < 1.0; ++tries) {
          next = {ux(rng), uy(rng)};
        }
        walk_to(keys, next, v);
        if (u(rng) < 0.25) stand(keys, 0.5 + 2.0 * u(rng));
      }
      break;
    }
    case PathSpec::Kind::kDoorway: {
      const auto a = path.points[0].xy, b = path.points[1].xy;
      const double crossing = (b - a).norm() / v;
      keys.push_back({start_s, a, 0});
      walk_to(keys, b, v);
      if (path.every_s > 0) {
        const double every = std::max(path.every_s, crossing + 0.1);
        bool to_a = true;
        for (double t = start_s + every; t < end; t += every, to_a = !to_a) {
          stand(keys, t - keys.back().t);
          walk_to(keys, to_a ? a : b, v);
        }
      }
      break;
    }
    case PathSpec::Kind::kUTurn: {
      const auto a = path.points[0].xy, b = path.points[1].xy;
      keys.push_back({start_s, a, 0});
      walk_to(keys, a + (b - a) * path.turn_at, v);
      stand(keys, 0.4);  // turning on the spot
      walk_to(keys, a, v);
      break;
    }
    case PathSpec::Kind::kSpin: {
      // One turn is a lap: the spin goes on past duration_s, as looped paths do.
      const Eigen::Vector2d at = path.points.empty() ? Eigen::Vector2d::Zero() : path.points[0].xy;
      const double rate = path.turn_rate_rad_s;
      keys.push_back({start_s, at, 0, path.heading_rad, 0});
      if (rate == 0) return Trajectory(std::move(keys), false, Heading::kKeys);
      keys.push_back({start_s + 2 * kPi / std::fabs(rate), at, 0,
                      path.heading_rad + std::copysign(2 * kPi, rate), 2 * kPi});
      return Trajectory(std::move(keys), true, Heading::kKeys);
    }
  }
  if (path.turn_rate_rad_s > 0) {
    return Trajectory(with_turns(keys, periodic, path.turn_rate_rad_s), periodic, Heading::kKeys);
  }
  return Trajectory(std::move(keys), periodic);
}

Trajectory::Sample Trajectory::at(double t) const {
  Sample s;
  if (keys_.empty()) return s;
  double local = t;
  std::size_t laps = 0;
  const double t0 = keys_.front().t, period = keys_.back().t - t0;
  if (periodic_ && t > t0 && period > 0) {
    laps = static_cast<std::size_t>((t - t0) / period);
    local = t - static_cast<double>(laps) * period;
  }
  const double lap_length = keys_.back().walked_m;
  // The segment containing `local`: the first key after it, minus one.
  const auto after = std::upper_bound(keys_.begin(), keys_.end(), local,
                                      [](double x, const TimedPoint& k) { return x < k.t; });
  // Heading: the direction of the latest segment with motion at or before this one.
  auto heading_before = [&](std::size_t seg) {
    for (std::size_t i = seg + 1; i-- > 0;) {
      if (i + 1 >= keys_.size()) continue;
      const Eigen::Vector2d d = keys_[i + 1].xy - keys_[i].xy;
      if (d.norm() > 1e-9) return std::atan2(d.y(), d.x());
    }
    for (std::size_t i = 0; i + 1 < keys_.size(); ++i) {  // standing at the start: face the path
      const Eigen::Vector2d d = keys_[i + 1].xy - keys_[i].xy;
      if (d.norm() > 1e-9) return std::atan2(d.y(), d.x());
    }
    return 0.0;
  };
  // With turns, the keys' headings: each lap adds what one lap turns (a multiple of 2 pi).
  const bool keyed = heading_ == Heading::kKeys;
  const double lap_heading = keys_.back().heading_rad - keys_.front().heading_rad;
  const double lap_turned = keys_.back().turned_rad;
  const auto keyed_at = [&](double heading, double turned) {
    s.heading_rad = std::remainder(heading + static_cast<double>(laps) * lap_heading, 2 * kPi);
    s.turned_rad = turned + static_cast<double>(laps) * lap_turned;
  };
  if (after == keys_.begin()) {
    s.xy = keys_.front().xy;
    if (keyed) {
      keyed_at(keys_.front().heading_rad, keys_.front().turned_rad);
    } else {
      s.heading_rad = heading_before(0);
    }
    return s;
  }
  if (after == keys_.end()) {
    s.xy = keys_.back().xy;
    s.walked_m = keys_.back().walked_m + static_cast<double>(laps) * lap_length;
    if (keyed) {
      keyed_at(keys_.back().heading_rad, keys_.back().turned_rad);
    } else {
      s.heading_rad = heading_before(keys_.size() - 2);
    }
    return s;
  }
  const auto i = static_cast<std::size_t>(after - keys_.begin()) - 1;
  const auto& a = keys_[i];
  const auto& b = keys_[i + 1];
  const double span = b.t - a.t;
  const double f = span > 0 ? (local - a.t) / span : 1;
  s.xy = a.xy + (b.xy - a.xy) * f;
  s.walked_m = a.walked_m + (b.walked_m - a.walked_m) * f + static_cast<double>(laps) * lap_length;
  if (span > 0) s.velocity = (b.xy - a.xy) / span;
  if (keyed) {
    keyed_at(a.heading_rad + (b.heading_rad - a.heading_rad) * f,
             a.turned_rad + (b.turned_rad - a.turned_rad) * f);
    if (span > 0) s.yaw_rate_rad_s = (b.heading_rad - a.heading_rad) / span;
  } else {
    s.heading_rad = heading_before(i);
  }
  return s;
}

std::vector<BodyPart> body_parts(const PersonState& p) {
  const double h = p.height_m;
  const Eigen::Vector3d base(p.xy.x(), p.xy.y(), 0);
  const Eigen::Vector3d fwd(std::cos(p.yaw_rad), std::sin(p.yaw_rad), 0);
  const Eigen::Vector3d left(-std::sin(p.yaw_rad), std::cos(p.yaw_rad), 0);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const double hip = 0.50 * h, shoulder = 0.81 * h, head_r = 0.065 * h;
  const double swing = 0.45 * std::min(1.0, p.speed_mps / 1.2) * std::sin(p.gait_phase_rad);
  std::vector<BodyPart> parts;
  parts.reserve(9);
  constexpr double kLegR = 0.065, kArmR = 0.045;
  for (const double side : {1.0, -1.0}) {
    const double leg_angle = side * swing;
    const double leg = hip - kLegR;
    const Eigen::Vector3d hip_joint = base + left * (0.09 * side) + up * hip;
    const Eigen::Vector3d foot =
        hip_joint + fwd * (std::sin(leg_angle) * leg) - up * (std::cos(leg_angle) * leg);
    parts.push_back({{hip_joint, foot, kLegR}, BodyPart::Kind::kLeg});
    const double arm_angle = -0.8 * leg_angle;
    const double arm = 0.36 * h;
    const Eigen::Vector3d shoulder_joint = base + left * (0.21 * side) + up * (shoulder - 0.03);
    const Eigen::Vector3d hand =
        shoulder_joint + fwd * (std::sin(arm_angle) * arm) - up * (std::cos(arm_angle) * arm);
    parts.push_back({{shoulder_joint, hand, kArmR}, BodyPart::Kind::kArm});
    parts.push_back({{base + left * (0.06 * side) + up * (hip + 0.08),
                      base + left * (0.06 * side) + up * (shoulder - 0.08), 0.13},
                     BodyPart::Kind::kTorso});
  }
  parts.push_back(
      {{base + up * shoulder, base + up * (h - 2 * head_r), 0.05}, BodyPart::Kind::kTorso});
  const Eigen::Vector3d head = base + up * (h - head_r);
  parts.push_back({{head, head, head_r}, BodyPart::Kind::kHead});
  return parts;
}

Motion::Motion(Scenario scenario) : scenario_(std::move(scenario)) {
  for (const auto& p : scenario_.people) {
    paths_.push_back(p.beside ? Trajectory()
                              : Trajectory::from_path(p.path, p.start_s, scenario_.duration_s,
                                                      scenario_.seed * 1000003 + p.id));
  }
  if (scenario_.robot) {
    robot_path_ = Trajectory::from_path(scenario_.robot->path, 0, scenario_.duration_s,
                                        scenario_.seed * 1000003 + 999);
  }
}

std::vector<PersonState> Motion::people(double t) const {
  std::vector<PersonState> out;
  out.reserve(scenario_.people.size());
  for (std::size_t i = 0; i < scenario_.people.size(); ++i) {
    const auto& spec = scenario_.people[i];
    PersonState s;
    s.id = spec.id;
    s.height_m = spec.height_m;
    s.present = t >= spec.start_s && (spec.end_s < 0 || t < spec.end_s);
    Trajectory::Sample sample;
    if (spec.beside) {
      const auto leader = std::find_if(scenario_.people.begin(), scenario_.people.end(),
                                       [&](const Person& q) { return q.id == *spec.beside; });
      if (leader == scenario_.people.end()) continue;
      const auto& path = paths_[static_cast<std::size_t>(leader - scenario_.people.begin())];
      // The side is taken from the leader's course around now (from where it was to where it
      // will be, over a window widened until it spans 0.6 m), not its heading this instant: at a
      // corner, paused or not, the course turns gradually and the companion walks round an arc.
      const auto beside_at = [&](double when, double* heading_out) {
        const auto lead = path.at(when);
        double heading = lead.heading_rad;
        for (double window = 0.5; window <= 6.0; window += 0.05) {
          const Eigen::Vector2d course = path.at(when + window).xy - path.at(when - window).xy;
          if (course.norm() >= 0.6) {
            heading = std::atan2(course.y(), course.x());
            break;
          }
        }
        if (heading_out != nullptr) *heading_out = heading;
        return Eigen::Vector2d(lead.xy + Eigen::Vector2d(-std::sin(heading), std::cos(heading)) *
                                             spec.beside_offset_m);
      };
      sample = path.at(t);
      sample.xy = beside_at(t, &sample.heading_rad);
      sample.velocity = (beside_at(t + 0.05, nullptr) - beside_at(t - 0.05, nullptr)) / 0.1;
    } else {
      sample = paths_[i].at(t);
    }
    s.xy = sample.xy;
    s.velocity = s.present ? sample.velocity : Eigen::Vector2d::Zero();
    s.yaw_rad = sample.heading_rad;
    s.speed_mps = s.velocity.norm();
    s.gait_phase_rad = std::fmod(sample.walked_m / kStrideM, 1.0) * 2 * kPi;
    out.push_back(s);
  }
  return out;
}

std::optional<RobotState> Motion::robot(double t) const {
  if (!robot_path_) return std::nullopt;
  const auto& spec = *scenario_.robot;
  const auto s = robot_path_->at(t);
  RobotState r;
  const Eigen::AngleAxisd yaw(s.heading_rad, Eigen::Vector3d::UnitZ());
  r.base = Eigen::Translation3d(s.xy.x(), s.xy.y(), 0) * yaw;
  r.marker = Eigen::Translation3d(s.xy.x(), s.xy.y(), spec.marker.centre_height_m) * yaw;
  r.velocity = s.velocity;
  r.walked_m = s.walked_m;
  r.yaw_rate_rad_s = s.yaw_rate_rad_s;
  r.turned_rad = s.turned_rad;
  return r;
}

Eigen::Isometry3d Motion::camera_pose(const Camera& camera, double t) const {
  if (camera.mount != Mount::kRobot) return camera.pose;
  const auto r = robot(t);
  return r ? Eigen::Isometry3d(r->base * camera.base_T_camera) : camera.pose;
}

std::optional<Eigen::Isometry3d> Motion::odometry(double t) const {
  if (!robot_path_ || !scenario_.robot->odometry.enabled) return std::nullopt;
  const auto& od = scenario_.robot->odometry;
  const auto now = robot(t);
  const auto start = robot(0);
  // The drift is a random walk over distance, drawn in 0.1 m steps from the seed: the same
  // distance always has the same error, whatever the sampling rate.
  constexpr double kStep = 0.1;
  const auto steps = static_cast<std::size_t>(now->walked_m / kStep);
  std::mt19937_64 rng(scenario_.seed * 1000003 + 4242);
  std::normal_distribution<double> n(0, 1);
  const double pos_sigma = od.drift_per_m * std::sqrt(kStep);
  const double yaw_sigma = od.yaw_drift_deg_per_m * kPi / 180 * std::sqrt(kStep);
  double ex = 0, ey = 0, eyaw = 0;
  for (std::size_t i = 0; i < steps; ++i) {
    ex += pos_sigma * n(rng);
    ey += pos_sigma * n(rng);
    eyaw += yaw_sigma * n(rng);
  }
  // Turning on the spot: a heading random walk of its own over the angle turned, in 0.1 rad
  // steps from another stream, so that the distance's draws stay what they were without turns.
  if (now->turned_rad > 0 && od.yaw_drift_deg_per_rad > 0) {
    constexpr double kTurnStep = 0.1;
    const auto turn_steps = static_cast<std::size_t>(now->turned_rad / kTurnStep);
    std::mt19937_64 turn_rng(scenario_.seed * 1000003 + 4343);
    std::normal_distribution<double> turn_n(0, 1);  // n may hold a value drawn from rng
    const double turn_sigma = od.yaw_drift_deg_per_rad * kPi / 180 * std::sqrt(kTurnStep);
    for (std::size_t i = 0; i < turn_steps; ++i) eyaw += turn_sigma * turn_n(turn_rng);
  }
  const Eigen::Isometry3d drifted = Eigen::Translation3d(ex, ey, 0) * now->base *
                                    Eigen::AngleAxisd(eyaw, Eigen::Vector3d::UnitZ());
  return start->base.inverse() * drifted;
}

}  // namespace ptg::sim
