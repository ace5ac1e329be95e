// The plain C++ core of counter.flow (components/counter/core): zones, the seed 003 section 2.4.4
// counting rule on streams of tracker messages, and the event log that keeps the totals across
// restarts and power cuts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "components/counter/core/event_log.hpp"
#include "components/counter/core/flow_counter.hpp"
#include "components/counter/core/zones.hpp"
#include "tests/support/temp_dir.hpp"

namespace ptg::counting {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kFrameNs = 40'000'000;  // 25 messages per second
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Polygon rectangle(double x0, double y0, double x1, double y1) {
  return Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

// A doorway seen from above: A (exterior) for y in [0, 1], B (interior) for y in [2, 3], a gap
// between them.
Zones doorway() {
  return Zones{rectangle(0, 0, 4, 1), rectangle(0, 2, 4, 3)};
}

// One message's tracks, one element per message.
using Frames = std::vector<std::vector<TrackPoint>>;

// A track moving in a straight line from `from` to `to` over `count` messages, all confirmed.
Frames walk(std::uint32_t id, FloorPoint from, FloorPoint to, int count) {
  Frames frames;
  for (int i = 0; i < count; ++i) {
    const double t = count == 1 ? 0 : static_cast<double>(i) / (count - 1);
    frames.push_back(
        {TrackPoint{id, from.x + t * (to.x - from.x), from.y + t * (to.y - from.y), true}});
  }
  return frames;
}

Frames then(Frames first, const Frames& second) {
  first.insert(first.end(), second.begin(), second.end());
  return first;
}

// Message i holds the tracks of message i of each of the runs.
Frames together(const Frames& left, const Frames& right) {
  Frames frames(std::max(left.size(), right.size()));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (i < left.size()) frames[i].insert(frames[i].end(), left[i].begin(), left[i].end());
    if (i < right.size()) frames[i].insert(frames[i].end(), right[i].begin(), right[i].end());
  }
  return frames;
}

Frames empty_frames(int count) {
  return Frames(static_cast<std::size_t>(count));
}

std::int64_t stamp_of(std::size_t message) {
  return static_cast<std::int64_t>(message) * kFrameNs;
}

// Feeds a counter message after message, kFrameNs apart from stamp 0.
class Feed {
 public:
  explicit Feed(FlowCounter& counter, std::size_t first_message = 0)
      : counter_(counter), next_(first_message) {}

  // The frames, one message each; every event they produce.
  std::vector<FlowEvent> frames(const Frames& frames) {
    std::vector<FlowEvent> events;
    for (const auto& frame : frames) {
      const auto produced = counter_.update(stamp_of(next_++), frame);
      events.insert(events.end(), produced.begin(), produced.end());
    }
    return events;
  }
  // The frames, then one second of empty messages so that every trajectory completes.
  std::vector<FlowEvent> run(const Frames& frames) {
    std::vector<FlowEvent> events = this->frames(frames);
    const auto drained = this->frames(empty_frames(25));
    events.insert(events.end(), drained.begin(), drained.end());
    return events;
  }
  [[nodiscard]] std::size_t next_message() const { return next_; }

