// The multi-camera people tracker on the floor (seeds 003 and 004): detections from any number
// of cameras wait in a reorder window and are fused in stamp order, one message at a time; each
// person is a constant-velocity Kalman filter; association is global (Hungarian) or seed 003's
// greedy method, gated by Mahalanobis distance and by v_max * dT. Plain C++: the adapter
// (tracker.people) turns Detections into DetectionBatch and snapshots into Tracks.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "components/tracker/core/kalman.hpp"

namespace ptg::tracking {

enum class Association { kHungarian, kGreedy };
enum class TrackState { kTentative, kConfirmed, kLost };

struct TrackerConfig {
  NoiseParams noise;
  Association association = Association::kHungarian;
  // A detection may join a track when its squared Mahalanobis distance is below this
  // chi-square quantile (2 degrees of freedom: 9.21 keeps 99% of true pairs) ...
  double gate_chi2 = 9.21;
  // ... and it lies within gate_m + v_max * (time since the track's last detection): seed 003's
  // d_max = v_max dT (eq. 2.12), with a floor for the measurement noise of one frame.
  double gate_m = 0.5;
  double v_max_mps = 2.0;
  // Weight of (1 - confidence) in the association cost, so that among detections at equal
  // distance the more certain one wins; confidences are clamped to [0, 1].
  double confidence_weight = 2.0;
  double min_new_confidence = 0.0;  // a detection below this never starts a track
  // Tentative -> confirmed, and lost -> confirmed again, after this many detections in a row,
  // each within confirm_gap_s of the previous: a person in view is detected many times a second,
  // while false detections fall into a young or lost track's wide gate only now and then.
  // A tentative track unseen for longer than confirm_gap_s can no longer be confirmed by its
  // history and is deleted: left alive, its widening gate would take the next person who comes
  // near and hand them a track that was born elsewhere.
  int confirm_hits = 3;
  double confirm_gap_s = 0.2;
  double lost_after_s = 0.5;    // a confirmed track unseen this long is lost
  double delete_after_s = 5.0;  // this long after its last detection while confirmed: deleted
  // No new track within this distance of an existing one: a person seen by two cameras at the
  // border of their fields of view must stay one track (a known OpenPTrack complaint).
  double duplicate_radius_m = 0.4;
  // Two confirmed tracks closer than duplicate_radius_m for this long are one person: the
  // younger id is merged into the older.
  double merge_after_s = 0.5;
  double reorder_window_s = 0.1;  // how long a message may be late and still be used
  double max_future_s = 2.0;      // messages stamped further ahead of the clock are refused
  std::size_t max_tracks = 64;
  std::size_t max_detections_per_message = 256;  // beyond: the least confident are dropped
  std::size_t max_buffered_messages = 4096;      // reorder window capacity
  double initial_speed_sigma_mps = 1.0;

  // Empty when consistent, else a line per problem naming the field.
  std::vector<std::string> problems() const;
};

struct Measurement {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // world, m
  double height_m = 0;
  double confidence = 1;
};

// One camera's detections of one frame.
struct DetectionBatch {
  std::int64_t stamp_ns = 0;
  std::string source;          // camera or component: duplicate sequence numbers are per source
  std::uint64_t sequence = 0;  // the message's header sequence number
  std::vector<Measurement> items;
};

struct TrackSnapshot {
  std::uint32_t id = 0;
  TrackState state = TrackState::kTentative;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
  Eigen::Matrix2d position_cov = Eigen::Matrix2d::Identity();
  double centroid_z = 0;
  double height_m = 0;
  double confidence = 0;
  double age_s = 0;
  double since_update_s = 0;
};

// Everything refused or changed on the way, for the component's status and logs.
struct TrackerCounters {
  std::uint64_t messages = 0;            // accepted into the reorder window
  std::uint64_t detections = 0;          // used by a fusion step
  std::uint64_t late_messages = 0;       // older than what was already fused
  double latest_late_s = 0;              // of those, the oldest on arrival: now minus its stamp, s
  std::uint64_t future_messages = 0;     // further than max_future_s ahead of the clock
  std::uint64_t duplicate_messages = 0;  // a sequence number seen twice from one source
  std::uint64_t overflow_messages = 0;   // reorder window full: the oldest was fused early
  std::uint64_t invalid_detections = 0;  // NaN or infinite positions, heights or confidences
  std::uint64_t flood_dropped = 0;       // beyond max_detections_per_message
  std::uint64_t suppressed_new = 0;      // would have started a track next to an existing one
  std::uint64_t refused_new = 0;         // would have started a track past max_tracks
  std::uint64_t merged_tracks = 0;
  std::uint64_t clock_backwards = 0;  // advance() called with an older time
  std::uint64_t tracks_started = 0;
  std::uint64_t tracks_confirmed = 0;
  std::uint64_t tracks_deleted = 0;
};

class MultiTargetTracker {
 public:
  explicit MultiTargetTracker(TrackerConfig config);  // throws std::invalid_argument

  // Queues a message; `now_ns` is the clock when it arrived (refuses the far future).
  // Returns false when the message was refused (late, future, duplicate), as counted.
  bool add(DetectionBatch batch, std::int64_t now_ns);

  // Fuses every queued message stamped at or before now_ns - reorder_window, then brings the
  // tracks to that time. Returns the tracks as they are then, with the time they describe.
  struct Output {
    std::int64_t stamp_ns = 0;
    std::vector<TrackSnapshot> tracks;
  };
  Output advance(std::int64_t now_ns);

  // Fuses everything still queued (a clean stop).
  Output flush();

  const TrackerCounters& counters() const { return counters_; }
  const TrackerConfig& config() const { return config_; }

 private:
  struct Track {
    std::uint32_t id = 0;
    TrackState state = TrackState::kTentative;
    ConstantVelocityFilter filter;
    std::int64_t time_ns = 0;  // the filter's time
    std::int64_t first_ns = 0;
    std::int64_t last_update_ns = 0;
    // The last detection of a streak of confirm_hits in a row: the track is lost lost_after_s
    // and deleted delete_after_s after it, whatever stray detections it picks up meanwhile.
    std::int64_t last_confirmed_ns = 0;
    int hits = 0;
    int streak = 0;  // detections in a row, each within confirm_gap_s of the one before
    double centroid_z = 0;
    double height_m = 0;
    double confidence = 0;
  };

  void fuse(const DetectionBatch& batch);
  std::vector<Measurement> usable(const DetectionBatch& batch);
  void predict_all(std::int64_t stamp_ns);
  void start_track(const Measurement& m, std::int64_t stamp_ns);
  void update_lifecycle(std::int64_t now_ns);
  void merge_duplicates(std::int64_t now_ns);
  Output snapshot(std::int64_t stamp_ns) const;

  TrackerConfig config_;
  std::vector<Track> tracks_;
  std::multimap<std::int64_t, DetectionBatch> pending_;  // by stamp
  std::map<std::string, std::uint64_t> last_sequence_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::int64_t> close_since_;
  std::optional<std::int64_t> fused_until_ns_;  // nothing stamped before this is used any more
  std::optional<std::int64_t> last_now_ns_;
  std::uint32_t next_id_ = 1;
  TrackerCounters counters_;
};

const char* to_string(TrackState state);

}  // namespace ptg::tracking
