// The polygon formulas of the project, once (header-only, ROS-free): shoelace area, centroid, even-odd point in
// polygon, point-segment distance, on any point type with public x, y and a (x, y) constructor. The map model
// (osmag::Point, src/lib/map/geometry.cpp, the port of src/osmag_llm/map/geometry.py: same formulas in the same
// order) and the planner (osmag::nav::Vec2, route_graph.h) both use these, so they decide containment alike.
#ifndef OSMAG_LLM_MAP_POLYGON_OPS_H
#define OSMAG_LLM_MAP_POLYGON_OPS_H

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace osmag
{
namespace geom
{

/// Unsigned shoelace area of an open ring.
template <class P>
double polygonArea(const std::vector<P>& poly)
{
  double s = 0.0;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const P& p1 = poly[i];
    const P& p2 = poly[(i + 1) % n];
    s += p1.x * p2.y - p2.x * p1.y;
  }
  return std::abs(s) * 0.5;
}

/// Area centroid; the mean of the vertices for a degenerate ring (|signed area| < 1e-12), P() for none.
template <class P>
P polygonCentroid(const std::vector<P>& poly)
{
  double a = 0.0, cx = 0.0, cy = 0.0;
  const std::size_t n = poly.size();
  if (n == 0)
    return P();
  for (std::size_t i = 0; i < n; ++i)
  {
    const P& p1 = poly[i];
    const P& p2 = poly[(i + 1) % n];
    const double c = p1.x * p2.y - p2.x * p1.y;
    a += c;
    cx += (p1.x + p2.x) * c;
    cy += (p1.y + p2.y) * c;
  }
  if (std::abs(a) < 1e-12)
  {
    double sx = 0.0, sy = 0.0;
    for (const P& p : poly)
      sx += p.x;
    for (const P& p : poly)
      sy += p.y;
    return P(sx / static_cast<double>(n), sy / static_cast<double>(n));
  }
  return P(cx / (3.0 * a), cy / (3.0 * a));
}

/// Even-odd rule (a point on the boundary may fall either way).
template <class P>
bool pointInPolygon(const P& p, const std::vector<P>& poly)
{
  bool inside = false;
  const std::size_t n = poly.size();
  if (n == 0)
    return false;
  std::size_t j = n - 1;
  for (std::size_t i = 0; i < n; ++i)
  {
    const double xi = poly[i].x, yi = poly[i].y, xj = poly[j].x, yj = poly[j].y;
    if ((yi > p.y) != (yj > p.y))
    {
      const double xc = xi + (p.y - yi) * (xj - xi) / (yj - yi);
      if (p.x < xc)
        inside = !inside;
    }
    j = i;
  }
  return inside;
}

/// Distance from p to the segment a-b.
template <class P>
double pointSegmentDistance(const P& p, const P& a, const P& b)
{
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double L2 = dx * dx + dy * dy;
  const double t = L2 <= 0.0 ? 0.0 : std::max(0.0, std::min(1.0, ((p.x - a.x) * dx + (p.y - a.y) * dy) / L2));
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

}  // namespace geom
}  // namespace osmag

#endif  // OSMAG_LLM_MAP_POLYGON_OPS_H