 private:
  FlowCounter& counter_;
  std::size_t next_;
};

// A fresh counter's whole run from stamp 0.
std::vector<FlowEvent> run(FlowCounter& counter, const Frames& frames) {
  auto events = Feed(counter).run(frames);
  EXPECT_EQ(counter.stats().backwards_messages, 0U) << "the counter was not fresh";
  return events;
}

// ---------------------------------------------------------------------------------------------
// Zones

TEST(Polygon, ContainsTheInsideAndTheBorderButNotTheOutside) {
  const Polygon square = rectangle(0, 0, 2, 2);
  EXPECT_TRUE(contains(square, {1, 1}));
  EXPECT_FALSE(contains(square, {3, 1}));
  EXPECT_FALSE(contains(square, {-0.001, 1}));
  EXPECT_FALSE(contains(square, {1, 2.001}));
  // The border is inside: edges of each side, and vertices.
  EXPECT_TRUE(contains(square, {0, 1}));
  EXPECT_TRUE(contains(square, {2, 1}));
  EXPECT_TRUE(contains(square, {1, 0}));
  EXPECT_TRUE(contains(square, {1, 2}));
  EXPECT_TRUE(contains(square, {0, 0}));
  EXPECT_TRUE(contains(square, {2, 2}));
  // A point computed to lie on a slanted edge, whatever its rounding.
  const Polygon triangle{{{0, 0}, {3, 0}, {0, 7}}};
  for (int i = 1; i < 10; ++i) {
    const double t = i / 10.0;
    EXPECT_TRUE(contains(triangle, {3 * (1 - t), 7 * t})) << t;
  }
  EXPECT_FALSE(contains(square, {kNaN, 1}));
}

TEST(Polygon, ConcavePolygonLeavesItsNotchOutside) {
  // A U: two arms x in [0,1] and [3,4], joined for y in [0,1]; the notch is x in (1,3), y > 1.
  const Polygon u{{{0, 0}, {4, 0}, {4, 4}, {3, 4}, {3, 1}, {1, 1}, {1, 4}, {0, 4}}};
  ASSERT_EQ(polygon_problem(u), std::nullopt);
  EXPECT_TRUE(contains(u, {0.5, 3}));
  EXPECT_TRUE(contains(u, {3.5, 3}));
  EXPECT_TRUE(contains(u, {2, 0.5}));
  EXPECT_FALSE(contains(u, {2, 2}));
  EXPECT_FALSE(contains(u, {2, 3.99}));
  // The notch's border is the polygon's border.
  EXPECT_TRUE(contains(u, {2, 1}));
  EXPECT_TRUE(contains(u, {1, 2.5}));
  // Rays through vertices (y = 1 and y = 4 pass through two reflex or top vertices).
  EXPECT_TRUE(contains(u, {0.5, 1}));
  EXPECT_FALSE(contains(u, {-1, 1}));
  EXPECT_FALSE(contains(u, {5, 1}));
  EXPECT_FALSE(contains(u, {2, 4}));
  EXPECT_FALSE(contains(u, {-0.5, 4}));
}

TEST(Polygon, ValidationSaysWhatIsWrong) {
  EXPECT_EQ(polygon_problem(rectangle(0, 0, 1, 1)), std::nullopt);
  const auto problem = [](const Polygon& p) { return polygon_problem(p).value_or("(valid)"); };
  EXPECT_NE(problem(Polygon{{{0, 0}, {1, 0}}}).find("at least 3 vertices"), std::string::npos);
  EXPECT_NE(problem(Polygon{{{0, 0}, {1, 0}, {kNaN, 1}}}).find("vertex 2"), std::string::npos);
  EXPECT_NE(problem(Polygon{{{0, 0}, {1, 0}, {1, 1}, {0, 0}}}).find("repeats the first"),
            std::string::npos);
  EXPECT_NE(problem(Polygon{{{0, 0}, {1, 0}, {1, 0}, {1, 1}}}).find("coincide"), std::string::npos);
  // A bow tie: edges 0 and 2 cross.
  EXPECT_NE(problem(Polygon{{{0, 0}, {1, 1}, {1, 0}, {0, 1}}}).find("cross or touch"),
            std::string::npos);
  // All on one line.
  EXPECT_NE(problem(Polygon{{{0, 0}, {1, 0}, {2, 0}}}).find("fold back"), std::string::npos);
  // A spike that runs back along its own edge.
  EXPECT_NE(problem(Polygon{{{0, 0}, {2, 0}, {1, 0}, {1, 1}}}).find("fold back"),
            std::string::npos);
  // A vertex touching a non-adjacent edge.
  EXPECT_NE(problem(Polygon{{{0, 0}, {4, 0}, {4, 2}, {2, 0}, {0, 2}}}).find("cross or touch"),
            std::string::npos);
  EXPECT_NE(problem(Polygon{{{0, 0}, {1e-4, 0}, {0, 1e-4}}}).find("area"), std::string::npos);
}

TEST(Zones, OverlappingTouchingOrNestedZonesAreRejected) {
  EXPECT_EQ(zones_problem(doorway()), std::nullopt);
  const auto problem = [](const Zones& z) { return zones_problem(z).value_or("(valid)"); };
  EXPECT_NE(problem(Zones{rectangle(0, 0, 4, 2), rectangle(0, 1, 4, 3)}).find("overlap"),
            std::string::npos);
  // Sharing a border: a point on it would be in both.
  EXPECT_NE(problem(Zones{rectangle(0, 0, 4, 1), rectangle(0, 1, 4, 3)}).find("overlap"),
            std::string::npos);
  EXPECT_NE(problem(Zones{rectangle(0, 0, 4, 4), rectangle(1, 1, 2, 2)}).find("B lies inside A"),
            std::string::npos);
  EXPECT_NE(problem(Zones{rectangle(1, 1, 2, 2), rectangle(0, 0, 4, 4)}).find("A lies inside B"),
            std::string::npos);
  EXPECT_EQ(problem(Zones{rectangle(0, 0, 1, 1), Polygon{{{0, 2}, {1, 2}}}}).rfind("zone B: ", 0),
            0U);
  EXPECT_THROW(FlowCounter(Zones{rectangle(0, 0, 4, 2), rectangle(0, 1, 4, 3)}),
               std::invalid_argument);
}

TEST(Zones, ZoneOfAPoint) {
  const Zones zones = doorway();
  EXPECT_EQ(zone_of(zones, {1, 0.5}), Zone::kA);
  EXPECT_EQ(zone_of(zones, {1, 2.5}), Zone::kB);
  EXPECT_EQ(zone_of(zones, {1, 1.5}), Zone::kNone);
  EXPECT_EQ(zone_of(zones, {1, 1}), Zone::kA);  // border of A
  EXPECT_EQ(zone_of(zones, {1, 2}), Zone::kB);  // border of B
  EXPECT_EQ(zone_of(zones, {kNaN, 0.5}), Zone::kNone);
}

// ---------------------------------------------------------------------------------------------
// FlowCounter

TEST(FlowCounter, EntranceIsCountedOnceTheTrackHasBeenAbsentLongEnough) {
  FlowCounter counter(doorway());
  const Frames frames = walk(7, {1, 0.5}, {1, 2.5}, 20);  // messages 0..19
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_TRUE(counter.update(stamp_of(i), frames[i]).empty()) << i;
  }
  // Last seen at message 19; absent_s 0.5 s = 12.5 messages: complete at message 32.
  for (std::size_t i = 20; i < 32; ++i) {
    EXPECT_TRUE(counter.update(stamp_of(i), {}).empty()) << i;
  }
  EXPECT_EQ(counter.open_tracks(), 1U);
  const auto events = counter.update(stamp_of(32), {});
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0], (FlowEvent{.track_id = 7,
                                  .direction = Direction::kAToB,
                                  .entered_ns = stamp_of(0),
                                  .exited_ns = stamp_of(19),
                                  .stamp_ns = stamp_of(32)}));
  EXPECT_EQ(counter.totals(), (FlowTotals{.a_to_b = 1, .b_to_a = 0}));
  EXPECT_EQ(counter.totals().net(), 1);
  EXPECT_EQ(counter.open_tracks(), 0U);  // forgotten once complete
  EXPECT_EQ(counter.stats().completed_tracks, 1U);
}

