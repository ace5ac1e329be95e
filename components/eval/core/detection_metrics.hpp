// How well a detector finds people, frame by frame, without identities: its detections paired
// one to one with the true people within a distance on the floor (util::hungarian), then
// precision and recall. Plain C++; the measure of the people detectors.
#pragma once

#include <cstddef>
#include <span>

#include "components/eval/core/tracking_metrics.hpp"

namespace ptg::eval {

struct DetectionScores {
  double threshold_m = 0.0;  // a detection within this of a true person can be its match
  std::size_t frames = 0;
  std::size_t tp = 0;      // detections paired with a person
  std::size_t fp = 0;      // detections left unpaired
  std::size_t fn = 0;      // people left unpaired
  double precision = 0.0;  // TP / (TP + FP); NaN without detections
  double recall = 0.0;     // TP / (TP + FN); NaN without people
  // Distance on the floor between each paired detection and its person: how well detections
  // are placed (a moving camera's pose, a detector's bias), m; NaN without pairs.
  double mean_error_m = 0.0;
  double rmse_m = 0.0;
};

// Frame::hypotheses are the detections (their ids are ignored); Frame::truth the people.
// Throws std::invalid_argument for a threshold that is not finite and > 0.
DetectionScores score_detections(std::span<const Frame> frames, double threshold_m);

}  // namespace ptg::eval
