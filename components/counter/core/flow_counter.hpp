// The people-flow counter of seed 003 section 2.4.4: each complete trajectory is an entrance
// (A to B), an exit (B to A) or neither, by the zones of its starting and ending points. Fed one
// snapshot of tracks per tracker message; plain C++ with bounded memory.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "components/counter/core/zones.hpp"

namespace ptg::counting {

// One track in one tracker message. `confirmed` is false for tentative tracks (not yet
// confirmed) and for tracks the tracker coasts on prediction (lost).
struct TrackPoint {
  std::uint32_t id = 0;
  double x = 0;  // m, floor frame of the zones
  double y = 0;
  bool confirmed = false;
};

enum class Direction { kAToB, kBToA };  // kAToB: entrance, kBToA: exit (seed 003)

// "A_TO_B" / "B_TO_A": the names the event log and reports use.
[[nodiscard]] std::string_view to_string(Direction direction);
[[nodiscard]] std::optional<Direction> direction_from_string(std::string_view name);

struct FlowEvent {
  std::uint32_t track_id = 0;
  Direction direction = Direction::kAToB;
  std::int64_t entered_ns = 0;  // the first point in the first zone (the trajectory's start)
  std::int64_t exited_ns = 0;   // the last point in the other zone (the trajectory's end)
  std::int64_t stamp_ns = 0;    // when the trajectory was found complete
  bool operator==(const FlowEvent&) const = default;
};

struct FlowTotals {
  std::uint64_t a_to_b = 0;
  std::uint64_t b_to_a = 0;
  [[nodiscard]] std::int64_t net() const {
    return static_cast<std::int64_t>(a_to_b) - static_cast<std::int64_t>(b_to_a);
  }
  void add(const FlowEvent& event);
  bool operator==(const FlowTotals&) const = default;
};

// The totals a list of events adds up to (e.g. the events an event log replays).
[[nodiscard]] FlowTotals totals_of(std::span<const FlowEvent> events);

// What seed 003's rule keeps of a trajectory: the zone of its starting point and of its ending
// point, and when. Points in neither zone are skipped, so a track that appears between the zones
// starts in the first zone it enters, and one that vanishes between them ends in the last zone it
// was in (seed 003 draws the zones to cover where centroids appear and disappear; a track born or
// lost in the gap between them would otherwise never count).
class ZoneSummary {
 public:
  void add(Zone zone, std::int64_t stamp_ns);  // Zone::kNone is skipped
  [[nodiscard]] Zone first_zone() const { return first_zone_; }
  [[nodiscard]] Zone last_zone() const { return last_zone_; }
  [[nodiscard]] std::int64_t first_ns() const { return first_ns_; }
  [[nodiscard]] std::int64_t last_ns() const { return last_ns_; }
  // A then B: kAToB; B then A: kBToA; anything else (A..A, B..B, never in a zone): nothing. A
  // U-turn A -> B -> A starts and ends in A and so is not a crossing, as seed 003 defines it.
  [[nodiscard]] std::optional<Direction> direction() const;

