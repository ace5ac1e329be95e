// pteval's figures as self-contained SVG text (no dependencies): tracks against the truth seen
// from above, and a metric against a swept parameter. Sized for a report page; every id or
// series gets its own colour and a legend entry.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "components/eval/core/tracking_metrics.hpp"

namespace ptg::eval {

struct TrackPlotOptions {
  std::string title = "Tracks (solid) against truth (dashed)";
  // Draws a hypothesis in the colour of its truth id (e.g. from Idf1::matches), so that a good
  // track and its person read as one colour; other hypotheses get colours of their own.
  std::map<std::uint32_t, std::uint32_t> hypothesis_to_truth;
  int width_px = 900;
  int height_px = 640;
};

// Top view, equal aspect, metre ticks: one dashed <polyline> per truth id and one solid
// <polyline> per hypothesis id, each through its positions in frame order, with a circle where
// it starts. Non-finite positions are left out.
std::string plot_tracks(std::span<const Frame> frames, const TrackPlotOptions& options = {});

struct SeriesPoint {
  double x = 0.0;
  double y = 0.0;
};

struct Series {
  std::string name;
  std::vector<SeriesPoint> points;  // drawn in the order given; non-finite points left out
};

struct SeriesPlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::optional<std::pair<double, double>> y_range;  // e.g. {0, 1} for scores; else the data's
  int width_px = 760;
  int height_px = 480;
};

// Lines with point markers, one colour and legend entry per series.
std::string plot_series(std::span<const Series> series, const SeriesPlotOptions& options);

}  // namespace ptg::eval
