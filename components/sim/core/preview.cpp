#include "components/sim/core/preview.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "components/sim/core/motion.hpp"

#include <opencv2/imgproc.hpp>

namespace ptg::sim {

namespace {

constexpr double kScale = 90;   // px per metre
constexpr double kMargin = 40;  // px around the room
constexpr std::array<Rgb, 8> kPalette{{{214, 39, 40},
                                       {44, 160, 44},
                                       {231, 162, 27},
                                       {31, 119, 180},
                                       {148, 103, 189},
                                       {140, 86, 75},
                                       {227, 119, 194},
                                       {23, 190, 207}}};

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

// What a camera sees, drawn on the floor plan: the rays along the image border, each cut where
// it leaves the room (floor, wall or ceiling) or at the camera's range, seen from above.
std::vector<Eigen::Vector2d> footprint(const Camera& c, const Eigen::Vector3d& room) {
  const Intrinsics& in = c.depth.width > 0 ? c.depth : c.rgb;
  std::vector<std::pair<double, double>> border;
  constexpr int kSteps = 12;
  border.reserve(4 * kSteps);
  const double w = in.width - 1.0, h = in.height - 1.0;
  for (int k = 0; k < kSteps; ++k) border.emplace_back(w * k / kSteps, 0);
  for (int k = 0; k < kSteps; ++k) border.emplace_back(w, h * k / kSteps);
  for (int k = 0; k < kSteps; ++k) border.emplace_back(w - w * k / kSteps, h);
  for (int k = 0; k < kSteps; ++k) border.emplace_back(0, h - h * k / kSteps);
  std::vector<Eigen::Vector2d> out;
  const Eigen::Vector3d o = c.pose.translation();
  for (const auto& [u, v] : border) {
    const Eigen::Vector3d ray =
        c.pose.linear() * Eigen::Vector3d((u - in.cx) / in.fx, (v - in.cy) / in.fy, 1).normalized();
    double t = c.max_range_m;
    for (int k = 0; k < 3; ++k) {
      if (std::fabs(ray[k]) < 1e-9) continue;
      const double exit = ray[k] > 0 ? (room[k] - o[k]) / ray[k] : -o[k] / ray[k];
      if (exit > 0) t = std::min(t, exit);
    }
    out.emplace_back((o + ray * t).head<2>());
  }
  return out;
}

}  // namespace

Rgb palette_colour(std::size_t index) {
  return kPalette[index % kPalette.size()];
}

std::string preview_svg(const Scenario& s, const std::vector<Trail>& trails) {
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
    const auto poly = footprint(c, s.room.size);
    o << "<polygon points=\"";
    for (const auto& p : poly) o << svg.point(p) << " ";
    o << "\" fill=\"#4477aa\" fill-opacity=\"0.10\" stroke=\"#4477aa\" stroke-dasharray=\"4 "
         "3\"/>\n";
    const Eigen::Vector2d at = c.pose.translation().head<2>();
    o << "<circle cx=\"" << svg.x(at.x()) << "\" cy=\"" << svg.y(at.y())
      << "\" r=\"6\" fill=\"#224477\"/><text x=\"" << svg.x(at.x()) + 8 << "\" y=\""
      << svg.y(at.y()) - 8 << "\" fill=\"#224477\">" << c.name << " (" << model_name(c.model)
      << ", " << c.pose.translation().z() << " m"
      << (c.mount == Mount::kRobot ? ", on the robot: its view at t = 0" : "") << ")</text>\n";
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
  for (const auto& t : trails) {
    o << "<polyline fill=\"none\" stroke=\"" << css(t.colour) << "\" stroke-width=\"2\""
      << (t.dashed ? " stroke-dasharray=\"5 3\"" : "") << " points=\"";
    for (const auto& p : t.points) o << svg.point(p) << " ";
    o << "\"/>\n";
  }
  for (std::size_t i = 0; i < s.people.size() && trails.empty(); ++i) {
    const auto& p = s.people[i];
    const std::string colour = css(palette_colour(i));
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
  if (s.robot && trails.empty()) {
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
  for (const auto& t : trails) {
    ly += 18;
    o << "<line x1=\"" << lx << "\" y1=\"" << ly - 4 << "\" x2=\"" << lx + 14 << "\" y2=\""
      << ly - 4 << "\" stroke=\"" << css(t.colour) << "\" stroke-width=\"3\""
      << (t.dashed ? " stroke-dasharray=\"4 2\"" : "") << "/><text x=\"" << lx + 18 << "\" y=\""
      << ly << "\">" << t.label << "</text>\n";
  }
  for (std::size_t i = 0; i < s.people.size() && trails.empty(); ++i) {
    ly += 18;
    const auto& p = s.people[i];
    o << "<rect x=\"" << lx << "\" y=\"" << ly - 10 << "\" width=\"12\" height=\"12\" fill=\""
      << css(palette_colour(i)) << "\"/><text x=\"" << lx + 18 << "\" y=\"" << ly << "\">person "
      << p.id << ", " << p.height_m << " m"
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

TopImage preview_image(const Scenario& s, const std::vector<Trail>& trails, double pixels_per_m) {
  const int margin = 30;
  const int legend = 260;
  const int w = static_cast<int>(s.room.size.x() * pixels_per_m) + 2 * margin + legend;
  const int h = static_cast<int>(s.room.size.y() * pixels_per_m) + 2 * margin;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto px = [&](const Eigen::Vector2d& p) {
    return cv::Point(
        static_cast<int>(std::lround(margin + p.x() * pixels_per_m)),
        static_cast<int>(std::lround(margin + (s.room.size.y() - p.y()) * pixels_per_m)));
  };
  const auto colour = [](const Rgb& c) { return cv::Scalar(c[0], c[1], c[2]); };  // image is rgb
  cv::rectangle(img, px({0, s.room.size.y()}), px({s.room.size.x(), 0}), cv::Scalar(234, 241, 244),
                cv::FILLED);
  for (int gx = 1; gx < s.room.size.x(); ++gx)
    cv::line(img, px({gx, 0.0}), px({gx, s.room.size.y()}), cv::Scalar(220, 220, 220));
  for (int gy = 1; gy < s.room.size.y(); ++gy)
    cv::line(img, px({0.0, gy}), px({s.room.size.x(), gy}), cv::Scalar(220, 220, 220));
  cv::rectangle(img, px({0, s.room.size.y()}), px({s.room.size.x(), 0}), cv::Scalar(50, 50, 50), 3);
  for (const auto& b : s.room.boxes) {
    std::vector<cv::Point> corners;
    const Eigen::Rotation2Dd r(b.yaw_rad);
    for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      corners.push_back(
          px(b.centre.head<2>() + r * Eigen::Vector2d(sx * b.size.x() / 2, sy * b.size.y() / 2)));
    }
    cv::fillConvexPoly(img, corners, colour(b.material.colour));
    cv::polylines(img, corners, true, cv::Scalar(80, 80, 80));
  }
  for (const auto& c : s.cameras) {
    const auto poly = footprint(c, s.room.size);
    std::vector<cv::Point> pts;
    pts.reserve(poly.size());
    for (const auto& p : poly) pts.push_back(px(p));
    cv::polylines(img, pts, true, cv::Scalar(68, 119, 170));
    cv::circle(img, px(c.pose.translation().head<2>()), 5, cv::Scalar(34, 68, 119), cv::FILLED);
    cv::putText(img, c.name, px(c.pose.translation().head<2>()) + cv::Point(7, -7),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(34, 68, 119), 1, cv::LINE_AA);
  }
  int ly = margin + 10;
  const int lx = static_cast<int>(s.room.size.x() * pixels_per_m) + 2 * margin;
  cv::putText(img, s.name, {lx, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  for (const auto& t : trails) {
    for (std::size_t i = 1; i < t.points.size(); ++i) {
      if (t.dashed && (i / 4) % 2 == 1) continue;
      cv::line(img, px(t.points[i - 1]), px(t.points[i]), colour(t.colour), 2, cv::LINE_AA);
    }
    ly += 20;
    cv::line(img, {lx, ly - 4}, {lx + 16, ly - 4}, colour(t.colour), 3);
    cv::putText(img, t.label, {lx + 22, ly}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
  }
  TopImage out{w, h, std::vector<std::uint8_t>(img.data, img.data + img.total() * 3)};
  return out;
}

}  // namespace ptg::sim
