// pteval's output: every result as an aligned text table for people (names, values, units) and
// as a compact JSON object for programs (NaN -> null). One pair of functions per result kind;
// each JSON object carries "metric" and its parameters, so documents can be combined.
#pragma once

#include <span>
#include <string>

#include "components/eval/core/detection_metrics.hpp"
#include "components/eval/core/flow_metrics.hpp"
#include "components/eval/core/mask_metrics.hpp"
#include "components/eval/core/pose_metrics.hpp"
#include "components/eval/core/tracking_metrics.hpp"

namespace ptg::eval {

std::string to_table(const ClearMot& result);
std::string to_table(const Idf1& result);
std::string to_table(const Hota& result);
// The three tables, one after the other.
std::string to_table(const TrackingScores& result);
std::string to_table(const DetectionScores& result);
std::string to_table(const FlowMetrics& result);
std::string to_table(const MaskMetrics& result);  // totals; per-frame values are in the JSON
std::string to_table(const PoseErrors& result);   // summaries; per-pair errors are in the JSON

std::string to_json(const ClearMot& result);
std::string to_json(const Idf1& result);
std::string to_json(const Hota& result);
// One flat JSON array: CLEAR MOT, IDF1, HOTA of the first threshold, then of the next, ...
std::string to_json(std::span<const TrackingScores> results);
std::string to_json(const DetectionScores& result);
std::string to_json(const FlowMetrics& result);
std::string to_json(const MaskMetrics& result);
std::string to_json(const PoseErrors& result);

}  // namespace ptg::eval
