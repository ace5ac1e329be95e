#include "components/counter/core/flow_counter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace ptg::counting {
namespace {

constexpr double kMaxAbsentS = 86400;  // keeps absent_ns well inside int64

// stamp - earlier for stamp >= earlier, without signed overflow for any pair of int64 stamps.
std::uint64_t elapsed_ns(std::int64_t earlier, std::int64_t stamp) {
  return static_cast<std::uint64_t>(stamp) - static_cast<std::uint64_t>(earlier);
}

FlowEvent make_event(std::uint32_t track_id, Direction direction, const ZoneSummary& zones,
                     std::int64_t stamp_ns) {
  return FlowEvent{.track_id = track_id,
                   .direction = direction,
                   .entered_ns = zones.first_ns(),
                   .exited_ns = zones.last_ns(),
                   .stamp_ns = stamp_ns};
}

}  // namespace

std::string_view to_string(Direction direction) {
  return direction == Direction::kAToB ? "A_TO_B" : "B_TO_A";
}

std::optional<Direction> direction_from_string(std::string_view name) {
  if (name == "A_TO_B") return Direction::kAToB;
  if (name == "B_TO_A") return Direction::kBToA;
  return std::nullopt;
}

void FlowTotals::add(const FlowEvent& event) {
  if (event.direction == Direction::kAToB) {
    ++a_to_b;
  } else {
    ++b_to_a;
  }
}

FlowTotals totals_of(std::span<const FlowEvent> events) {
  FlowTotals totals;
  for (const FlowEvent& event : events) totals.add(event);
  return totals;
}

void ZoneSummary::add(Zone zone, std::int64_t stamp_ns) {
  if (zone == Zone::kNone) return;
  if (first_zone_ == Zone::kNone) {
    first_zone_ = zone;
    first_ns_ = stamp_ns;
  }
  last_zone_ = zone;
  last_ns_ = stamp_ns;
}

std::optional<Direction> ZoneSummary::direction() const {
  if (first_zone_ == Zone::kA && last_zone_ == Zone::kB) return Direction::kAToB;
  if (first_zone_ == Zone::kB && last_zone_ == Zone::kA) return Direction::kBToA;
  return std::nullopt;
}

std::optional<FlowEvent> classify_trajectory(const Zones& zones, std::uint32_t track_id,
                                             std::span<const TrajectoryPoint> trajectory) {
  ZoneSummary summary;
  std::optional<std::int64_t> last_stamp_ns;
  for (const TrajectoryPoint& point : trajectory) {
    if (!std::isfinite(point.x) || !std::isfinite(point.y)) continue;
    if (last_stamp_ns && point.stamp_ns < *last_stamp_ns) continue;
    last_stamp_ns = point.stamp_ns;
    summary.add(zone_of(zones, FloorPoint{point.x, point.y}), point.stamp_ns);
  }
  const std::optional<Direction> direction = summary.direction();
  if (!direction) return std::nullopt;
  return make_event(track_id, *direction, summary, *last_stamp_ns);
}

std::optional<std::string> params_problem(const FlowCounterParams& params) {
  if (!std::isfinite(params.absent_s) || params.absent_s <= 0 || params.absent_s > kMaxAbsentS) {
    return "absent_s must be in (0, " + std::to_string(kMaxAbsentS) + "] s, got " +
           std::to_string(params.absent_s);
  }
  if (params.max_open_tracks == 0) return std::string("max_open_tracks must be at least 1");
  return std::nullopt;
}

FlowCounter::FlowCounter(Zones zones, FlowCounterParams params, FlowTotals restored)
    : zones_(std::move(zones)), params_(params), totals_(restored) {
  if (auto problem = zones_problem(zones_)) throw std::invalid_argument(*problem);
  if (auto problem = params_problem(params_)) throw std::invalid_argument(*problem);
  absent_ns_ = std::llround(params_.absent_s * 1e9);
}