TEST(FlowCounter, Exit) {
  FlowCounter counter(doorway());
  const auto events = run(counter, walk(3, {2, 2.8}, {2, 0.2}, 20));
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].direction, Direction::kBToA);
  EXPECT_EQ(events[0].entered_ns, stamp_of(0));
  EXPECT_EQ(events[0].exited_ns, stamp_of(19));
  EXPECT_EQ(counter.totals(), (FlowTotals{.a_to_b = 0, .b_to_a = 1}));
  EXPECT_EQ(counter.totals().net(), -1);
}

TEST(FlowCounter, WalkingByInOneZoneIsNoEvent) {
  FlowCounter counter(doorway());
  Feed feed(counter);
  EXPECT_TRUE(feed.run(walk(1, {0.1, 0.5}, {3.9, 0.5}, 30)).empty());
  EXPECT_TRUE(feed.run(walk(2, {0.1, 2.5}, {3.9, 2.5}, 30)).empty());
  EXPECT_EQ(counter.totals(), FlowTotals{});
  EXPECT_EQ(counter.stats().completed_tracks, 2U);
}

TEST(FlowCounter, AUTurnThatStartsAndEndsInAIsNoEvent) {
  // Seed 003 classifies by the starting and ending points only: A -> B -> A is neither.
  FlowCounter counter(doorway());
  const Frames u_turn = then(walk(1, {1, 0.5}, {1, 2.5}, 15), walk(1, {1, 2.5}, {1, 0.5}, 15));
  EXPECT_TRUE(run(counter, u_turn).empty());
  EXPECT_EQ(counter.totals(), FlowTotals{});
}

TEST(FlowCounter, ATrackStartingOutsideBothZonesStartsInTheFirstZoneItEnters) {
  FlowCounter counter(doorway());
  // Appears before A (y = -1), enters A at y = 0, ends in B.
  const Frames frames = walk(5, {1, -1}, {1, 2.5}, 36);  // 0.1 m per message
  const auto events = run(counter, frames);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].direction, Direction::kAToB);
  EXPECT_EQ(events[0].entered_ns, stamp_of(10));  // y = 0.0, A's border
  EXPECT_EQ(events[0].exited_ns, stamp_of(35));
}

TEST(FlowCounter, ATrackEndingOutsideBothZonesEndsInTheLastZoneItWasIn) {
  FlowCounter counter(doorway());
  const Frames frames = walk(5, {1, 0.5}, {1, 4.5}, 41);  // 0.1 m per message, B up to y = 3
  const auto events = run(counter, frames);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].direction, Direction::kAToB);
  EXPECT_EQ(events[0].exited_ns, stamp_of(25));  // y = 3.0, B's border
}

TEST(FlowCounter, ATrackBornInTheGapAndGoingToBIsNoEvent) {
  FlowCounter counter(doorway());
  EXPECT_TRUE(run(counter, walk(5, {1, 1.5}, {1, 2.8}, 20)).empty());
}

TEST(FlowCounter, AFlickerShorterThanAbsentSDoesNotCompleteTheTrajectory) {
  FlowCounter counter(doorway());
  // A -> gap, missing for 10 messages (0.4 s < 0.5 s), then gap -> B. Completed early, the two
  // halves would be A..A and B..B: no event at all.
  const Frames frames = then(then(walk(9, {1, 0.5}, {1, 1.4}, 10), empty_frames(10)),
                             walk(9, {1, 1.6}, {1, 2.5}, 10));
  Feed feed(counter);
  for (const auto& frame : frames) {
    EXPECT_TRUE(feed.frames({frame}).empty()) << feed.next_message();
  }
  EXPECT_EQ(counter.stats().completed_tracks, 0U);
  const auto events = feed.run({});
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].direction, Direction::kAToB);
  EXPECT_EQ(events[0].entered_ns, stamp_of(0));
}

