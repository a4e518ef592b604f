// osmag::Rasterizer (include/osmag_llm/rasterizer.h): the pass - exact scanline rendering at cell centres.
// Files: grid_spec.cpp (GridSpec, RenderInput, option names), raster_primitives.{h,cpp} (which cells a fill, a
// carve box or a wall covers), this file (the order of the passes and the passage carving).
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
#include <cmath>
#include <stdexcept>
#include <string>

#include "extent_index.h"
#include "raster_primitives.h"

namespace osmag
{
using raster::CarveBox;
using raster::Edge;
using raster::ExtentIndex;
using raster::contains;
using raster::drawWall;
using raster::fillCarve;
using raster::fillPolygon;
using raster::grow;
using raster::kEps;
using raster::kPi;
using raster::overlaps;
using raster::polyExtent;

struct Rasterizer::Scratch
{
  std::vector<double> xs;          // scanline crossings
  std::vector<CarveBox> boxes;     // carve boxes of the open passages
  std::vector<Extent> area_ext;    // bounding boxes of the areas
  std::vector<Edge> near;          // edges near one passage
  std::vector<const CarveBox*> skip;
  ExtentIndex areas;               // area_ext, for the passages' nearby edges and probes
  ExtentIndex carves;              // the carve boxes, for the wall pass
  std::vector<Extent> carve_ext;
  std::vector<uint32_t> hits;      // a query's candidates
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

  // 3. carve boxes of the open passages (docs/rendering.md, "Rules", "Passages").
  // A passage a-b opens exactly its segment along the wall, but across it the opening must reach through whatever
  // lies there: a double wall (each room drawn with its own outline, 0.1-0.3 m apart in real maps), or a gap
  // between two outlines that do not quite meet. So the box's depth on each side is probed from the door's
  // midpoint along the normal, every half cell from d0 (just past this wall's thickness) to max_passage_depth: the
  // first probe that lies inside some area AND is farther than wall half-thickness + one cell from every outline
  // edge nearby is free floor beyond all the walls; the box reaches one cell past it. With no such probe the depth
  // stays d0 (the door opens only its own wall) and carves() reports that the side did not reach an area.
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
  sc.areas.build(area_ext);
  std::vector<uint32_t>& hits = sc.hits;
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
    sc.areas.query(reach, &hits);
    for (const uint32_t q : hits)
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
        sc.areas.query(q, &hits);
        for (std::size_t j = 0; j < hits.size() && !inside; ++j)
          inside = contains(area_ext[hits[j]], q) && osmag::pointInPolygon(q, input.areas[hits[j]].polygon);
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

  // 4. walls: an edge skips the cells of the carve boxes of the passages lying along it (within
  // parallel_tolerance_deg) or containing it (a short outline piece inside a door's depth), so the door stays open;
  // a wall ACROSS a door (a perpendicular wall meeting its end) is kept.
  const double sin_tol = std::sin(std::max(0.0, std::min(90.0, options_.parallel_tolerance_deg)) * kPi / 180.0);
  std::vector<const CarveBox*>& skip = sc.skip;
  sc.carve_ext.resize(boxes.size());
  for (std::size_t k = 0; k < boxes.size(); ++k)
    sc.carve_ext[k] = boxes[k].box;
  sc.carves.build(sc.carve_ext);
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
        sc.carves.query(eb, &hits);
        for (const uint32_t j : hits)
        {
          const CarveBox& c = boxes[j];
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
