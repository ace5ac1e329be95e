#include "components/tracker/core/tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "components/util/core/assignment.hpp"

namespace ptg::tracking {
namespace {

constexpr double kNsPerS = 1e9;

double seconds(std::int64_t ns) {
  return static_cast<double>(ns) / kNsPerS;
}
std::int64_t nanoseconds(double s) {
  return static_cast<std::int64_t>(std::llround(s * kNsPerS));
}

bool finite(const Measurement& m) {
  return m.centroid.allFinite() && std::isfinite(m.height_m) && std::isfinite(m.confidence);
}

void require(std::vector<std::string>& problems, bool ok, const std::string& text) {
  if (!ok) problems.push_back(text);
}

}  // namespace

const char* to_string(TrackState state) {
  switch (state) {
    case TrackState::kTentative:
      return "tentative";
    case TrackState::kConfirmed:
      return "confirmed";
    case TrackState::kLost:
      return "lost";
  }
  return "unknown";
}

std::vector<std::string> TrackerConfig::problems() const {
  std::vector<std::string> p;
  require(p, noise.accel_density > 0, "accel_density must be > 0 m^2/s^3");
  const Eigen::LLT<Eigen::Matrix2d> llt(noise.measurement_cov);
  require(p, noise.measurement_cov.allFinite() && llt.info() == Eigen::Success,
          "measurement covariance must be symmetric positive definite (m^2)");
  require(p, gate_chi2 > 0, "gate_chi2 must be > 0");
  require(p, gate_m > 0, "gate_m must be > 0 m");
  require(p, v_max_mps >= 0, "v_max must be >= 0 m/s");
  require(p, confirm_hits >= 1, "confirm_hits must be >= 1");
  require(p, confirm_gap_s > 0, "confirm_gap_s must be > 0 s");
  require(p, lost_after_s > 0, "lost_after_s must be > 0 s");
  require(p, delete_after_s >= lost_after_s, "delete_after_s must be >= lost_after_s");
  require(p, reorder_window_s >= 0, "reorder_window_s must be >= 0 s");
  require(p, max_tracks >= 1, "max_tracks must be >= 1");
  require(p, max_detections_per_message >= 1, "max_detections_per_message must be >= 1");
  require(p, max_buffered_messages >= 1, "max_buffered_messages must be >= 1");
  return p;
}

MultiTargetTracker::MultiTargetTracker(TrackerConfig config) : config_(std::move(config)) {
  const auto problems = config_.problems();
  if (problems.empty()) return;
  std::string text = "tracker configuration:";
  for (const auto& p : problems) text += " " + p + ";";
  throw std::invalid_argument(text);
}

bool MultiTargetTracker::add(DetectionBatch batch, std::int64_t now_ns) {
  if (fused_until_ns_ && batch.stamp_ns < *fused_until_ns_) {
    ++counters_.late_messages;
    counters_.latest_late_s =
        std::max(counters_.latest_late_s, static_cast<double>(now_ns - batch.stamp_ns) * 1e-9);
    return false;
  }
  if (batch.stamp_ns > now_ns + nanoseconds(config_.max_future_s)) {
    ++counters_.future_messages;
    return false;
  }
  const auto last = last_sequence_.find(batch.source);
  if (last != last_sequence_.end() && last->second == batch.sequence) {
    ++counters_.duplicate_messages;
    return false;
  }
  // A lower number than before is a restarted source, not a duplicate.
  last_sequence_[batch.source] = batch.sequence;
  ++counters_.messages;
  const std::int64_t stamp = batch.stamp_ns;
  pending_.emplace(stamp, std::move(batch));
  while (pending_.size() > config_.max_buffered_messages) {
    ++counters_.overflow_messages;
    const auto oldest = pending_.begin();
    fuse(oldest->second);
    fused_until_ns_ = oldest->first;
    pending_.erase(oldest);
  }
  return true;
}

MultiTargetTracker::Output MultiTargetTracker::advance(std::int64_t now_ns) {
  if (last_now_ns_ && now_ns < *last_now_ns_) {
    // The clock stepped back: keep the time already reached rather than rewind the filters.
    ++counters_.clock_backwards;
    now_ns = *last_now_ns_;
  }
  last_now_ns_ = now_ns;
  std::int64_t horizon = now_ns - nanoseconds(config_.reorder_window_s);
  if (fused_until_ns_) horizon = std::max(horizon, *fused_until_ns_);
  while (!pending_.empty() && pending_.begin()->first <= horizon) {
    fuse(pending_.begin()->second);
    pending_.erase(pending_.begin());
  }
  fused_until_ns_ = horizon;
  predict_all(horizon);
  update_lifecycle(horizon);
  merge_duplicates(horizon);
  return snapshot(horizon);
}

MultiTargetTracker::Output MultiTargetTracker::flush() {
  std::int64_t horizon = fused_until_ns_.value_or(0);
  while (!pending_.empty()) {
    horizon = std::max(horizon, pending_.begin()->first);
    fuse(pending_.begin()->second);
    pending_.erase(pending_.begin());
  }
  fused_until_ns_ = horizon;
  predict_all(horizon);
  update_lifecycle(horizon);
  return snapshot(horizon);
}

std::vector<Measurement> MultiTargetTracker::usable(const DetectionBatch& batch) {
  std::vector<Measurement> items;
  items.reserve(std::min(batch.items.size(), config_.max_detections_per_message));
  for (const auto& m : batch.items) {
    if (finite(m)) {
      items.push_back(m);
    } else {
      ++counters_.invalid_detections;
    }
  }
  if (items.size() > config_.max_detections_per_message) {
    std::stable_sort(items.begin(), items.end(), [](const Measurement& a, const Measurement& b) {
      return a.confidence > b.confidence;
    });
    counters_.flood_dropped += items.size() - config_.max_detections_per_message;
    items.resize(config_.max_detections_per_message);
  }
  return items;
}

void MultiTargetTracker::predict_all(std::int64_t stamp_ns) {
  for (auto& t : tracks_) {
    if (stamp_ns > t.time_ns) {
      t.filter.predict(seconds(stamp_ns - t.time_ns));
      t.time_ns = stamp_ns;
    }
  }
}

void MultiTargetTracker::fuse(const DetectionBatch& batch) {
  const auto items = usable(batch);
  predict_all(batch.stamp_ns);
  util::CostMatrix costs(tracks_.size(), items.size(), 0.0);
  // Above every allowed cost: gate_chi2 + ln|S| (bounded below by ln|R|) + confidence term.
  constexpr double kRefused = 1e300;
  for (std::size_t r = 0; r < tracks_.size(); ++r) {
    const Track& t = tracks_[r];
    const double reach =
        config_.gate_m + config_.v_max_mps * seconds(batch.stamp_ns - t.last_update_ns);
    for (std::size_t c = 0; c < items.size(); ++c) {
      const Eigen::Vector2d z = items[c].centroid.head<2>();
      const Innovation in = t.filter.innovation(z);
      if (in.mahalanobis2 > config_.gate_chi2 || in.residual.norm() > reach) {
        costs.at(r, c) = kRefused;
        continue;
      }
      const double confidence = std::clamp(items[c].confidence, 0.0, 1.0);
      costs.at(r, c) = in.mahalanobis2 + in.log_det + config_.confidence_weight * (1 - confidence);
    }
  }
  const double gate = kRefused / 2;
  const auto pairs = config_.association == Association::kHungarian ? util::hungarian(costs, gate)
                                                                    : util::greedy(costs, gate);
  std::vector<bool> used(items.size(), false);
  for (std::size_t r = 0; r < tracks_.size(); ++r) {
    if (pairs[r] == util::kUnassigned) continue;
    const auto c = static_cast<std::size_t>(pairs[r]);
    used[c] = true;
    Track& t = tracks_[r];
    const Measurement& m = items[c];
    t.filter.update(m.centroid.head<2>());
    const bool in_a_row = seconds(batch.stamp_ns - t.last_update_ns) <= config_.confirm_gap_s;
    t.streak = in_a_row ? t.streak + 1 : 1;
    t.last_update_ns = batch.stamp_ns;
    ++t.hits;
    // Running means: height and confidence are steady per person, noisy per frame.
    const double w = 1.0 / std::min(t.hits, 30);
    t.centroid_z += w * (m.centroid.z() - t.centroid_z);
    t.height_m += w * (m.height_m - t.height_m);
    t.confidence += w * (std::clamp(m.confidence, 0.0, 1.0) - t.confidence);
    if (t.state != TrackState::kConfirmed && t.streak >= config_.confirm_hits) {
      if (t.state == TrackState::kTentative) ++counters_.tracks_confirmed;
      t.state = TrackState::kConfirmed;
    }
    // Only a detection in a row counts as seeing the person: a stray one after a gap moves the
    // filter but does not keep the track confirmed.
    if (t.state == TrackState::kConfirmed && t.streak >= config_.confirm_hits) {
      t.last_confirmed_ns = batch.stamp_ns;
    }
  }
  counters_.detections += items.size();
  for (std::size_t c = 0; c < items.size(); ++c) {
    if (!used[c]) start_track(items[c], batch.stamp_ns);
  }
}

void MultiTargetTracker::start_track(const Measurement& m, std::int64_t stamp_ns) {
  if (m.confidence < config_.min_new_confidence) return;
  const Eigen::Vector2d z = m.centroid.head<2>();
  for (const auto& t : tracks_) {
    if ((t.filter.position() - z).norm() < config_.duplicate_radius_m) {
      ++counters_.suppressed_new;
      return;
    }
  }
  if (tracks_.size() >= config_.max_tracks) {
    ++counters_.refused_new;
    return;
  }
  Track t{.id = next_id_++,
          .state = config_.confirm_hits <= 1 ? TrackState::kConfirmed : TrackState::kTentative,
          .filter = ConstantVelocityFilter(z, config_.noise, config_.initial_speed_sigma_mps),
          .time_ns = stamp_ns,
          .first_ns = stamp_ns,
          .last_update_ns = stamp_ns,
          .last_confirmed_ns = stamp_ns,
          .hits = 1,
          .streak = 1,
          .centroid_z = m.centroid.z(),
          .height_m = m.height_m,
          .confidence = std::clamp(m.confidence, 0.0, 1.0)};
  if (t.state == TrackState::kConfirmed) ++counters_.tracks_confirmed;
  ++counters_.tracks_started;
  tracks_.push_back(std::move(t));
}

void MultiTargetTracker::update_lifecycle(std::int64_t now_ns) {
  std::erase_if(tracks_, [&](Track& t) {
    const double unseen = seconds(now_ns - t.last_update_ns);
    const bool gone = t.state == TrackState::kTentative
                          ? unseen > config_.confirm_gap_s
                          : seconds(now_ns - t.last_confirmed_ns) > config_.delete_after_s;
    if (gone) {
      ++counters_.tracks_deleted;
      return true;
    }
    if (t.state == TrackState::kConfirmed &&
        seconds(now_ns - t.last_confirmed_ns) > config_.lost_after_s) {
      t.state = TrackState::kLost;
    }
    return false;
  });
}

void MultiTargetTracker::merge_duplicates(std::int64_t now_ns) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::int64_t> still_close;
  std::vector<std::uint32_t> merged;
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    for (std::size_t j = i + 1; j < tracks_.size(); ++j) {
      const Track& a = tracks_[i];
      const Track& b = tracks_[j];
      if (a.state != TrackState::kConfirmed || b.state != TrackState::kConfirmed) continue;
      if ((a.filter.position() - b.filter.position()).norm() >= config_.duplicate_radius_m) {
        continue;
      }
      const auto key = std::pair(std::min(a.id, b.id), std::max(a.id, b.id));
      const auto known = close_since_.find(key);
      const std::int64_t since = known == close_since_.end() ? now_ns : known->second;
      still_close[key] = since;
      if (seconds(now_ns - since) >= config_.merge_after_s) merged.push_back(key.second);
    }
  }
  close_since_ = std::move(still_close);
  if (merged.empty()) return;
  // Ids grow with age, so the larger id of a pair is the younger track.
  const auto before = tracks_.size();
  std::erase_if(tracks_, [&](const Track& t) {
    return std::find(merged.begin(), merged.end(), t.id) != merged.end();
  });
  counters_.merged_tracks += before - tracks_.size();
  counters_.tracks_deleted += before - tracks_.size();
}

MultiTargetTracker::Output MultiTargetTracker::snapshot(std::int64_t stamp_ns) const {
  Output out;
  out.stamp_ns = stamp_ns;
  out.tracks.reserve(tracks_.size());
  for (const auto& t : tracks_) {
    TrackSnapshot s;
    s.id = t.id;
    s.state = t.state;
    s.position = t.filter.position();
    s.velocity = t.filter.velocity();
    s.position_cov = t.filter.covariance().topLeftCorner<2, 2>();
    s.centroid_z = t.centroid_z;
    s.height_m = t.height_m;
    s.confidence = t.confidence;
    s.age_s = seconds(stamp_ns - t.first_ns);
    s.since_update_s = seconds(stamp_ns - t.last_update_ns);
    out.tracks.push_back(s);
  }
  return out;
}

}  // namespace ptg::tracking