TEST(FlowCounter, AnAbsenceOfAbsentSCompletesTheTrajectory) {
  FlowCounter counter(doorway(), FlowCounterParams{.absent_s = 0.2});
  // The same flicker, now longer than absent_s: two trajectories, neither a crossing.
  const Frames frames = then(then(walk(9, {1, 0.5}, {1, 1.4}, 10), empty_frames(10)),
                             walk(9, {1, 1.6}, {1, 2.5}, 10));
  EXPECT_TRUE(run(counter, frames).empty());
  EXPECT_EQ(counter.stats().completed_tracks, 2U);
}

TEST(FlowCounter, TwoPeopleSideBySideMakeTwoEvents) {
  FlowCounter counter(doorway());
  const Frames frames =
      together(walk(11, {1, 0.5}, {1, 2.5}, 20), walk(4, {1.5, 0.5}, {1.5, 2.5}, 20));
  const auto events = run(counter, frames);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].track_id, 4U);  // id order
  EXPECT_EQ(events[1].track_id, 11U);
  EXPECT_EQ(events[0].direction, Direction::kAToB);
  EXPECT_EQ(events[1].direction, Direction::kAToB);
  EXPECT_EQ(events[0].stamp_ns, events[1].stamp_ns);
  EXPECT_EQ(counter.totals().a_to_b, 2U);
}

TEST(FlowCounter, TentativePointsStartTheTrajectoryOnceTheTrackIsConfirmed) {
  FlowCounter counter(doorway());
  Frames frames = walk(2, {1, 0.5}, {1, 2.5}, 20);
  // Tentative while in A and the gap: a fast walker the tracker confirms late.
  for (std::size_t i = 0; i < 12; ++i) frames[i][0].confirmed = false;
  const auto events = run(counter, frames);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].entered_ns, stamp_of(0));
}

TEST(FlowCounter, ATrackNeverConfirmedIsNoEvent) {
  FlowCounter counter(doorway());
  Frames frames = walk(2, {1, 0.5}, {1, 2.5}, 20);
  for (auto& frame : frames) frame[0].confirmed = false;
  EXPECT_TRUE(run(counter, frames).empty());
  EXPECT_EQ(counter.stats().never_confirmed_tracks, 1U);
}

TEST(FlowCounter, PredictionsOfALostTrackDoNotMoveItsEnd) {
  FlowCounter counter(doorway());
  // Seen from A to B, then coasted (unconfirmed) on a prediction that drifts back into A.
  Frames lost = walk(2, {1, 2.5}, {1, 0.5}, 10);
  for (auto& frame : lost) frame[0].confirmed = false;
  const auto events = run(counter, then(walk(2, {1, 0.5}, {1, 2.5}, 20), lost));
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].direction, Direction::kAToB);
  EXPECT_EQ(events[0].exited_ns, stamp_of(19));
}

TEST(FlowCounter, NaNPointsAreIgnoredAndCounted) {
  FlowCounter counter(doorway());
  Frames frames = walk(2, {1, 0.5}, {1, 2.5}, 20);
  frames[0][0].x = kNaN;   // would otherwise be its start
  frames[19][0].y = kNaN;  // and its end
  frames[10][0].y = std::numeric_limits<double>::infinity();
  const auto events = run(counter, frames);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].entered_ns, stamp_of(1));
  EXPECT_EQ(events[0].exited_ns, stamp_of(18));
  EXPECT_EQ(counter.stats().nan_points, 3U);
}

TEST(FlowCounter, ATrackSeenOnlyAsNaNIsAbsent) {
  FlowCounter counter(doorway());
  Feed feed(counter);
  EXPECT_TRUE(feed.frames(walk(2, {1, 0.5}, {1, 2.5}, 20)).empty());
  // The tracker goes on sending the id, but with no position: as if it were not there.
  Frames nan_frames(20, {TrackPoint{2, kNaN, kNaN, true}});
  const auto events = feed.frames(nan_frames);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].stamp_ns, stamp_of(32));
  EXPECT_EQ(counter.stats().nan_points, 20U);
  EXPECT_EQ(counter.open_tracks(), 0U);
}

TEST(FlowCounter, AMessageFromThePastIsIgnoredAndCounted) {
  FlowCounter counter(doorway());
  Feed feed(counter);
  EXPECT_TRUE(feed.frames(walk(2, {1, 0.5}, {1, 2.5}, 20)).empty());
  // A stale message puts the track back in A: taken, it would turn the entrance into A..A.
  EXPECT_TRUE(counter.update(stamp_of(3), {{2, 1, 0.5, true}}).empty());
  // Another holds only the track's absence: taken, it could not complete anything either.
  EXPECT_TRUE(counter.update(stamp_of(19) - 1, {}).empty());
  EXPECT_EQ(counter.stats().backwards_messages, 2U);
  // Equal stamps are not backwards.
  EXPECT_TRUE(counter.update(stamp_of(19), {}).empty());
  EXPECT_EQ(counter.stats().backwards_messages, 2U);
  const auto events = Feed(counter, 20).run({});
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].direction, Direction::kAToB);
  EXPECT_EQ(events[0].exited_ns, stamp_of(19));
  EXPECT_EQ(counter.stats().clock_resets, 0U);
}

