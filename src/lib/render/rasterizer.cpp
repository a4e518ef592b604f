// osmag::Rasterizer (include/osmag_llm/rasterizer.h): exact scanline rendering at cell centres.
//
// Order of the passes (each one only ever writes the cells it owns, so none undoes another):
//   1. every cell = the `outside` value;
//   2. area interiors free (even-odd rule at the cell centre, the same float operations as osmag::pointInPolygon);
//   3. the carve box of every open passage free (it bridges double walls and gaps between outlines);
//   4. every outline edge lethal, except the cells inside the carve boxes of the passages running along it;
//   5. closed passages lethal (their segment drawn as a wall);
//   6. furniture lethal.
#include "osmag_llm/rasterizer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>
#include <string>

namespace osmag
{

const char* toString(OutsidePolicy policy)
{
  switch (policy)
  {
    case OutsidePolicy::Unknown:
      return "unknown";
    case OutsidePolicy::Lethal:
      return "lethal";
    case OutsidePolicy::Free:
      return "free";
  }
  return "unknown";
}

bool parseOutsidePolicy(const std::string& text, OutsidePolicy* out)
{
  std::string t;
  for (char c : text)
    t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  if (t == "unknown")
    *out = OutsidePolicy::Unknown;
  else if (t == "lethal")
    *out = OutsidePolicy::Lethal;
  else if (t == "free")
    *out = OutsidePolicy::Free;
  else
    return false;
  return true;
}

const char* toString(RenderAreaKind kind)
{
  switch (kind)
  {
    case RenderAreaKind::Room:
      return "room";
    case RenderAreaKind::Structure:
      return "structure";
    case RenderAreaKind::Outside:
      return "outside";
  }
  return "room";
}

void Extent::add(const Point& p)
{
  min_x = std::min(min_x, p.x);
  min_y = std::min(min_y, p.y);
  max_x = std::max(max_x, p.x);
  max_y = std::max(max_y, p.y);
}

void Extent::add(const Extent& e)
{
  if (e.empty())
    return;
  add(Point(e.min_x, e.min_y));
  add(Point(e.max_x, e.max_y));
}

Extent RenderInput::extent() const
{
  Extent e;
  for (const RenderArea& a : areas)
    for (const Point& p : a.polygon)
      e.add(p);
  for (const RenderFurniture& f : furniture)
    for (const Point& p : f.polygon)
      e.add(p);
  return e;
}

void RenderInput::transform(const Transform2D& t)
{
  for (RenderArea& a : areas)
    for (Point& p : a.polygon)
      p = t.apply(p);
  for (RenderPassage& p : passages)
  {
    p.a = t.apply(p.a);
    p.b = t.apply(p.b);
  }
  for (RenderFurniture& f : furniture)
    for (Point& p : f.polygon)
      p = t.apply(p);
}

std::vector<std::string> RenderInput::setClosed(const std::vector<std::string>& refs)
{
  std::vector<bool> used(refs.size(), false);
  for (RenderPassage& p : passages)
  {
    p.closed = false;
    for (std::size_t k = 0; k < refs.size(); ++k)
    {
      if (!refs[k].empty() && (refs[k] == p.id || refs[k] == p.name))
      {
        p.closed = true;
        used[k] = true;
      }
    }
  }
  std::vector<std::string> unmatched;
  for (std::size_t k = 0; k < refs.size(); ++k)
    if (!used[k])
      unmatched.push_back(refs[k]);
  return unmatched;
}

bool GridSpec::worldToCell(double x, double y, int* i, int* j) const
{
  const double fi = std::floor((x - origin_x) / resolution);
  const double fj = std::floor((y - origin_y) / resolution);
  const double big = 2e9;
  *i = static_cast<int>(std::max(-big, std::min(big, fi)));
  *j = static_cast<int>(std::max(-big, std::min(big, fj)));
  return *i >= 0 && *j >= 0 && *i < width && *j < height;
}

bool GridSpec::operator==(const GridSpec& o) const
{
  return origin_x == o.origin_x && origin_y == o.origin_y && resolution == o.resolution && width == o.width &&
         height == o.height;
}

GridSpec GridSpec::fit(const Extent& extent, double resolution, double padding)
{
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw std::invalid_argument("grid resolution must be > 0, got " + std::to_string(resolution));
  if (extent.empty())
    throw std::invalid_argument("nothing to render: the extent is empty (no area on this level?)");
  padding = std::max(0.0, padding);
  GridSpec g;
  g.resolution = resolution;
  const double i0 = std::floor((extent.min_x - padding) / resolution);
  const double j0 = std::floor((extent.min_y - padding) / resolution);
  const double i1 = std::ceil((extent.max_x + padding) / resolution);
  const double j1 = std::ceil((extent.max_y + padding) / resolution);
  if (!(i1 - i0 < 2e9 && j1 - j0 < 2e9))
    throw std::length_error("grid too large at this resolution");
  g.origin_x = i0 * resolution;
  g.origin_y = j0 * resolution;
  g.width = std::max(1, static_cast<int>(i1 - i0));
  g.height = std::max(1, static_cast<int>(j1 - j0));
  return g;
}

GridStats countCells(const Grid& grid)
{
  GridStats s;
  for (int8_t v : grid.data)
  {
    if (v == kCellFree)
      ++s.free;
    else if (v == kCellLethal)
      ++s.lethal;
    else if (v == kCellUnknown)
      ++s.unknown;
    else
      ++s.other;
  }
  return s;
}

// ============================================================================================== rasterization
namespace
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

Interval intersect(const Interval& a, const Interval& b)
{
  return Interval{std::max(a.lo, b.lo), std::min(a.hi, b.hi)};
}

/// {x : lo <= coef * x + c0 <= hi}
Interval linearRange(double coef, double c0, double lo, double hi)
{
  if (std::fabs(coef) < 1e-15)
    return (c0 >= lo && c0 <= hi) ? kAll : kEmpty;
  double x0 = (lo - c0) / coef, x1 = (hi - c0) / coef;
  if (x0 > x1)
    std::swap(x0, x1);
  return Interval{x0, x1};
}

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

Extent polyExtent(const Polygon& poly)
{
  Extent e;
  for (const Point& p : poly)
    e.add(p);
  return e;
}

bool overlaps(const Extent& a, const Extent& b)
{
  return !(a.empty() || b.empty() || a.max_x < b.min_x || b.max_x < a.min_x || a.max_y < b.min_y ||
           b.max_y < a.min_y);
}

bool contains(const Extent& e, const Point& p)
{
  return p.x >= e.min_x && p.x <= e.max_x && p.y >= e.min_y && p.y <= e.max_y;
}

Extent grow(Extent e, double d)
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

struct Edge
{
  Point a;
  Point b;
};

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

}  // namespace

