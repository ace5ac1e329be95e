#include "components/eval/core/plots.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <string_view>

namespace ptg::eval {
namespace {

// ---- layout and formatting ----

constexpr double kMarginLeft = 72.0;
constexpr double kMarginTop = 46.0;
constexpr double kMarginBottom = 58.0;
constexpr double kLegendWidth = 200.0;
constexpr double kLegendRow = 18.0;
constexpr double kMinPlotSide = 80.0;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void include(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
  double span() const { return hi - lo; }
};

// The plot area in pixels and the data range it shows; y grows upwards on screen.
struct Viewport {
  double left = 0.0;
  double top = 0.0;
  double width = 0.0;
  double height = 0.0;
  Range x;
  Range y;
  double px(double v) const { return left + (v - x.lo) / x.span() * width; }
  double py(double v) const { return top + (y.hi - v) / y.span() * height; }
};

std::string fixed(double value, int decimals) {
  char buffer[64];
  const auto [end, error] =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed, decimals);
  return error == std::errc() ? std::string(buffer, end) : std::string("0");
}

std::string px(double value) {
  return fixed(value, 1);
}

std::string xml_escape(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string hex_colour(double r, double g, double b) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "#";
  for (const double channel : {r, g, b}) {
    const auto v = static_cast<unsigned>(std::lround(std::clamp(channel, 0.0, 1.0) * 255.0));
    out += kHex[v >> 4];
    out += kHex[v & 0x0f];
  }
  return out;
}

// hsl(hue, 65 %, 42 %) as hex, for ids beyond the fixed palette.
std::string hue_colour(double hue_deg) {
  constexpr double kSaturation = 0.65;
  constexpr double kLightness = 0.42;
  const double chroma = (1.0 - std::abs(2.0 * kLightness - 1.0)) * kSaturation;
  const double h = std::fmod(hue_deg, 360.0) / 60.0;
  const double second = chroma * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0));
  const double m = kLightness - chroma / 2.0;
  const std::array<std::array<double, 3>, 6> sextant = {{{chroma, second, 0.0},
                                                         {second, chroma, 0.0},
                                                         {0.0, chroma, second},
                                                         {0.0, second, chroma},
                                                         {second, 0.0, chroma},
                                                         {chroma, 0.0, second}}};
  const auto& rgb = sextant[static_cast<std::size_t>(h) % 6];
  return hex_colour(rgb[0] + m, rgb[1] + m, rgb[2] + m);
}