TEST(FlowCounter, ARunOfMessagesFromThePastIsAClockReset) {
  FlowCounter counter(doorway(), FlowCounterParams{.clock_reset_after = 3});
  const Frames frames = walk(2, {1, 0.5}, {1, 2.5}, 20);
  const std::int64_t old_timeline = 1'000'000'000'000;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_TRUE(counter.update(old_timeline + stamp_of(i), frames[i]).empty());
  }
  // The clock restarts at 0: two messages ignored, the third completes the old trajectories at
  // the old timeline's last stamp and starts the new timeline.
  EXPECT_TRUE(counter.update(stamp_of(0), {{8, 1, 2.5, true}}).empty());
  EXPECT_TRUE(counter.update(stamp_of(1), {{8, 1, 2.4, true}}).empty());
  const auto events = counter.update(stamp_of(2), {{8, 1, 2.3, true}});
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].track_id, 2U);
  EXPECT_EQ(events[0].stamp_ns, old_timeline + stamp_of(19));
  EXPECT_EQ(counter.stats().clock_resets, 1U);
  EXPECT_EQ(counter.stats().backwards_messages, 3U);
  // Counting goes on in the new timeline.
  const auto exit_events = Feed(counter, 3).run(walk(8, {1, 2.2}, {1, 0.5}, 20));
  ASSERT_EQ(exit_events.size(), 1U);
  EXPECT_EQ(exit_events[0].direction, Direction::kBToA);
  EXPECT_EQ(exit_events[0].entered_ns, stamp_of(2));
}

TEST(FlowCounter, AnIdTwiceInOneMessageIsCountedAndTheSecondIgnored) {
  FlowCounter counter(doorway());
  Frames frames = walk(2, {1, 0.5}, {1, 2.5}, 20);
  frames[19].push_back(TrackPoint{2, 1, 0.5, true});  // would end it in A
  const auto events = run(counter, frames);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].direction, Direction::kAToB);
  EXPECT_EQ(counter.stats().duplicate_points, 1U);
}

TEST(FlowCounter, OpenTracksAreCappedAndTheDroppedCounted) {
  FlowCounter counter(doorway(), FlowCounterParams{.max_open_tracks = 2});
  const std::vector<TrackPoint> three{{1, 1, 0.5, true}, {2, 2, 0.5, true}, {3, 3, 0.5, true}};
  EXPECT_TRUE(counter.update(0, three).empty());
  EXPECT_EQ(counter.open_tracks(), 2U);
  EXPECT_EQ(counter.stats().dropped_points, 1U);
  EXPECT_TRUE(counter.update(kFrameNs, three).empty());
  EXPECT_EQ(counter.stats().dropped_points, 2U);
}

TEST(FlowCounter, ManyShortTracksKeepOpenTracksBounded) {
  FlowCounter counter(doorway());
  std::size_t message = 0;
  for (std::uint32_t id = 0; id < 2000; ++id) {
    static_cast<void>(counter.update(stamp_of(message++), {{id, 1, 0.5, true}}));
    EXPECT_LE(counter.open_tracks(), 14U);  // absent_s / frame + 1
  }
}

TEST(FlowCounter, FinishCompletesEveryOpenTrajectory) {
  FlowCounter counter(doorway());
  const Frames frames = walk(2, {1, 0.5}, {1, 2.5}, 20);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_TRUE(counter.update(stamp_of(i), frames[i]).empty());
  }
  const auto events = counter.finish(stamp_of(20));
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].stamp_ns, stamp_of(20));
  EXPECT_EQ(counter.open_tracks(), 0U);
  EXPECT_TRUE(counter.finish(stamp_of(21)).empty());
}

TEST(FlowCounter, AnIdReusedAfterCompletionIsANewTrajectory) {
  FlowCounter counter(doorway());
  const Frames frames = then(then(walk(1, {1, 0.5}, {1, 2.5}, 20), empty_frames(20)),
                             walk(1, {1, 2.5}, {1, 0.5}, 20));
  const auto events = run(counter, frames);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].direction, Direction::kAToB);
  EXPECT_EQ(events[1].direction, Direction::kBToA);
  EXPECT_EQ(counter.totals().net(), 0);
}

TEST(FlowCounter, BadParamsAreRejected) {
  EXPECT_THROW(FlowCounter(doorway(), FlowCounterParams{.absent_s = 0}), std::invalid_argument);
  EXPECT_THROW(FlowCounter(doorway(), FlowCounterParams{.absent_s = kNaN}), std::invalid_argument);
  EXPECT_THROW(FlowCounter(doorway(), FlowCounterParams{.max_open_tracks = 0}),
               std::invalid_argument);
}

