// Zones A (exterior side) and B (interior side) of the people-flow counter, as polygons on the
// floor in metres (seed 003 section 2.4.4): validation with a message a person can act on, and
// which zone a floor point lies in.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace ptg::counting {

// A point on the floor plane, in metres, in the frame the tracker reports tracks in.
struct FloorPoint {
  double x = 0;
  double y = 0;
};

// A simple polygon: each vertex listed once, in either winding, the closing edge implied.
struct Polygon {
  std::vector<FloorPoint> vertices;
};

// Zone A is closer to the exterior of the room, zone B to the interior (seed 003 section 2.4.4,
// Fig. 9a). A point is in at most one of them: validation rejects zones that share any point.
struct Zones {
  Polygon a;
  Polygon b;
};

enum class Zone { kNone, kA, kB };

// A point closer than this to a polygon's border is on the border, and a point on the border is
// inside. The tolerance makes the answer the same for a point computed to lie on an edge whatever
// its rounding; a nanometre is far below anything a tracker measures.
inline constexpr double kBorderToleranceM = 1e-9;
// Validation is quadratic in the number of vertices; a zone drawn by hand has a handful.
inline constexpr std::size_t kMaxPolygonVertices = 1000;
// Below this the polygon is a sliver (or all its vertices are on one line): 1 mm^2.
inline constexpr double kMinPolygonAreaM2 = 1e-6;

// What is wrong with the polygon, or nothing when it is a valid simple polygon: at least 3 and at
// most kMaxPolygonVertices finite vertices, no two consecutive vertices equal, edges that meet
// only where consecutive edges share a vertex, and an area of at least kMinPolygonAreaM2.
[[nodiscard]] std::optional<std::string> polygon_problem(const Polygon& polygon);

// What is wrong with the zones, or nothing: each polygon valid (message prefixed "zone A: " or
// "zone B: "), and A and B disjoint, borders included, so no point is in both.
[[nodiscard]] std::optional<std::string> zones_problem(const Zones& zones);

// Even-odd rule; a point on the border (within kBorderToleranceM) is inside. Expects a valid
// polygon.
[[nodiscard]] bool contains(const Polygon& polygon, FloorPoint point);

// The zone the point lies in; kNone for a point in neither (or a NaN point). Expects valid zones.
[[nodiscard]] Zone zone_of(const Zones& zones, FloorPoint point);

}  // namespace ptg::counting
