// The grid and the input of osmag::Rasterizer (include/osmag_llm/rasterizer.h): option names, extents, the input's
// transform and closed-passage selection, GridSpec (cell <-> world, fitting a grid to an extent) and cell counts.
// The pass itself is in rasterizer.cpp, its cell-selection primitives in raster_primitives.cpp.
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

}  // namespace osmag