TEST(FlowCounter, RestoredTotalsAreTheStartingPoint) {
  FlowCounter counter(doorway(), {}, FlowTotals{.a_to_b = 40, .b_to_a = 2});
  static_cast<void>(run(counter, walk(1, {1, 0.5}, {1, 2.5}, 20)));
  EXPECT_EQ(counter.totals(), (FlowTotals{.a_to_b = 41, .b_to_a = 2}));
  EXPECT_EQ(counter.totals().net(), 39);
}

// The counter on a stream and classify_trajectory on each whole trajectory agree: one rule.
TEST(ClassifyTrajectory, AgreesWithTheCounterOnRandomWalks) {
  const Zones zones = doorway();
  FlowCounter counter(zones);
  std::mt19937 random(20240603);
  std::uniform_real_distribution<double> x(-0.5, 4.5);
  std::uniform_real_distribution<double> y(-0.5, 3.5);
  std::uniform_int_distribution<int> steps(2, 40);
  int crossings = 0;
  Feed feed(counter);
  for (std::uint32_t id = 0; id < 300; ++id) {
    std::vector<TrajectoryPoint> truth;
    Frames frames;
    FloorPoint at{x(random), y(random)};
    const int legs = 1 + static_cast<int>(id % 3);
    for (int leg = 0; leg < legs; ++leg) {
      const FloorPoint to{x(random), y(random)};
      frames = then(frames, walk(id, at, to, steps(random)));
      at = to;
    }
    for (std::size_t i = 0; i < frames.size(); ++i) {
      truth.push_back({stamp_of(feed.next_message() + i), frames[i][0].x, frames[i][0].y});
    }
    const auto events = feed.run(frames);
    const auto expected = classify_trajectory(zones, id, truth);
    ASSERT_EQ(events.size(), expected ? 1U : 0U) << id;
    if (!expected) continue;
    ++crossings;
    EXPECT_EQ(events[0].direction, expected->direction) << id;
    EXPECT_EQ(events[0].entered_ns, expected->entered_ns) << id;
    EXPECT_EQ(events[0].exited_ns, expected->exited_ns) << id;
    EXPECT_EQ(expected->stamp_ns, truth.back().stamp_ns) << id;
  }
  EXPECT_GT(crossings, 30);  // the walks do exercise the rule
}

TEST(ClassifyTrajectory, SkipsNaNAndBackwardsPoints) {
  const std::vector<TrajectoryPoint> trajectory{
      {0, 1, 0.5}, {10, 1, kNaN}, {20, 1, 2.5}, {5, 1, 0.5}, {30, 1, 1.5}};
  const auto event = classify_trajectory(doorway(), 3, trajectory);
  ASSERT_TRUE(event.has_value());
  EXPECT_EQ(*event, (FlowEvent{.track_id = 3,
                               .direction = Direction::kAToB,
                               .entered_ns = 0,
                               .exited_ns = 20,
                               .stamp_ns = 30}));
  EXPECT_FALSE(classify_trajectory(doorway(), 3, {}).has_value());
}

// ---------------------------------------------------------------------------------------------
// EventLog

// Each test's own folder, removed afterwards.
class TempDir : public testing::TempDir {
 public:
  TempDir() : testing::TempDir("ptg_counter_core_") {}
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void append_text(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::app);
  out << text;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<FlowEvent> some_events(int count) {
  std::vector<FlowEvent> events;
  for (int i = 0; i < count; ++i) {
    const std::int64_t t = 1'700'000'000'000'000'000 + std::int64_t{i} * 1'000'000'000;
    events.push_back({.track_id = static_cast<std::uint32_t>(100 + i),
                      .direction = i % 3 == 0 ? Direction::kBToA : Direction::kAToB,
                      .entered_ns = t - 2'000'000'000,
                      .exited_ns = t - 600'000'000,
                      .stamp_ns = t});
  }
  return events;
}

TEST(EventLog, Crc32IsTheIeeeOne) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926U);
  EXPECT_EQ(crc32(""), 0U);
}

TEST(EventLog, LinesArePlainText) {
  const FlowEvent event{.track_id = 42,
                        .direction = Direction::kBToA,
                        .entered_ns = -5,
                        .exited_ns = 1000,
                        .stamp_ns = 2000};
  const std::string line = format_event_line(event);
  const std::string body = "v1 2000 42 B_TO_A -5 1000";
  ASSERT_EQ(line.substr(0, body.size() + 1), body + " ");
  EXPECT_EQ(line.size(), body.size() + 9);
  EXPECT_EQ(std::stoul(line.substr(body.size() + 1), nullptr, 16), crc32(body));
}