std::vector<FlowEvent> FlowCounter::update(std::int64_t stamp_ns,
                                           const std::vector<TrackPoint>& tracks) {
  ++stats_.messages;
  std::vector<FlowEvent> events;
  if (last_stamp_ns_ && stamp_ns < *last_stamp_ns_) {
    // A message from the past cannot extend trajectories already summarised up to a later
    // stamp, and taking it would make absences negative: it is dropped. Only a run of them means
    // the clock itself was reset.
    ++stats_.backwards_messages;
    ++consecutive_backwards_;
    if (params_.clock_reset_after == 0 || consecutive_backwards_ < params_.clock_reset_after) {
      return events;
    }
    ++stats_.clock_resets;
    events = complete_all(*last_stamp_ns_);
  }
  consecutive_backwards_ = 0;
  last_stamp_ns_ = stamp_ns;

  for (const TrackPoint& point : tracks) take(point, stamp_ns);

  for (auto it = open_.begin(); it != open_.end();) {
    if (elapsed_ns(it->second.last_seen_ns, stamp_ns) >= static_cast<std::uint64_t>(absent_ns_)) {
      complete(it->first, it->second, stamp_ns, events);
      it = open_.erase(it);
    } else {
      ++it;
    }
  }
  return events;
}

std::vector<FlowEvent> FlowCounter::finish(std::int64_t stamp_ns) {
  const std::int64_t at = last_stamp_ns_ ? std::max(stamp_ns, *last_stamp_ns_) : stamp_ns;
  last_stamp_ns_ = at;
  consecutive_backwards_ = 0;
  return complete_all(at);
}

void FlowCounter::take(const TrackPoint& point, std::int64_t stamp_ns) {
  if (!std::isfinite(point.x) || !std::isfinite(point.y)) {
    ++stats_.nan_points;
    return;
  }
  auto it = open_.find(point.id);
  if (it == open_.end()) {
    if (open_.size() >= params_.max_open_tracks) {
      ++stats_.dropped_points;
      return;
    }
    it = open_.emplace(point.id, OpenTrack{}).first;
  } else if (it->second.last_message == stats_.messages) {
    ++stats_.duplicate_points;
    return;
  }
  OpenTrack& track = it->second;
  track.last_seen_ns = stamp_ns;
  track.last_message = stats_.messages;
  track.confirmed = track.confirmed || point.confirmed;
  // The tentative points before confirmation are the start of the same person's trajectory
  // (a tracker confirms after a few frames, by which time a fast walker may have left zone A), so
  // they count once the track is confirmed. After confirmation an unconfirmed point is a
  // prediction the tracker coasts on (lost): it keeps the trajectory open but is not where the
  // person was seen, so it does not move the ending zone.
  if (point.confirmed || !track.confirmed) {
    track.zones.add(zone_of(zones_, FloorPoint{point.x, point.y}), stamp_ns);
  }
}

void FlowCounter::complete(std::uint32_t id, const OpenTrack& track, std::int64_t stamp_ns,
                           std::vector<FlowEvent>& events) {
  ++stats_.completed_tracks;
  if (!track.confirmed) {
    // Never confirmed: a false detection the tracker never believed in.
    ++stats_.never_confirmed_tracks;
    return;
  }
  if (const std::optional<Direction> direction = track.zones.direction()) {
    events.push_back(make_event(id, *direction, track.zones, stamp_ns));
    totals_.add(events.back());
  }
}

std::vector<FlowEvent> FlowCounter::complete_all(std::int64_t stamp_ns) {
  std::vector<FlowEvent> events;
  for (const auto& [id, track] : open_) complete(id, track, stamp_ns, events);
  open_.clear();
  return events;
}

std::vector<FlowEvent> zone_crossings(const Zones& zones, std::uint32_t id,
                                      std::span<const TrajectoryPoint> trajectory) {
  std::vector<FlowEvent> events;
  Zone current = Zone::kNone;
  std::int64_t last_in_current = 0;
  for (const auto& p : trajectory) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const Zone z = zone_of(zones, {p.x, p.y});
    if (z == Zone::kNone) continue;
    if (current != Zone::kNone && z != current) {
      events.push_back({.track_id = id,
                        .direction = z == Zone::kB ? Direction::kAToB : Direction::kBToA,
                        .entered_ns = last_in_current,
                        .exited_ns = p.stamp_ns,
                        .stamp_ns = last_in_current + (p.stamp_ns - last_in_current) / 2});
    }
    current = z;
    last_in_current = p.stamp_ns;
  }
  return events;
}

std::int64_t crossing_instant(const FlowEvent& event) {
  return event.entered_ns + (event.exited_ns - event.entered_ns) / 2;
}

}  // namespace ptg::counting
