#include "components/counter/core/zones.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ptg::counting {
namespace {

double cross(FloorPoint origin, FloorPoint a, FloorPoint b) {
  return (a.x - origin.x) * (b.y - origin.y) - (a.y - origin.y) * (b.x - origin.x);
}

double distance(FloorPoint a, FloorPoint b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

double distance_to_segment(FloorPoint p, FloorPoint a, FloorPoint b) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double length2 = dx * dx + dy * dy;
  if (length2 == 0) return distance(p, a);
  const double t = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / length2, 0.0, 1.0);
  return distance(p, FloorPoint{a.x + t * dx, a.y + t * dy});
}

int sign(double value) {
  return (value > 0) - (value < 0);
}

// Whether the segments p1-p2 and q1-q2 cross at a point inside both, by exact orientation
// signs. Touching and collinear cases are left to the distances, which find them within the
// border tolerance whatever the rounding.
bool segments_cross(FloorPoint p1, FloorPoint p2, FloorPoint q1, FloorPoint q2) {
  return sign(cross(q1, q2, p1)) * sign(cross(q1, q2, p2)) < 0 &&
         sign(cross(p1, p2, q1)) * sign(cross(p1, p2, q2)) < 0;
}

double segment_distance(FloorPoint p1, FloorPoint p2, FloorPoint q1, FloorPoint q2) {
  if (segments_cross(p1, p2, q1, q2)) return 0;
  return std::min({distance_to_segment(p1, q1, q2), distance_to_segment(p2, q1, q2),
                   distance_to_segment(q1, p1, p2), distance_to_segment(q2, p1, p2)});
}

std::string describe(FloorPoint p) {
  std::ostringstream text;
  text << '(' << p.x << ", " << p.y << ')';
  return text.str();
}

// "edge 2 (vertex 2 (1, 0) to vertex 3 (1, 1))"
std::string describe_edge(const std::vector<FloorPoint>& vertices, std::size_t edge) {
  const std::size_t next = (edge + 1) % vertices.size();
  std::ostringstream text;
  text << "edge " << edge << " (vertex " << edge << ' ' << describe(vertices[edge]) << " to vertex "
       << next << ' ' << describe(vertices[next]) << ')';
  return text.str();
}

double signed_area(const std::vector<FloorPoint>& vertices) {
  double twice_area = 0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const FloorPoint a = vertices[i];
    const FloorPoint b = vertices[(i + 1) % vertices.size()];
    twice_area += a.x * b.y - b.x * a.y;
  }
  return twice_area / 2;
}

std::optional<std::string> edges_problem(const std::vector<FloorPoint>& v) {
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const FloorPoint i0 = v[i];
      const FloorPoint i1 = v[(i + 1) % n];
      const FloorPoint j0 = v[j];
      const FloorPoint j1 = v[(j + 1) % n];
      const bool j_follows_i = j == i + 1;
      const bool i_follows_j = i == 0 && j == n - 1;
      if (j_follows_i || i_follows_j) {
        // Consecutive edges share one vertex; they must not run back along each other.
        const FloorPoint before = j_follows_i ? i0 : j0;
        const FloorPoint shared = j_follows_i ? i1 : j1;
        const FloorPoint after = j_follows_i ? j1 : i1;
        if (distance_to_segment(after, before, shared) <= kBorderToleranceM ||
            distance_to_segment(before, shared, after) <= kBorderToleranceM) {
          return describe_edge(v, i) + " and " + describe_edge(v, j) +
                 " fold back on each other at " + describe(shared);
        }
        continue;
      }
      if (segment_distance(i0, i1, j0, j1) <= kBorderToleranceM) {
        return describe_edge(v, i) + " and " + describe_edge(v, j) +
               " cross or touch: the edges of a simple polygon meet only at the vertex two "
               "consecutive edges share";
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> polygon_problem(const Polygon& polygon) {
  const std::vector<FloorPoint>& v = polygon.vertices;
  const std::size_t n = v.size();
  if (n < 3) {
    return "a polygon needs at least 3 vertices, this one has " + std::to_string(n);
  }
  if (n > kMaxPolygonVertices) {
    return "a polygon may have at most " + std::to_string(kMaxPolygonVertices) +
           " vertices, this one has " + std::to_string(n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i].x) || !std::isfinite(v[i].y)) {
      return "vertex " + std::to_string(i) + " " + describe(v[i]) + " is not a finite number";
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t next = (i + 1) % n;
    if (distance(v[i], v[next]) <= kBorderToleranceM) {
      if (next == 0) {
        return "the last vertex " + describe(v[i]) +
               " repeats the first: list each vertex once, the polygon closes itself";
      }
      return "vertices " + std::to_string(i) + " and " + std::to_string(next) + " coincide at " +
             describe(v[i]);
    }
  }
  if (auto problem = edges_problem(v)) return problem;
  const double area = std::abs(signed_area(v));
  if (area < kMinPolygonAreaM2) {
    std::ostringstream text;
    text << "the polygon's area is " << area << " m^2, below the minimum of " << kMinPolygonAreaM2
         << " m^2 (are all its vertices on one line?)";
    return text.str();
  }
  return std::nullopt;
}

std::optional<std::string> zones_problem(const Zones& zones) {
  if (auto problem = polygon_problem(zones.a)) return "zone A: " + *problem;
  if (auto problem = polygon_problem(zones.b)) return "zone B: " + *problem;
  const std::vector<FloorPoint>& a = zones.a.vertices;
  const std::vector<FloorPoint>& b = zones.b.vertices;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (segment_distance(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()]) <=
          kBorderToleranceM) {
        return "zones A and B overlap: " + describe_edge(a, i) + " of A and " +
               describe_edge(b, j) +
               " of B cross or touch; a point on both borders would be in both zones, leave a "
               "gap between them";
      }
    }
  }
  // No borders meet, so either the zones are disjoint or one lies wholly inside the other.
  if (contains(zones.a, b.front())) return std::string("zones A and B overlap: B lies inside A");
  if (contains(zones.b, a.front())) return std::string("zones A and B overlap: A lies inside B");
  return std::nullopt;
}

bool contains(const Polygon& polygon, FloorPoint point) {
  if (!std::isfinite(point.x) || !std::isfinite(point.y)) return false;
  const std::vector<FloorPoint>& v = polygon.vertices;
  if (v.empty()) return false;
  bool inside = false;
  for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const FloorPoint a = v[j];
    const FloorPoint b = v[i];
    if (distance_to_segment(point, a, b) <= kBorderToleranceM) return true;
    // Half-open in y, so a ray through a vertex counts the two edges meeting there once.
    if ((a.y > point.y) != (b.y > point.y)) {
      const double x_at_point_y = a.x + (point.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (point.x < x_at_point_y) inside = !inside;
    }
  }
  return inside;
}

Zone zone_of(const Zones& zones, FloorPoint point) {
  if (contains(zones.a, point)) return Zone::kA;
  if (contains(zones.b, point)) return Zone::kB;
  return Zone::kNone;
}

}  // namespace ptg::counting