TEST(EventLog, EventsWrittenAreTheEventsReplayed) {
  const TempDir dir;
  const fs::path path = dir.file("events.log");
  const auto events = some_events(50);
  {
    OpenedEventLog opened = EventLog::open(path);
    EXPECT_TRUE(opened.events.empty());
    EXPECT_EQ(opened.torn_lines, 0U);
    for (std::size_t i = 0; i < 20; ++i) opened.log.append(events[i]);
    opened.log.append_all(std::span(events).subspan(20));
  }
  const std::vector<std::string> lines = lines_of(read_text(path));
  ASSERT_EQ(lines.size(), 51U);
  EXPECT_EQ(lines[0], kEventLogHeader);
  EXPECT_EQ(lines[1], format_event_line(events[0]));
  const OpenedEventLog reopened = EventLog::open(path);
  EXPECT_EQ(reopened.events, events);
  EXPECT_EQ(reopened.torn_lines, 0U);
  EXPECT_EQ(reopened.truncated_bytes, 0U);
}

TEST(EventLog, ATornLastLineIsCutOffAndTheNextAppendStartsClean) {
  const TempDir dir;
  const fs::path path = dir.file("events.log");
  const auto events = some_events(4);
  {
    OpenedEventLog opened = EventLog::open(path);
    for (std::size_t i = 0; i < 3; ++i) opened.log.append(events[i]);
  }
  const std::string good = read_text(path);
  const std::string torn = format_event_line(events[3]).substr(0, 17);  // power cut mid-write
  append_text(path, torn);
  {
    OpenedEventLog opened = EventLog::open(path);
    EXPECT_EQ(opened.events, std::vector<FlowEvent>(events.begin(), events.begin() + 3));
    EXPECT_EQ(opened.torn_lines, 1U);
    EXPECT_EQ(opened.truncated_bytes, torn.size());
    EXPECT_EQ(read_text(path), good);
    opened.log.append(events[3]);
  }
  EXPECT_EQ(read_text(path), good + format_event_line(events[3]) + "\n");
  const OpenedEventLog reopened = EventLog::open(path);
  EXPECT_EQ(reopened.events, events);
  EXPECT_EQ(reopened.torn_lines, 0U);
}

TEST(EventLog, ADamagedCompleteLastLineIsTornToo) {
  const TempDir dir;
  const fs::path path = dir.file("events.log");
  const auto events = some_events(2);
  {
    OpenedEventLog opened = EventLog::open(path);
    opened.log.append_all(events);
  }
  std::string text = read_text(path);
  text[text.size() - 3] = text[text.size() - 3] == '0' ? '1' : '0';  // the last CRC digit
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  // A line without its line feed, even with a good CRC, was never reported as written.
  const OpenedEventLog opened = EventLog::open(path);
  EXPECT_EQ(opened.events, std::vector<FlowEvent>{events[0]});
  EXPECT_EQ(opened.torn_lines, 1U);
}

TEST(EventLog, ALastLineWithoutItsLineFeedIsTorn) {
  const TempDir dir;
  const fs::path path = dir.file("events.log");
  const auto events = some_events(2);
  static_cast<void>(EventLog::open(path));
  append_text(path, format_event_line(events[0]) + "\n" + format_event_line(events[1]));
  const OpenedEventLog opened = EventLog::open(path);
  EXPECT_EQ(opened.events, std::vector<FlowEvent>{events[0]});
  EXPECT_EQ(opened.torn_lines, 1U);
}

TEST(EventLog, ATornHeaderIsRewritten) {
  const TempDir dir;
  const fs::path path = dir.file("events.log");
  append_text(path, kEventLogHeader.substr(0, 10));
  {
    OpenedEventLog opened = EventLog::open(path);
    EXPECT_TRUE(opened.events.empty());
    EXPECT_EQ(opened.torn_lines, 1U);
    opened.log.append(some_events(1)[0]);
  }
  EXPECT_EQ(read_text(path),
            std::string(kEventLogHeader) + "\n" + format_event_line(some_events(1)[0]) + "\n");
}

TEST(EventLog, ACorruptLineInTheMiddleIsRefusedWithPathAndLine) {
  const TempDir dir;
  const fs::path path = dir.file("events.log");
  {
    OpenedEventLog opened = EventLog::open(path);
    opened.log.append_all(some_events(4));
  }
  std::vector<std::string> lines = lines_of(read_text(path));
  lines[2][5] = lines[2][5] == '9' ? '8' : '9';  // a digit of the stamp of the second event
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  try {
    static_cast<void>(EventLog::open(path));
    FAIL() << "a corrupt middle line was accepted";
  } catch (const std::runtime_error& error) {
    const std::string what = error.what();
    EXPECT_EQ(what.rfind(path.string() + ":3: expected an event line", 0), 0U) << what;
    EXPECT_NE(what.find("CRC-32"), std::string::npos) << what;
  }
  EXPECT_EQ(read_text(path), text);  // left as it was, for a person to look at
  // A torn line after it does not make the corrupt line the last one.
  const std::string with_torn_tail = text + "v1 17";
  std::ofstream(path, std::ios::binary | std::ios::trunc) << with_torn_tail;
  EXPECT_THROW(static_cast<void>(EventLog::open(path)), std::runtime_error);
  EXPECT_EQ(read_text(path), with_torn_tail);
}