struct Rasterizer::Scratch
{
  std::vector<double> xs;          // scanline crossings
  std::vector<CarveBox> boxes;     // carve boxes of the open passages
  std::vector<Extent> area_ext;    // bounding boxes of the areas
  std::vector<Edge> near;          // edges near one passage
  std::vector<const CarveBox*> skip;
};

Rasterizer::Rasterizer(const RenderOptions& options) : options_(options), scratch_(new Scratch) {}

Rasterizer::~Rasterizer() = default;

Rasterizer::Rasterizer(const Rasterizer& other) : options_(other.options_), scratch_(new Scratch) {}

Rasterizer& Rasterizer::operator=(const Rasterizer& other)
{
  options_ = other.options_;
  return *this;
}

Grid Rasterizer::render(const RenderInput& input, const GridSpec& spec)
{
  Grid g;
  render(input, spec, &g);
  return g;
}

void Rasterizer::render(const RenderInput& input, const GridSpec& spec, Grid* out)
{
  if (!(spec.resolution > 0.0) || !std::isfinite(spec.resolution))
    throw std::invalid_argument("grid resolution must be > 0");
  if (spec.width < 0 || spec.height < 0)
    throw std::invalid_argument("grid size must be >= 0");
  if (spec.size() > options_.max_cells)
    throw std::length_error("grid of " + std::to_string(spec.width) + " x " + std::to_string(spec.height) +
                            " cells is larger than max_cells " + std::to_string(options_.max_cells) +
                            ": use a coarser resolution or a window");
  const GridSpec& g = spec;
  const double r = g.resolution;
  out->spec = spec;
  const int8_t outside = options_.outside == OutsidePolicy::Lethal ? kCellLethal
                         : options_.outside == OutsidePolicy::Free ? kCellFree
                                                                   : kCellUnknown;
  out->data.resize(spec.size());  // no reallocation when the size is unchanged
  std::fill(out->data.begin(), out->data.end(), outside);
  std::vector<int8_t>& data = out->data;
  const double h = 0.5 * std::max(0.0, options_.wall_thickness) + kEps;

  Scratch& sc = *scratch_;
  // 2. area interiors
  for (const RenderArea& a : input.areas)
    fillPolygon(a.polygon, g, kCellFree, data, sc.xs);

  // 3. carve boxes of the open passages
  carves_.resize(input.passages.size());
  std::vector<CarveBox>& boxes = sc.boxes;
  boxes.clear();
  const double d0 = std::max(h, 0.75 * r) + std::max(0.0, options_.passage_margin);
  const double dmax = std::max(d0, options_.max_passage_depth);
  const double clear = h + r;
  std::vector<Extent>& area_ext = sc.area_ext;
  area_ext.resize(input.areas.size());
  for (std::size_t k = 0; k < input.areas.size(); ++k)
    area_ext[k] = polyExtent(input.areas[k].polygon);
  std::vector<Edge>& near = sc.near;
  for (std::size_t k = 0; k < input.passages.size(); ++k)
  {
    const RenderPassage& p = input.passages[k];
    PassageCarve& pc = carves_[k];
    pc.id = p.id;  // no allocation when the id fits the string's capacity (re-renders of the same input)
    pc.closed = p.closed;
    pc.depth_left = pc.depth_right = 0.0;
    pc.left_reaches_area = pc.right_reaches_area = false;
    const double dx = p.b.x - p.a.x, dy = p.b.y - p.a.y;
    const double L = std::hypot(dx, dy);
    if (p.closed || !(L > 0.0))
      continue;
    CarveBox c;
    c.a = p.a;
    c.L = L;
    c.ux = dx / L;
    c.uy = dy / L;
    c.nx = -c.uy;
    c.ny = c.ux;
    const Point m(0.5 * (p.a.x + p.b.x), 0.5 * (p.a.y + p.b.y));
    // the edges near the passage, for the clearance probes
    Extent reach;
    reach.add(p.a);
    reach.add(p.b);
    reach = grow(reach, dmax + clear + r);
    near.clear();
    for (std::size_t q = 0; q < input.areas.size(); ++q)
    {
      if (!overlaps(area_ext[q], reach))
        continue;
      const Polygon& poly = input.areas[q].polygon;
      for (std::size_t i = 0, n = poly.size(); i < n; ++i)
        near.push_back(Edge{poly[i], poly[(i + 1) % n]});
    }
    double depth[2] = {d0, d0};
    bool found[2] = {false, false};
    for (int side = 0; side < 2; ++side)
    {
      const double sg = side == 0 ? 1.0 : -1.0;
      for (double d = d0; d <= dmax + 1e-12; d += 0.5 * r)
      {
        const Point q(m.x + sg * d * c.nx, m.y + sg * d * c.ny);
        bool inside = false;
        for (std::size_t t = 0; t < input.areas.size() && !inside; ++t)
          inside = contains(area_ext[t], q) && osmag::pointInPolygon(q, input.areas[t].polygon);
        if (!inside)
          continue;
        bool is_clear = true;
        for (const Edge& e : near)
        {
          if (osmag::pointSegmentDistance(q, e.a, e.b) <= clear)
          {
            is_clear = false;
            break;
          }
        }
        if (is_clear)
        {
          depth[side] = std::max(d0, d + r);
          found[side] = true;
          break;
        }
      }
    }
    c.left = depth[0];
    c.right = depth[1];
    Extent box;
    for (double s : {0.0, L})
      for (double w : {c.left, -c.right})
        box.add(Point(p.a.x + s * c.ux + w * c.nx, p.a.y + s * c.uy + w * c.ny));
    c.box = box;
    pc.depth_left = c.left;
    pc.depth_right = c.right;
    pc.left_reaches_area = found[0];
    pc.right_reaches_area = found[1];
    boxes.push_back(c);
  }
  for (const CarveBox& c : boxes)
    fillCarve(c, g, kCellFree, data);

  // 4. walls
  const double sin_tol = std::sin(std::max(0.0, std::min(90.0, options_.parallel_tolerance_deg)) * kPi / 180.0);
  std::vector<const CarveBox*>& skip = sc.skip;
  for (const RenderArea& a : input.areas)
  {
    const Polygon& poly = a.polygon;
    const std::size_t n = poly.size();
    if (n < 2)
      continue;
    for (std::size_t i = 0; i < n; ++i)
    {
      const Point& p0 = poly[i];
      const Point& p1 = poly[(i + 1) % n];
      skip.clear();
      if (!boxes.empty())
      {
        Extent eb;
        eb.add(p0);
        eb.add(p1);
        eb = grow(eb, std::max(h, r));
        const double ex = p1.x - p0.x, ey = p1.y - p0.y;
        const double el = std::hypot(ex, ey);
        for (const CarveBox& c : boxes)
        {
          if (!overlaps(eb, c.box))
            continue;
          const bool parallel = el > 0.0 && std::fabs(ex * c.uy - ey * c.ux) <= sin_tol * el;
          const bool inside = c.contains(p0, 1e-6) && c.contains(p1, 1e-6);
          if (parallel || inside)
            skip.push_back(&c);
        }
      }
      drawWall(p0, p1, h, g, kCellLethal, skip, data);
    }
  }

  // 5. closed passages
  skip.clear();
  for (const RenderPassage& p : input.passages)
    if (p.closed)
      drawWall(p.a, p.b, h, g, kCellLethal, skip, data);

  // 6. furniture
  if (options_.furniture_lethal)
  {
    for (const RenderFurniture& f : input.furniture)
    {
      const Polygon& poly = f.polygon;
      const std::size_t n = poly.size();
      if (n == 0)
        continue;
      if (f.closed_ring && n >= 3)
        fillPolygon(poly, g, kCellLethal, data, sc.xs);
      const std::size_t segs = f.closed_ring ? n : n - 1;
      for (std::size_t i = 0; i < segs; ++i)
        drawWall(poly[i], poly[(i + 1) % n], 0.0, g, kCellLethal, skip, data);
      if (n == 1)
        drawWall(poly[0], poly[0], 0.0, g, kCellLethal, skip, data);
    }
  }
}

}  // namespace osmag
