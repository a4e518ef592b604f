// Planar geometry on the osmag frame (metres): polygons as open rings (last != first).
// C++ port of src/osmag_llm/map/geometry.py; the same formulas in the same order, so that decisions taken on these
// values (containment, tie-breaks by area) agree with the Python model.
#ifndef OSMAG_LLM_MAP_GEOMETRY_H
#define OSMAG_LLM_MAP_GEOMETRY_H

#include <limits>
#include <vector>

namespace osmag
{

struct Point
{
  double x = 0.0;
  double y = 0.0;
  Point() = default;
  Point(double x_, double y_) : x(x_), y(y_) {}
  bool operator==(const Point& o) const { return x == o.x && y == o.y; }
  bool operator!=(const Point& o) const { return !(*this == o); }
};

using Polygon = std::vector<Point>;

/// Axis-aligned bounding box; empty() until a point is added.
struct BBox
{
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();

  bool empty() const { return min_x > max_x; }
  void add(const Point& p);
  /// True when p lies inside the box grown by `margin` on every side.
  bool contains(const Point& p, double margin = 0.0) const;
  /// Euclidean distance from p to the box (0 inside).
  double distance(const Point& p) const;
  static BBox of(const Polygon& poly);
};

/// Unsigned shoelace area.
double polygonArea(const Polygon& poly);
/// Area centroid; the vertex mean for degenerate polygons.
Point polygonCentroid(const Polygon& poly);
/// Even-odd rule (ray casting).  Points exactly on the boundary may go either way: use distances for those.
bool pointInPolygon(const Point& p, const Polygon& poly);
/// pointInPolygon with a bounding-box pre-check (same result; `box` must be BBox::of(poly)).
bool pointInPolygon(const Point& p, const Polygon& poly, const BBox& box);
double pointSegmentDistance(const Point& p, const Point& a, const Point& b);
/// Distance from p to the polygon's boundary (closing edge included).
double boundaryDistance(const Point& p, const Polygon& poly);
bool pointInOrOn(const Point& p, const Polygon& poly, double tol);
/// A point strictly inside the polygon: the centroid when inside, else the midpoint of the widest horizontal chord
/// between two consecutive vertex heights.
Point interiorPoint(const Polygon& poly);

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_GEOMETRY_H