// Ten well-separated colours first, then hues a golden angle apart so neighbours differ.
std::string colour(std::size_t index) {
  static constexpr std::array<std::string_view, 10> kPalette = {
      "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
      "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
  if (index < kPalette.size()) return std::string(kPalette[index]);
  return hue_colour(static_cast<double>(index) * 137.508);
}

// 1, 2 or 5 times a power of ten, giving about `target` intervals over `span`.
double nice_step(double span, double target) {
  const double raw = span / std::max(target, 1.0);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  const double factor = norm < 1.5 ? 1.0 : norm < 3.5 ? 2.0 : norm < 7.5 ? 5.0 : 10.0;
  return factor * magnitude;
}

std::vector<double> ticks(const Range& r, double step) {
  std::vector<double> out;
  const double first = std::ceil(r.lo / step - 1e-9);
  for (double k = first; k * step <= r.hi + step * 1e-9 && out.size() < 200; k += 1.0) {
    out.push_back(k * step);
  }
  return out;
}

std::string tick_label(double value, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  const double shown = std::abs(value) < step * 1e-6 ? 0.0 : value;  // no "-0"
  return fixed(shown, decimals);
}

// A range widened by `fraction` of its span (at least `minimum` on each side).
Range padded(Range r, double fraction, double minimum) {
  if (r.empty()) r = {0.0, 1.0};
  const double pad = std::max(r.span() * fraction, minimum);
  return {r.lo - pad, r.hi + pad};
}

Viewport plot_area(int width_px, int height_px) {
  Viewport v;
  v.left = kMarginLeft;
  v.top = kMarginTop;
  v.width = std::max(kMinPlotSide, width_px - kMarginLeft - kLegendWidth);
  v.height = std::max(kMinPlotSide, height_px - kMarginTop - kMarginBottom);
  return v;
}

// ---- SVG pieces ----

std::string svg_open(const Viewport& v, const std::string& title) {
  const double w = v.left + v.width + kLegendWidth;
  const double h = v.top + v.height + kMarginBottom;
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + px(w) + "\" height=\"" +
                  px(h) + "\" viewBox=\"0 0 " + px(w) + " " + px(h) +
                  "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s += "<text x=\"" + px(v.left) + "\" y=\"28\" font-size=\"16\" font-weight=\"bold\">" +
       xml_escape(title) + "</text>\n";
  return s;
}

std::string clip_id(const Viewport& v) {
  return "plot-" + px(v.left) + "-" + px(v.top) + "-" + px(v.width) + "-" + px(v.height);
}

std::string rect(const Viewport& v, const std::string& attributes) {
  return "<rect x=\"" + px(v.left) + "\" y=\"" + px(v.top) + "\" width=\"" + px(v.width) +
         "\" height=\"" + px(v.height) + "\" " + attributes + "/>";
}

// Light lines at every tick, under the data; the clip path keeps data inside the frame.
std::string grid(const Viewport& v, double x_step, double y_step) {
  std::string s = "<defs><clipPath id=\"" + clip_id(v) + "\">" + rect(v, "") +
                  "</clipPath></defs>\n<g stroke=\"#e4e4e4\">\n";
  for (const double t : ticks(v.x, x_step)) {
    s += "<line x1=\"" + px(v.px(t)) + "\" y1=\"" + px(v.top) + "\" x2=\"" + px(v.px(t)) +
         "\" y2=\"" + px(v.top + v.height) + "\"/>\n";
  }
  for (const double t : ticks(v.y, y_step)) {
    s += "<line x1=\"" + px(v.left) + "\" y1=\"" + px(v.py(t)) + "\" x2=\"" + px(v.left + v.width) +
         "\" y2=\"" + px(v.py(t)) + "\"/>\n";
  }
  return s + "</g>\n";
}

// The frame, the tick values and the axis names.
std::string axes(const Viewport& v, double x_step, double y_step, const std::string& x_label,
                 const std::string& y_label) {
  std::string s = rect(v, "fill=\"none\" stroke=\"#333\"") + "\n<g fill=\"#333\">\n";
  for (const double t : ticks(v.x, x_step)) {
    s += "<text x=\"" + px(v.px(t)) + "\" y=\"" + px(v.top + v.height + 16) +
         "\" text-anchor=\"middle\">" + tick_label(t, x_step) + "</text>\n";
  }
  for (const double t : ticks(v.y, y_step)) {
    s += "<text x=\"" + px(v.left - 6) + "\" y=\"" + px(v.py(t) + 4) + "\" text-anchor=\"end\">" +
         tick_label(t, y_step) + "</text>\n";
  }
  const double mid_y = v.top + v.height / 2;
  s += "<text x=\"" + px(v.left + v.width / 2) + "\" y=\"" + px(v.top + v.height + 40) +
       "\" text-anchor=\"middle\" font-size=\"13\">" + xml_escape(x_label) + "</text>\n";
  s += "<text x=\"18\" y=\"" + px(mid_y) + "\" text-anchor=\"middle\" font-size=\"13\" " +
       "transform=\"rotate(-90 18 " + px(mid_y) + ")\">" + xml_escape(y_label) + "</text>\n</g>\n";
  return s;
}

// One line of data: a polyline (with a tooltip) and markers.
struct Trace {
  std::string label;
  std::string colour;
  bool dashed = false;
  std::vector<SeriesPoint> points;
};

std::string polyline(const Viewport& v, const Trace& t) {
  std::string points;
  for (const SeriesPoint& p : t.points) {
    if (!points.empty()) points += ' ';
    points += px(v.px(p.x)) + "," + px(v.py(p.y));
  }
  return "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"" + t.colour +
         "\" stroke-width=\"" + (t.dashed ? "2.2\" stroke-dasharray=\"7 4" : "1.8") +
         "\" stroke-linejoin=\"round\"><title>" + xml_escape(t.label) + "</title></polyline>\n";
}

std::string circle(const Viewport& v, const SeriesPoint& p, const std::string& colour,
                   bool hollow) {
  return "<circle cx=\"" + px(v.px(p.x)) + "\" cy=\"" + px(v.py(p.y)) + "\" r=\"3.5\" fill=\"" +
         (hollow ? std::string("white") : colour) + "\" stroke=\"" + colour + "\"/>\n";
}

// Entries down the right margin; those that do not fit are summarised in a last line, and
// `footer` (if any) explains the markers below them.
std::string legend(const Viewport& v, const std::vector<Trace>& traces,
                   const std::string& footer = "") {
  const double usable = v.height - (footer.empty() ? 0.0 : kLegendRow);
  const auto rows = static_cast<std::size_t>(std::max(1.0, std::floor(usable / kLegendRow)));
  const std::size_t shown = traces.size() <= rows ? traces.size() : rows - 1;
  const double x = v.left + v.width + 16;
  std::string s = "<g>\n";
  for (std::size_t i = 0; i < shown; ++i) {
    const double y = v.top + 8 + kLegendRow * static_cast<double>(i);
    const Trace& t = traces[i];
    s += "<line x1=\"" + px(x) + "\" y1=\"" + px(y) + "\" x2=\"" + px(x + 28) + "\" y2=\"" + px(y) +
         "\" stroke=\"" + t.colour + "\" stroke-width=\"2.2\"" +
         (t.dashed ? " stroke-dasharray=\"7 4\"" : "") + "/>\n";
    s += "<text x=\"" + px(x + 36) + "\" y=\"" + px(y + 4) + "\">" + xml_escape(t.label) +
         "</text>\n";
  }
  if (shown < traces.size()) {
    const double y = v.top + 8 + kLegendRow * static_cast<double>(shown);
    s += "<text x=\"" + px(x) + "\" y=\"" + px(y + 4) + "\">+" +
         std::to_string(traces.size() - shown) + " more</text>\n";
  }
  if (!footer.empty()) {
    const double y = v.top + 8 + kLegendRow * static_cast<double>(std::min(traces.size(), rows));
    s += "<text x=\"" + px(x) + "\" y=\"" + px(y + 8) + "\" fill=\"#666\" font-size=\"11\">" +
         xml_escape(footer) + "</text>\n";
  }
  return s + "</g>\n";
}

std::string no_data(const Viewport& v) {
  return "<text x=\"" + px(v.left + v.width / 2) + "\" y=\"" + px(v.top + v.height / 2) +
         "\" text-anchor=\"middle\" fill=\"#888\" font-size=\"14\">no data</text>\n";
}

// ---- tracks ----

using Paths = std::map<std::uint32_t, std::vector<SeriesPoint>>;

void add_position(Paths& paths, const Object& o) {
  if (std::isfinite(o.x) && std::isfinite(o.y)) paths[o.id].push_back({o.x, o.y});
}

std::vector<Trace> track_traces(std::span<const Frame> frames, const TrackPlotOptions& options) {
  Paths truth;
  Paths hypotheses;
  for (const Frame& f : frames) {
    for (const Object& o : f.truth) add_position(truth, o);
    for (const Object& o : f.hypotheses) add_position(hypotheses, o);
  }
  std::vector<Trace> traces;
  std::map<std::uint32_t, std::string> truth_colour;
  for (auto& [id, points] : truth) {
    truth_colour[id] = colour(traces.size());
    traces.push_back({"truth " + std::to_string(id), truth_colour[id], true, std::move(points)});
  }
  std::size_t next_colour = traces.size();
  for (auto& [id, points] : hypotheses) {
    const auto mapped = options.hypothesis_to_truth.find(id);
    const bool shared =
        mapped != options.hypothesis_to_truth.end() && truth_colour.contains(mapped->second);
    std::string label = "track " + std::to_string(id);
    if (shared) label += " (truth " + std::to_string(mapped->second) + ")";
    const std::string c = shared ? truth_colour[mapped->second] : colour(next_colour++);
    traces.push_back({label, c, false, std::move(points)});
  }
  return traces;
}

// The x and y extents of every point of every trace.
std::pair<Range, Range> data_ranges(const std::vector<Trace>& traces) {
  Range x;
  Range y;
  for (const Trace& t : traces) {
    for (const SeriesPoint& p : t.points) {
      x.include(p.x);
      y.include(p.y);
    }
  }
  return {x, y};
}

// Equal aspect: one metre is as many pixels across as up; the tighter axis decides the scale
// and the other shows more floor, centred.
void fit_equal_aspect(Viewport& v, const std::vector<Trace>& traces) {
  auto [x, y] = data_ranges(traces);
  x = padded(x, 0.05, 0.25);
  y = padded(y, 0.05, 0.25);
  const double metres_per_px = std::max(x.span() / v.width, y.span() / v.height);
  const double cx = (x.lo + x.hi) / 2;
  const double cy = (y.lo + y.hi) / 2;
  v.x = {cx - v.width * metres_per_px / 2, cx + v.width * metres_per_px / 2};
  v.y = {cy - v.height * metres_per_px / 2, cy + v.height * metres_per_px / 2};
}

std::string traces_svg(const Viewport& v, const std::vector<Trace>& traces, bool all_markers) {
  std::string s = "<g clip-path=\"url(#" + clip_id(v) + ")\">\n";
  for (const Trace& t : traces) {
    if (t.points.empty()) continue;
    s += polyline(v, t);
    if (!all_markers) {
      s += circle(v, t.points.front(), t.colour, t.dashed);  // where the track starts
      continue;
    }
    for (const SeriesPoint& p : t.points) s += circle(v, p, t.colour, false);
  }
  return s + "</g>\n";
}

// ---- series ----

std::vector<Trace> series_traces(std::span<const Series> series) {
  std::vector<Trace> traces;
  for (const Series& s : series) {
    Trace t{s.name, colour(traces.size()), false, {}};
    for (const SeriesPoint& p : s.points) {
      if (std::isfinite(p.x) && std::isfinite(p.y)) t.points.push_back(p);
    }
    traces.push_back(std::move(t));
  }
  return traces;
}

void fit_series(Viewport& v, const std::vector<Trace>& traces, const SeriesPlotOptions& options) {
  auto [x, y] = data_ranges(traces);
  v.x = padded(x, 0.03, x.empty() || x.span() > 0 ? 0.0 : 0.5);
  v.y = padded(y, 0.06, y.empty() || y.span() > 0 ? 0.0 : 0.5);
  if (options.y_range && options.y_range->first < options.y_range->second) {
    v.y = {options.y_range->first, options.y_range->second};
  }
}

bool has_points(const std::vector<Trace>& traces) {
  return std::any_of(traces.begin(), traces.end(),
                     [](const Trace& t) { return !t.points.empty(); });
}

}  // namespace

