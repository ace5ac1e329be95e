#include "components/eval/convert.hpp"

#include <stdexcept>

namespace ptg::eval {

TrackStates parse_track_states(const std::string& text) {
  if (text == "confirmed") return TrackStates::kConfirmed;
  if (text == "lost") return TrackStates::kConfirmedAndLost;
  if (text == "all") return TrackStates::kAll;
  throw std::invalid_argument("track states '" + text + "': expected confirmed, lost or all");
}

Sample truth_sample(const msg::GroundTruth& truth) {
  Sample s;
  s.stamp_ns = truth.header().stamp_ns();
  for (const auto& p : truth.people())
    s.objects.push_back({p.id(), p.position().x(), p.position().y()});
  return s;
}

Sample track_sample(const msg::Tracks& tracks, TrackStates states) {
  Sample s;
  s.stamp_ns = tracks.header().stamp_ns();
  for (const auto& t : tracks.items()) {
    const bool keep =
        t.state() == msg::TrackState::TRACK_CONFIRMED ||
        (t.state() == msg::TrackState::TRACK_LOST && states != TrackStates::kConfirmed) ||
        states == TrackStates::kAll;
    if (keep) s.objects.push_back({t.id(), t.position().x(), t.position().y()});
  }
  return s;
}

FlowEvent flow_event(const msg::FlowEvent& event) {
  return flow_event(
      counting::FlowEvent{.track_id = event.track_id(),
                          .direction = event.direction() == msg::FlowDirection::FLOW_A_TO_B
                                           ? counting::Direction::kAToB
                                           : counting::Direction::kBToA,
                          .entered_ns = event.entered_ns(),
                          .exited_ns = event.exited_ns(),
                          .stamp_ns = event.header().stamp_ns()});
}

FlowEvent flow_event(const counting::FlowEvent& event) {
  return {
      event.track_id,
      event.direction == counting::Direction::kAToB ? FlowDirection::kAToB : FlowDirection::kBToA,
      counting::crossing_instant(event)};
}

Pose pose_of(const msg::Pose3D& pose) {
  const auto& p = pose.position();
  const auto& q = pose.orientation();
  return {Eigen::Vector3d(p.x(), p.y(), p.z()), Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z())};
}

}  // namespace ptg::eval
