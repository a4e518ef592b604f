// Raster primitives (src/lib/render/raster_primitives.h): which cells a fill, a carve box or a wall covers.
#include "raster_primitives.h"

namespace osmag
{
namespace raster
{

/// Cells of row range whose centre x lies in [lo, hi] (closed); false when none.
bool centresIn(const GridSpec& g, double lo, double hi, int* i0, int* i1)
{
  if (!(lo <= hi) || g.width <= 0)
    return false;
  const double r = g.resolution;
  const double f0 = std::ceil((lo - g.origin_x) / r - 0.5);
  const double f1 = std::floor((hi - g.origin_x) / r - 0.5);
  if (f1 < 0.0 || f0 > g.width - 1.0 || f0 > f1 + 1.0)
    return false;
  int a = static_cast<int>(std::max(0.0, f0));
  int b = static_cast<int>(std::min(g.width - 1.0, f1));
  // make the float decision exact against centreX()
  while (a > 0 && g.centreX(a - 1) >= lo)
    --a;
  while (a <= b && g.centreX(a) < lo)
    ++a;
  while (b < g.width - 1 && g.centreX(b + 1) <= hi)
    ++b;
  while (b >= a && g.centreX(b) > hi)
    --b;
  *i0 = a;
  *i1 = b;
  return a <= b;
}

/// Cells whose centre x lies in [lo, hi) (half open, the even-odd fill rule); false when none.
bool centresInHalfOpen(const GridSpec& g, double lo, double hi, int* i0, int* i1)
{
  if (!(lo < hi) || g.width <= 0)
    return false;
  const double r = g.resolution;
  const double f0 = std::ceil((lo - g.origin_x) / r - 0.5);
  const double f1 = std::floor((hi - g.origin_x) / r - 0.5);
  if (f1 < -1.0 || f0 > g.width - 1.0 || f0 > f1 + 1.0)
    return false;
  int a = static_cast<int>(std::max(0.0, f0));
  int b = static_cast<int>(std::min(g.width - 1.0, std::max(0.0, f1)));
  while (a > 0 && g.centreX(a - 1) >= lo)
    --a;
  while (a < g.width && g.centreX(a) < lo)
    ++a;
  while (b < g.width - 1 && g.centreX(b + 1) < hi)
    ++b;
  while (b >= 0 && g.centreX(b) >= hi)
    --b;
  *i0 = a;
  *i1 = b;
  return a <= b;
}

/// Rows j whose centre y lies in [lo, hi] (clamped to the grid).
bool rowsWithCentreIn(const GridSpec& g, double lo, double hi, int* j0, int* j1)
{
  if (!(lo <= hi) || g.height <= 0)
    return false;
  const double r = g.resolution;
  const double f0 = std::floor((lo - g.origin_y) / r - 0.5);  // one row of slack each side, filtered by callers
  const double f1 = std::ceil((hi - g.origin_y) / r - 0.5);
  if (f1 < 0.0 || f0 > g.height - 1.0)
    return false;
  *j0 = static_cast<int>(std::max(0.0, f0));
  *j1 = static_cast<int>(std::min(g.height - 1.0, f1));
  return *j0 <= *j1;
}

/// Rows j whose closed strip [oy + j r, oy + (j+1) r] meets [lo, hi].
bool rowsTouching(const GridSpec& g, double lo, double hi, int* j0, int* j1)
{
  if (!(lo <= hi) || g.height <= 0)
    return false;
  const double r = g.resolution;
  const double f0 = std::ceil((lo - g.origin_y) / r - 1.0);
  const double f1 = std::floor((hi - g.origin_y) / r);
  if (f1 < 0.0 || f0 > g.height - 1.0)
    return false;
  *j0 = static_cast<int>(std::max(0.0, f0));
  *j1 = static_cast<int>(std::min(g.height - 1.0, f1));
  return *j0 <= *j1;
}

/// x-range on the line y = yc of {p : dist(p, segment a-b) <= h} (a capsule: convex, so one interval).
Interval capsuleRow(const Point& a, const Point& b, double h, double yc)
{
  Interval out = kEmpty;
  auto unite = [&out](const Interval& iv) {
    if (iv.empty())
      return;
    if (out.empty())
      out = iv;
    else
      out = Interval{std::min(out.lo, iv.lo), std::max(out.hi, iv.hi)};
  };
  for (const Point* p : {&a, &b})
  {
    const double dy = yc - p->y;
    if (std::fabs(dy) <= h)
    {
      const double w = std::sqrt(std::max(0.0, h * h - dy * dy));
      unite(Interval{p->x - w, p->x + w});
    }
  }
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double L = std::hypot(dx, dy);
  if (L > 0.0)
  {
    const double ux = dx / L, uy = dy / L;
    const double nx = -uy, ny = ux;
    // s = (x - a.x) ux + (yc - a.y) uy in [0, L];  w = (x - a.x) nx + (yc - a.y) ny in [-h, h]
    Interval s = linearRange(ux, -a.x * ux + (yc - a.y) * uy, 0.0, L);
    Interval w = linearRange(nx, -a.x * nx + (yc - a.y) * ny, -h, h);
    unite(intersect(s, w));
  }
  return out;
}

/// x-range of the part of segment a-b inside the closed strip y0 <= y <= y1.
Interval segmentInStrip(const Point& a, const Point& b, double y0, double y1)
{
  const double dy = b.y - a.y;
  if (dy == 0.0)
  {
    if (a.y < y0 || a.y > y1)
      return kEmpty;
    return Interval{std::min(a.x, b.x), std::max(a.x, b.x)};
  }
  double t0 = (y0 - a.y) / dy, t1 = (y1 - a.y) / dy;
  if (t0 > t1)
    std::swap(t0, t1);
  t0 = std::max(0.0, t0);
  t1 = std::min(1.0, t1);
  if (t0 > t1)
    return kEmpty;
  const double xa = a.x + t0 * (b.x - a.x), xb = a.x + t1 * (b.x - a.x);
  return Interval{std::min(xa, xb), std::max(xa, xb)};
}

/// Cells whose closed square [ox + i r, ox + (i+1) r] meets [lo, hi] in x.
bool cellsTouching(const GridSpec& g, double lo, double hi, int* i0, int* i1)
{
  if (!(lo <= hi) || g.width <= 0)
    return false;
  const double r = g.resolution;
  const double f0 = std::ceil((lo - g.origin_x) / r - 1.0);
  const double f1 = std::floor((hi - g.origin_x) / r);
  if (f1 < 0.0 || f0 > g.width - 1.0)
    return false;
  *i0 = static_cast<int>(std::max(0.0, f0));
  *i1 = static_cast<int>(std::min(g.width - 1.0, f1));
  return *i0 <= *i1;
}

/// Row-wise filling of a polygon (even-odd at cell centres) with `value`.
void fillPolygon(const Polygon& poly, const GridSpec& g, int8_t value, std::vector<int8_t>& data,
                 std::vector<double>& xs)
{
  const std::size_t n = poly.size();
  if (n < 3)
    return;
  const Extent e = polyExtent(poly);
  int j0, j1;
  if (!rowsWithCentreIn(g, e.min_y, e.max_y, &j0, &j1))
    return;
  for (int j = j0; j <= j1; ++j)
  {
    const double y = g.centreY(j);
    xs.clear();
    std::size_t k = n - 1;
    for (std::size_t i = 0; i < n; ++i)
    {
      const double xi = poly[i].x, yi = poly[i].y, xk = poly[k].x, yk = poly[k].y;
      if ((yi > y) != (yk > y))
        xs.push_back(xi + (y - yi) * (xk - xi) / (yk - yi));
      k = i;
    }
    if (xs.size() < 2)
      continue;
    std::sort(xs.begin(), xs.end());
    int8_t* row = data.data() + static_cast<std::size_t>(j) * g.width;
    for (std::size_t m = 0; m + 1 < xs.size(); m += 2)
    {
      int i0, i1;
      if (centresInHalfOpen(g, xs[m], xs[m + 1], &i0, &i1))
        std::fill(row + i0, row + i1 + 1, value);
    }
  }
}

/// Fills the cells whose centre lies in the carve box.
void fillCarve(const CarveBox& c, const GridSpec& g, int8_t value, std::vector<int8_t>& data)
{
  int j0, j1;
  if (!rowsWithCentreIn(g, c.box.min_y, c.box.max_y, &j0, &j1))
    return;
  for (int j = j0; j <= j1; ++j)
  {
    const Interval iv = c.row(g.centreY(j));
    int i0, i1;
    if (centresIn(g, iv.lo, iv.hi, &i0, &i1))
    {
      int8_t* row = data.data() + static_cast<std::size_t>(j) * g.width;
      std::fill(row + i0, row + i1 + 1, value);
    }
  }
}

namespace
{
/// A row this far outside a carve box's bounding box misses the box: 1 um, plus a relative part far above the
/// rounding of CarveBox::row (about 1e-16 of the coordinates' magnitude).
double rowMargin(double yc, const CarveBox& c)
{
  return 1e-6 + 1e-9 * (std::fabs(yc) + std::fabs(c.box.min_x) + std::fabs(c.box.max_x));
}
}  // namespace

/// Draws segment a-b as a wall (centres within h, plus every cell whose closed square it touches) with `value`,
/// except the cells whose centre is inside one of `skip` (the carve boxes opening this edge).
void drawWall(const Point& a, const Point& b, double h, const GridSpec& g, int8_t value,
              const std::vector<const CarveBox*>& skip, std::vector<int8_t>& data)
{
  const double ext = std::max(h, 0.0);
  int j0, j1;
  if (!rowsTouching(g, std::min(a.y, b.y) - ext, std::max(a.y, b.y) + ext, &j0, &j1))
    return;
  const double r = g.resolution;
  int ranges[4];
  Interval carve_rows[8];
  for (int j = j0; j <= j1; ++j)
  {
    const double yc = g.centreY(j);
    int nr = 0;
    if (h > 0.0)
    {
      const Interval band = capsuleRow(a, b, h, yc);
      if (centresIn(g, band.lo, band.hi, &ranges[0], &ranges[1]))
        nr = 2;
    }
    const double y0 = g.origin_y + j * r, y1 = g.origin_y + (j + 1) * r;
    const Interval cover = segmentInStrip(a, b, y0, y1);
    if (cellsTouching(g, cover.lo, cover.hi, &ranges[nr], &ranges[nr + 1]))
      nr += 2;
    if (nr == 0)
      continue;
    // carve cell ranges on this row
    int nc = 0;
    int cr[16];
    for (const CarveBox* c : skip)
    {
      if (nc >= 8)
        break;
      if (yc < c->box.min_y - rowMargin(yc, *c) || yc > c->box.max_y + rowMargin(yc, *c))
        continue;  // the row misses the box (its bounding box, with a margin far above rounding): empty anyway
      carve_rows[nc] = c->row(yc);
      int c0, c1;
      if (centresIn(g, carve_rows[nc].lo, carve_rows[nc].hi, &c0, &c1))
      {
        cr[2 * nc] = c0;
        cr[2 * nc + 1] = c1;
        ++nc;
      }
    }
    int8_t* row = data.data() + static_cast<std::size_t>(j) * g.width;
    for (int q = 0; q < nr; q += 2)
    {
      if (nc == 0)
      {
        std::fill(row + ranges[q], row + ranges[q + 1] + 1, value);
        continue;
      }
      for (int i = ranges[q]; i <= ranges[q + 1]; ++i)
      {
        bool skipped = false;
        for (int m = 0; m < nc && !skipped; ++m)
          skipped = i >= cr[2 * m] && i <= cr[2 * m + 1];
        if (!skipped)
          row[i] = value;
      }
    }
  }
}

}  // namespace raster
}  // namespace osmag