TEST(EventLog, AFileThatIsNotAnEventLogIsRefusedAndLeftAlone) {
  const TempDir dir;
  const fs::path path = dir.file("zones.yaml");
  append_text(path, "zones:\n  a: [[0, 0], [1, 0], [1, 1]]\n");
  EXPECT_THROW(static_cast<void>(EventLog::open(path)), std::runtime_error);
  const fs::path one_line = dir.file("one_line");
  append_text(one_line, "hello");
  EXPECT_THROW(static_cast<void>(EventLog::open(one_line)), std::runtime_error);
  EXPECT_EQ(read_text(one_line), "hello");
}

TEST(EventLog, ASecondWriterIsRefused) {
  const TempDir dir;
  const fs::path path = dir.file("events.log");
  const OpenedEventLog first = EventLog::open(path);
  EXPECT_THROW(static_cast<void>(EventLog::open(path)), std::runtime_error);
}

TEST(EventLog, AMissingDirectoryIsASystemErrorNamingThePath) {
  const TempDir dir;
  const fs::path path = dir.file("no/such/dir/events.log");
  try {
    static_cast<void>(EventLog::open(path));
    FAIL();
  } catch (const std::system_error& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos);
  }
}

// The counter and its log, killed (destroyed without finish), then restarted: the totals are the
// ones reported before the kill.
TEST(EventLog, TotalsSurviveARestart) {
  const TempDir dir;
  const fs::path path = dir.file("events.log");
  FlowTotals before_kill;
  {
    OpenedEventLog opened = EventLog::open(path);
    FlowCounter counter(doorway(), {}, totals_of(opened.events));
    const Frames frames =
        then(together(walk(1, {1, 0.5}, {1, 2.5}, 20), walk(2, {3, 2.5}, {3, 0.5}, 25)),
             then(walk(3, {2, 0.5}, {2, 2.5}, 20), walk(4, {2, 0.5}, {2, 1.5}, 20)));  // 4: mid-way
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const auto events = counter.update(stamp_of(i), frames[i]);
      opened.log.append_all(events);  // persisted before they are published
    }
    before_kill = counter.totals();
    EXPECT_EQ(before_kill, (FlowTotals{.a_to_b = 2, .b_to_a = 1}));
    EXPECT_EQ(counter.open_tracks(), 1U);  // track 4, lost with the process
  }
  {
    OpenedEventLog reopened = EventLog::open(path);
    EXPECT_EQ(reopened.events.size(), 3U);
    EXPECT_EQ(totals_of(reopened.events), before_kill);
    FlowCounter restarted(doorway(), {}, totals_of(reopened.events));
    EXPECT_EQ(restarted.totals(), before_kill);
    EXPECT_EQ(restarted.totals().net(), 1);
    for (const auto& event : run(restarted, walk(9, {1, 2.5}, {1, 0.5}, 20))) {
      reopened.log.append(event);
    }
    EXPECT_EQ(restarted.totals(), (FlowTotals{.a_to_b = 2, .b_to_a = 2}));
  }
  EXPECT_EQ(totals_of(EventLog::open(path).events), (FlowTotals{.a_to_b = 2, .b_to_a = 2}));
}

TEST(ZoneCrossings, EveryChangeOfZoneIsACrossingAndAUTurnIsNone) {
  // Zones A: y 0..1, B: y 2..3. Through the door and back, 0.1 s per 0.1 m.
  std::vector<TrajectoryPoint> walk;
  std::int64_t t = 0;
  for (double y = -0.5; y <= 3.5; y += 0.1) walk.push_back({t += 100'000'000, 2.0, y});
  for (double y = 3.5; y >= -0.5; y -= 0.1) walk.push_back({t += 100'000'000, 2.0, y});
  const auto events = zone_crossings(doorway(), 7, walk);
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].direction, Direction::kAToB);
  EXPECT_EQ(events[1].direction, Direction::kBToA);
  EXPECT_EQ(events[0].track_id, 7U);
  // Last in A at y = 1.0 (t = 1.6 s), first in B at y = 2.0 (t = 2.6 s): crossing at 2.1 s.
  EXPECT_NEAR(static_cast<double>(events[0].stamp_ns) / 1e9, 2.1, 0.101);
  std::vector<TrajectoryPoint> u_turn;
  t = 0;
  for (double y = -0.5; y <= 1.5; y += 0.1) u_turn.push_back({t += 100'000'000, 2.0, y});
  for (double y = 1.5; y >= -0.5; y -= 0.1) u_turn.push_back({t += 100'000'000, 2.0, y});
  EXPECT_TRUE(zone_crossings(doorway(), 8, u_turn).empty());
  FlowEvent counted{.track_id = 1, .entered_ns = 1000, .exited_ns = 3000, .stamp_ns = 9000};
  EXPECT_EQ(crossing_instant(counted), 2000);
}

}  // namespace
}  // namespace ptg::counting
