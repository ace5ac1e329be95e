// Catalog messages into pteval's plain types: ground truth and tracks into samples on the floor,
// counted flow events, segmentation masks and poses. Shared by the pteval CLI (recordings) and
// anything that scores live topics.
#pragma once

#include "components/counter/core/flow_counter.hpp"
#include "components/eval/core/align.hpp"
#include "components/eval/core/flow_metrics.hpp"
#include "components/eval/core/pose_metrics.hpp"
#include "idl/fastdds/perception.h"
#include "idl/fastdds/system.h"

namespace ptg::eval {

// Which tracks a tracker is judged by: confirmed ones (the default, what a user acts on), also
// the lost ones it still predicts, or every track including tentative ones.
enum class TrackStates { kConfirmed, kConfirmedAndLost, kAll };
TrackStates parse_track_states(const std::string& text);  // confirmed | lost | all, else throws

Sample truth_sample(const msg::GroundTruth& truth);
Sample track_sample(const msg::Tracks& tracks, TrackStates states);
// A counted event at the instant it stands for (counting::crossing_instant).
FlowEvent flow_event(const msg::FlowEvent& event);
FlowEvent flow_event(const counting::FlowEvent& event);
Pose pose_of(const msg::Pose3D& pose);

}  // namespace ptg::eval