 private:
  Zone first_zone_ = Zone::kNone;
  Zone last_zone_ = Zone::kNone;
  std::int64_t first_ns_ = 0;
  std::int64_t last_ns_ = 0;
};

// One point of a complete trajectory, e.g. of the ground truth.
struct TrajectoryPoint {
  std::int64_t stamp_ns = 0;
  double x = 0;
  double y = 0;
};

// The event one complete trajectory makes, by the counter's own rule, so that truth events derive
// from ground-truth trajectories with the same definition. Points are taken in the order given;
// as in FlowCounter, a NaN point and a point older than the previous one taken are skipped. The
// event's stamp_ns is the stamp of the last point taken (truth has no absence delay).
[[nodiscard]] std::optional<FlowEvent> classify_trajectory(
    const Zones& zones, std::uint32_t track_id, std::span<const TrajectoryPoint> trajectory);

// Every crossing a person really made: each time their zone changes from A to B or from B to A
// (points in neither zone skipped), whether or not they then left a camera's view. The ground
// truth of `pteval flow`: a person who walks through a door and back is two events, a U-turn
// none. entered_ns: the last point in the zone left; exited_ns: the first point in the zone
// reached; stamp_ns: the instant of the crossing, halfway between them.
[[nodiscard]] std::vector<FlowEvent> zone_crossings(const Zones& zones, std::uint32_t id,
                                                    std::span<const TrajectoryPoint> trajectory);

// The instant a counted event stands for: halfway between its start and its end, comparable
// with zone_crossings()' stamp when the zones are symmetric about the door.
[[nodiscard]] std::int64_t crossing_instant(const FlowEvent& event);

struct FlowCounterParams {
  // A trajectory is complete once its id has been missing from the messages for this long, by
  // message stamps (seed 003: "whose centroid has already disappeared from the scene").
  double absent_s = 0.5;
  // Open (incomplete) trajectories kept at most; points of new ids beyond it are dropped.
  std::size_t max_open_tracks = 10000;
  // After this many consecutive messages older than the last one taken, the clock is taken to
  // have been reset (a sensor restart, a replay that loops): the open trajectories are completed
  // at the last stamp of the old timeline and counting goes on in the new one. 0: never.
  std::uint32_t clock_reset_after = 30;
};

[[nodiscard]] std::optional<std::string> params_problem(const FlowCounterParams& params);

// What the counter skipped or dropped, for health reporting.
struct FlowCounterStats {
  std::uint64_t messages = 0;
  std::uint64_t backwards_messages = 0;  // older than the last message taken: ignored
  std::uint64_t clock_resets = 0;
  std::uint64_t nan_points = 0;        // a non-finite position: the point is ignored
  std::uint64_t duplicate_points = 0;  // an id twice in one message: the later ones are ignored
  std::uint64_t dropped_points = 0;    // a new id while max_open_tracks are open
  std::uint64_t completed_tracks = 0;
  std::uint64_t never_confirmed_tracks = 0;  // completed without a confirmed point: no event
};

class FlowCounter {
 public:
  // Throws std::invalid_argument naming the problem with the zones or the params. `restored`:
  // the totals to start from, e.g. totals_of() the events an EventLog replayed.
  explicit FlowCounter(Zones zones, FlowCounterParams params = {}, FlowTotals restored = {});

  // One tracker message: every track it holds. Returns the events of the trajectories this
  // message completes, in track id order.
  std::vector<FlowEvent> update(std::int64_t stamp_ns, const std::vector<TrackPoint>& tracks);
  // Completes every open trajectory (shutdown): their events, stamped max(stamp_ns, last stamp).
  std::vector<FlowEvent> finish(std::int64_t stamp_ns);

  [[nodiscard]] const FlowTotals& totals() const { return totals_; }
  [[nodiscard]] const FlowCounterStats& stats() const { return stats_; }
  [[nodiscard]] std::size_t open_tracks() const { return open_.size(); }
  [[nodiscard]] const Zones& zones() const { return zones_; }

 private:
  struct OpenTrack {
    std::int64_t last_seen_ns = 0;
    std::uint64_t last_message = 0;  // stats_.messages when last seen, to find duplicates
    bool confirmed = false;          // has had a confirmed point
    ZoneSummary zones;
  };

  void take(const TrackPoint& point, std::int64_t stamp_ns);
  void complete(std::uint32_t id, const OpenTrack& track, std::int64_t stamp_ns,
                std::vector<FlowEvent>& events);
  std::vector<FlowEvent> complete_all(std::int64_t stamp_ns);

  Zones zones_;
  FlowCounterParams params_;
  std::int64_t absent_ns_ = 0;
  FlowTotals totals_;
  FlowCounterStats stats_;
  std::optional<std::int64_t> last_stamp_ns_;
  std::uint32_t consecutive_backwards_ = 0;
  std::map<std::uint32_t, OpenTrack> open_;  // ordered: events come out in id order
};

}  // namespace ptg::counting
