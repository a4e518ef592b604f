#include "osmag_llm/map/geometry.h"

#include "osmag_llm/map/polygon_ops.h"

#include <algorithm>
#include <cmath>

namespace osmag
{

namespace
{
// A point further than this outside a polygon's bounding box is outside the polygon whatever the rounding of the
// ray-casting intersections (which stay within a few ulps of the vertices): the pre-check never changes a result.
constexpr double kBoxMargin = 1e-6;
}  // namespace

void BBox::add(const Point& p)
{
  min_x = std::min(min_x, p.x);
  min_y = std::min(min_y, p.y);
  max_x = std::max(max_x, p.x);
  max_y = std::max(max_y, p.y);
}

bool BBox::contains(const Point& p, double margin) const
{
  return p.x >= min_x - margin && p.x <= max_x + margin && p.y >= min_y - margin && p.y <= max_y + margin;
}

double BBox::distance(const Point& p) const
{
  if (empty())
    return std::numeric_limits<double>::infinity();
  const double dx = std::max(std::max(min_x - p.x, 0.0), p.x - max_x);
  const double dy = std::max(std::max(min_y - p.y, 0.0), p.y - max_y);
  return std::hypot(dx, dy);
}

BBox BBox::of(const Polygon& poly)
{
  BBox b;
  for (const Point& p : poly)
    b.add(p);
  return b;
}

double polygonArea(const Polygon& poly)
{
  return geom::polygonArea(poly);
}

Point polygonCentroid(const Polygon& poly)
{
  return geom::polygonCentroid(poly);
}

bool pointInPolygon(const Point& p, const Polygon& poly)
{
  return geom::pointInPolygon(p, poly);
}

bool pointInPolygon(const Point& p, const Polygon& poly, const BBox& box)
{
  if (!box.contains(p, kBoxMargin))
    return false;
  return pointInPolygon(p, poly);
}

double pointSegmentDistance(const Point& p, const Point& a, const Point& b)
{
  return geom::pointSegmentDistance(p, a, b);
}

double boundaryDistance(const Point& p, const Polygon& poly)
{
  const size_t n = poly.size();
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i)
    best = std::min(best, pointSegmentDistance(p, poly[i], poly[(i + 1) % n]));
  return best;
}

bool pointInOrOn(const Point& p, const Polygon& poly, double tol)
{
  return pointInPolygon(p, poly) || boundaryDistance(p, poly) <= tol;
}

Point interiorPoint(const Polygon& poly)
{
  const Point c = polygonCentroid(poly);
  if (pointInPolygon(c, poly))
    return c;
  std::vector<double> ys;
  ys.reserve(poly.size());
  for (const Point& p : poly)
    ys.push_back(p.y);
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());  // == merges -0.0 and 0.0 like Python's set
  bool found = false;
  Point best;
  double best_w = -1.0;
  const size_t n = poly.size();
  std::vector<double> xs;
  for (size_t k = 0; k + 1 < ys.size(); ++k)
  {
    const double y = 0.5 * (ys[k] + ys[k + 1]);
    xs.clear();
    for (size_t i = 0; i < n; ++i)
    {
      const Point& p1 = poly[i];
      const Point& p2 = poly[(i + 1) % n];
      if ((p1.y > y) != (p2.y > y))
        xs.push_back(p1.x + (y - p1.y) * (p2.x - p1.x) / (p2.y - p1.y));
    }
    std::sort(xs.begin(), xs.end());
    for (size_t i = 0; i + 1 < xs.size(); i += 2)
    {
      const double w = xs[i + 1] - xs[i];
      if (w > best_w)
      {
        best_w = w;
        best = Point(0.5 * (xs[i] + xs[i + 1]), y);
        found = true;
      }
    }
  }
  return found ? best : c;
}

}  // namespace osmag