std::string plot_tracks(std::span<const Frame> frames, const TrackPlotOptions& options) {
  const std::vector<Trace> traces = track_traces(frames, options);
  Viewport v = plot_area(options.width_px, options.height_px);
  fit_equal_aspect(v, traces);
  const double step = nice_step(v.x.span(), v.width / 90.0);  // the same step on both axes
  std::string s = svg_open(v, options.title);
  s += grid(v, step, step);
  s += has_points(traces) ? traces_svg(v, traces, false) : no_data(v);
  s += axes(v, step, step, "x (m)", "y (m)");
  return s + legend(v, traces, "circles mark where each starts") + "</svg>\n";
}

std::string plot_series(std::span<const Series> series, const SeriesPlotOptions& options) {
  const std::vector<Trace> traces = series_traces(series);
  Viewport v = plot_area(options.width_px, options.height_px);
  fit_series(v, traces, options);
  std::string s = svg_open(v, options.title);
  const double x_step = nice_step(v.x.span(), v.width / 90.0);
  const double y_step = nice_step(v.y.span(), v.height / 60.0);
  s += grid(v, x_step, y_step);
  s += has_points(traces) ? traces_svg(v, traces, true) : no_data(v);
  s += axes(v, x_step, y_step, options.x_label, options.y_label);
  return s + legend(v, traces) + "</svg>\n";
}

}  // namespace ptg::eval
