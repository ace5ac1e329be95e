#include "components/sim/core/preview.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "components/sim/core/motion.hpp"

namespace ptg::sim {

namespace {

constexpr double kScale = 90;   // px per metre
constexpr double kMargin = 40;  // px around the room
constexpr std::array<const char*, 8> kPalette{"#d62728", "#2ca02c", "#e7a21b", "#1f77b4",
                                              "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string css(const Rgb& c) {
  char out[8];
  std::snprintf(out, sizeof out, "#%02x%02x%02x", c[0], c[1], c[2]);
  return out;
}

class Svg {
 public:
  explicit Svg(const Scenario& s) : height_m_(s.room.size.y()) {}
  double x(double metres) const { return kMargin + metres * kScale; }
  double y(double metres) const { return kMargin + (height_m_ - metres) * kScale; }  // +y is up
  std::string point(const Eigen::Vector2d& p) const {
    std::ostringstream o;
    o << x(p.x()) << "," << y(p.y());
    return o.str();
  }

 private:
  double height_m_;
};

// Where a camera's view meets the floor (or the far range), as a polygon in the floor plane:
// the rays through the image corners and edge midpoints, cut at the floor or max range.
std::vector<Eigen::Vector2d> footprint(const Camera& c) {
  const Intrinsics& in = c.depth.width > 0 ? c.depth : c.rgb;
  std::vector<Eigen::Vector2d> out;
  out.emplace_back(c.pose.translation().head<2>());
  const std::array<std::pair<double, double>, 5> pixels{{{0, in.height - 1.0},
                                                         {0, (in.height - 1.0) / 2},
                                                         {(in.width - 1.0) / 2, 0},
                                                         {in.width - 1.0, (in.height - 1.0) / 2},
                                                         {in.width - 1.0, in.height - 1.0}}};
  for (const auto& [u, v] : pixels) {
    const Eigen::Vector3d ray =
        c.pose.linear() * Eigen::Vector3d((u - in.cx) / in.fx, (v - in.cy) / in.fy, 1).normalized();
    const Eigen::Vector3d o = c.pose.translation();
    double t = c.max_range_m;
    if (ray.z() < -1e-6) t = std::min(t, -o.z() / ray.z());
    out.emplace_back((o + ray * t).head<2>());
  }
  return out;
}

}  // namespace

std::string preview_svg(const Scenario& s) {
  const Svg svg(s);
  const double w = s.room.size.x() * kScale + 2 * kMargin + 230;
  const double h = s.room.size.y() * kScale + 2 * kMargin;
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  o << "<title>scenario " << s.name << ": top view</title>\n";
  o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  o << "<rect x=\"" << svg.x(0) << "\" y=\"" << svg.y(s.room.size.y()) << "\" width=\""
    << s.room.size.x() * kScale << "\" height=\"" << s.room.size.y() * kScale
    << "\" fill=\"#f4f1ea\" stroke=\"#333\" stroke-width=\"3\"/>\n";
  // A metre grid and scale.
  for (int gx = 1; gx < s.room.size.x(); ++gx) {
    o << "<line x1=\"" << svg.x(gx) << "\" y1=\"" << svg.y(0) << "\" x2=\"" << svg.x(gx)
      << "\" y2=\"" << svg.y(s.room.size.y()) << "\" stroke=\"#ddd\"/>\n";
  }
  for (int gy = 1; gy < s.room.size.y(); ++gy) {
    o << "<line x1=\"" << svg.x(0) << "\" y1=\"" << svg.y(gy) << "\" x2=\""
      << svg.x(s.room.size.x()) << "\" y2=\"" << svg.y(gy) << "\" stroke=\"#ddd\"/>\n";
  }
  o << "<text x=\"" << svg.x(0) << "\" y=\"" << svg.y(0) + 18 << "\">0</text><text x=\""
    << svg.x(s.room.size.x()) - 20 << "\" y=\"" << svg.y(0) + 18 << "\">x " << s.room.size.x()
    << " m</text><text x=\"" << svg.x(0) - 34 << "\" y=\"" << svg.y(s.room.size.y()) + 4 << "\">y "
    << s.room.size.y() << "</text>\n";
  for (const auto& b : s.room.boxes) {
    o << "<g transform=\"translate(" << svg.x(b.centre.x()) << "," << svg.y(b.centre.y())
      << ") rotate(" << -b.yaw_rad * 180 / 3.14159265358979 << ")\"><rect x=\""
      << -b.size.x() / 2 * kScale << "\" y=\"" << -b.size.y() / 2 * kScale << "\" width=\""
      << b.size.x() * kScale << "\" height=\"" << b.size.y() * kScale << "\" fill=\""
      << css(b.material.colour) << "\" stroke=\"#555\"/></g>\n";
    o << "<text x=\"" << svg.x(b.centre.x()) + 4 << "\" y=\"" << svg.y(b.centre.y()) - 4
      << "\" fill=\"#333\" font-size=\"10\">" << b.name << "</text>\n";
  }
  if (s.arm) {
    for (const auto& l : s.arm->links) {
      o << "<line x1=\"" << svg.x(l.a.x()) << "\" y1=\"" << svg.y(l.a.y()) << "\" x2=\""
        << svg.x(l.b.x()) << "\" y2=\"" << svg.y(l.b.y()) << "\" stroke=\""
        << css(s.arm->material.colour) << "\" stroke-width=\"" << 2 * l.radius * kScale
        << "\" stroke-linecap=\"round\"/>\n";
    }
  }
  for (const auto& c : s.cameras) {
    const auto poly = footprint(c);
    o << "<polygon points=\"";
    for (const auto& p : poly) o << svg.point(p) << " ";
    o << "\" fill=\"#4477aa\" fill-opacity=\"0.10\" stroke=\"#4477aa\" stroke-dasharray=\"4 "
         "3\"/>\n";
    const Eigen::Vector2d at = c.pose.translation().head<2>();
    o << "<circle cx=\"" << svg.x(at.x()) << "\" cy=\"" << svg.y(at.y())
      << "\" r=\"6\" fill=\"#224477\"/><text x=\"" << svg.x(at.x()) + 8 << "\" y=\""
      << svg.y(at.y()) - 8 << "\" fill=\"#224477\">" << c.name << " (" << model_name(c.model)
      << ", " << c.pose.translation().z() << " m)</text>\n";
  }
  const Motion motion(s);
  constexpr double kStep = 0.1;
  auto trail = [&](auto position_at, double from, double to, const std::string& colour,
                   const std::string& dash) {
    o << "<polyline fill=\"none\" stroke=\"" << colour
      << "\" stroke-width=\"2\" stroke-dasharray=\"" << dash << "\" points=\"";
    for (double t = from; t <= to; t += kStep) o << svg.point(position_at(t)) << " ";
    o << "\"/>\n";
  };
  for (std::size_t i = 0; i < s.people.size(); ++i) {
    const auto& p = s.people[i];
    const std::string colour = kPalette[i % kPalette.size()];
    const double end = p.end_s >= 0 ? p.end_s : s.duration_s;
    auto at = [&](double t) -> Eigen::Vector2d {
      for (const auto& st : motion.people(t)) {
        if (st.id == p.id) return st.xy;
      }
      return Eigen::Vector2d::Zero();
    };
    trail(at, p.start_s, end, colour, "");
    const Eigen::Vector2d start = at(p.start_s);
    o << "<circle cx=\"" << svg.x(start.x()) << "\" cy=\"" << svg.y(start.y()) << "\" r=\""
      << 0.25 * kScale << "\" fill=\"" << colour << "\" fill-opacity=\"0.5\"/><text x=\""
      << svg.x(start.x()) - 4 << "\" y=\"" << svg.y(start.y()) + 4 << "\" font-weight=\"bold\">"
      << p.id << "</text>\n";
  }
  if (s.robot) {
    auto at = [&](double t) -> Eigen::Vector2d {
      return motion.robot(t)->base.translation().head<2>();
    };
    trail(at, 0, s.duration_s, "#444", "6 4");
    const auto r0 = motion.robot(0);
    const Eigen::Vector2d c = r0->base.translation().head<2>();
    const double yaw = std::atan2(r0->base.linear()(1, 0), r0->base.linear()(0, 0));
    o << "<g transform=\"translate(" << svg.x(c.x()) << "," << svg.y(c.y()) << ") rotate("
      << -yaw * 180 / 3.14159265358979 << ")\"><rect x=\"" << -s.robot->base_size.x() / 2 * kScale
      << "\" y=\"" << -s.robot->base_size.y() / 2 * kScale << "\" width=\""
      << s.robot->base_size.x() * kScale << "\" height=\"" << s.robot->base_size.y() * kScale
      << "\" fill=\"#888\" stroke=\"#222\"/><rect x=\"" << -s.robot->marker.cube_size_m / 2 * kScale
      << "\" y=\"" << -s.robot->marker.cube_size_m / 2 * kScale << "\" width=\""
      << s.robot->marker.cube_size_m * kScale << "\" height=\""
      << s.robot->marker.cube_size_m * kScale << "\" fill=\"white\" stroke=\"#222\"/></g>\n";
  }
  // Legend.
  const double lx = svg.x(s.room.size.x()) + 20;
  double ly = kMargin + 10;
  o << "<text x=\"" << lx << "\" y=\"" << ly << "\" font-weight=\"bold\">" << s.name << " (seed "
    << s.seed << ", " << s.duration_s << " s)</text>\n";
  for (std::size_t i = 0; i < s.people.size(); ++i) {
    ly += 18;
    const auto& p = s.people[i];
    o << "<rect x=\"" << lx << "\" y=\"" << ly - 10 << "\" width=\"12\" height=\"12\" fill=\""
      << kPalette[i % kPalette.size()] << "\"/><text x=\"" << lx + 18 << "\" y=\"" << ly
      << "\">person " << p.id << ", " << p.height_m << " m"
      << (p.beside ? ", beside " + std::to_string(*p.beside) : "") << "</text>\n";
  }
  if (s.robot) {
    ly += 18;
    o << "<rect x=\"" << lx << "\" y=\"" << ly - 10
      << "\" width=\"12\" height=\"12\" fill=\"#888\"/><text x=\"" << lx + 18 << "\" y=\"" << ly
      << "\">robot, cube " << s.robot->marker.cube_size_m << " m</text>\n";
  }
  ly += 18;
  o << "<rect x=\"" << lx << "\" y=\"" << ly - 10
    << "\" width=\"12\" height=\"12\" fill=\"#4477aa\" fill-opacity=\"0.3\"/><text x=\"" << lx + 18
    << "\" y=\"" << ly << "\">camera view on the floor</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace ptg::sim
