// Raster primitives of osmag::Rasterizer (private to src/lib/render): real intervals, the cell-selection rules,
// the carve box of an open passage, and the three row-wise writers (polygon fill, carve fill, wall).
//
// Cell-selection rules (docs/rendering.md, "Rules"): a cell is selected by its CENTRE ((i + 0.5) r from the
// origin) for fills and for the wall's thickness band, and by its closed SQUARE for the wall's "touch" rule. The
// index ranges are first estimated with floor/ceil and then corrected against centreX()/centreY() with the same
// float operations the rest of the code uses, so a cell's membership never depends on rounding in the estimate.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "osmag_llm/rasterizer.h"

namespace osmag
{
namespace raster
{
constexpr double kEps = 1e-9;
constexpr double kPi = 3.14159265358979323846;

/// Real interval [lo, hi] (empty when lo > hi).
struct Interval
{
  double lo;
  double hi;
  bool empty() const { return !(lo <= hi); }
};

const Interval kEmpty{1.0, -1.0};
const Interval kAll{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};

inline Interval intersect(const Interval& a, const Interval& b)
{
  return Interval{std::max(a.lo, b.lo), std::min(a.hi, b.hi)};
}

/// {x : lo <= coef * x + c0 <= hi}
inline Interval linearRange(double coef, double c0, double lo, double hi)
{
  if (std::fabs(coef) < 1e-15)
    return (c0 >= lo && c0 <= hi) ? kAll : kEmpty;
  double x0 = (lo - c0) / coef, x1 = (hi - c0) / coef;
  if (x0 > x1)
    std::swap(x0, x1);
  return Interval{x0, x1};
}

inline Extent polyExtent(const Polygon& poly)
{
  Extent e;
  for (const Point& p : poly)
    e.add(p);
  return e;
}

inline bool overlaps(const Extent& a, const Extent& b)
{
  return !(a.empty() || b.empty() || a.max_x < b.min_x || b.max_x < a.min_x || a.max_y < b.min_y ||
           b.max_y < a.min_y);
}

inline bool contains(const Extent& e, const Point& p)
{
  return p.x >= e.min_x && p.x <= e.max_x && p.y >= e.min_y && p.y <= e.max_y;
}

inline Extent grow(Extent e, double d)
{
  if (!e.empty())
  {
    e.min_x -= d;
    e.min_y -= d;
    e.max_x += d;
    e.max_y += d;
  }
  return e;
}

/// The carve box of an open passage: centres c with s = (c-a).u in [0, L] and w = (c-a).n in [-right, left].
struct CarveBox
{
  Point a;
  double ux, uy, nx, ny, L;
  double left, right;
  Extent box;

  bool contains(const Point& c, double eps) const
  {
    const double s = (c.x - a.x) * ux + (c.y - a.y) * uy;
    const double w = (c.x - a.x) * nx + (c.y - a.y) * ny;
    return s >= -eps && s <= L + eps && w >= -right - eps && w <= left + eps;
  }
  /// Centre-x range of the box on the row y = yc.
  Interval row(double yc) const
  {
    Interval s = linearRange(ux, -a.x * ux + (yc - a.y) * uy, 0.0, L);
    Interval w = linearRange(nx, -a.x * nx + (yc - a.y) * ny, -right, left);
    return intersect(s, w);
  }
};

/// An outline edge (the carve clearance probes measure their distance to these).
struct Edge
{
  Point a;
  Point b;
};

/// Cells of row range whose centre x lies in [lo, hi] (closed); false when none.
bool centresIn(const GridSpec& g, double lo, double hi, int* i0, int* i1);

/// Cells whose centre x lies in [lo, hi) (half open, the even-odd fill rule); false when none.
bool centresInHalfOpen(const GridSpec& g, double lo, double hi, int* i0, int* i1);

/// Rows j whose centre y lies in [lo, hi] (clamped to the grid).
bool rowsWithCentreIn(const GridSpec& g, double lo, double hi, int* j0, int* j1);

/// Rows j whose closed strip [oy + j r, oy + (j+1) r] meets [lo, hi].
bool rowsTouching(const GridSpec& g, double lo, double hi, int* j0, int* j1);

/// x-range on the line y = yc of {p : dist(p, segment a-b) <= h} (a capsule: convex, so one interval).
Interval capsuleRow(const Point& a, const Point& b, double h, double yc);

/// x-range of the part of segment a-b inside the closed strip y0 <= y <= y1.
Interval segmentInStrip(const Point& a, const Point& b, double y0, double y1);

/// Cells whose closed square [ox + i r, ox + (i+1) r] meets [lo, hi] in x.
bool cellsTouching(const GridSpec& g, double lo, double hi, int* i0, int* i1);

/// Row-wise filling of a polygon (even-odd at cell centres) with `value`. On each row the crossings of the
/// centre line y = centreY(j) with the edges are computed with exactly the operations of osmag::pointInPolygon
/// (the half-open test (yi > y) != (yk > y), then xi + (y - yi)(xk - xi)/(yk - yi)), sorted, and the cells
/// between crossing pairs are filled with the half-open rule [x0, x1): a cell is inside iff pointInPolygon says
/// its centre is, bit for bit (the gtest compares every cell). `xs` is caller-owned scratch.
void fillPolygon(const Polygon& poly, const GridSpec& g, int8_t value, std::vector<int8_t>& data,
                 std::vector<double>& xs);

/// Fills the cells whose centre lies in the carve box.
void fillCarve(const CarveBox& c, const GridSpec& g, int8_t value, std::vector<int8_t>& data);

/// Draws segment a-b as a wall (centres within h, plus every cell whose closed square it touches) with `value`,
/// except the cells whose centre is inside one of `skip` (the carve boxes opening this edge).
/// Two rules per row, because each alone fails: the band (centres within h of the segment, a capsule, so one
/// interval per row) gives the wall its thickness; the touch rule (every cell whose closed square the segment
/// meets) keeps a thin or diagonal wall 4-connected at any resolution, so no 8-connected path slips through it
/// between two centres (docs/rendering.md, "Rules", item 4).
void drawWall(const Point& a, const Point& b, double h, const GridSpec& g, int8_t value,
              const std::vector<const CarveBox*>& skip, std::vector<int8_t>& data);

}  // namespace raster
}  // namespace osmag
