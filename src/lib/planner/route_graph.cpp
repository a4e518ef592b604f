#include "osmag_llm/planner/route_graph.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace osmag
{
namespace nav
{

namespace
{
/// Area of the convex hull of the points (Andrew's monotone chain).
double hullArea(std::vector<Vec2> pts)
{
  std::sort(pts.begin(), pts.end(),
            [](const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  if (pts.size() < 3)
    return 0.0;
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  std::vector<Vec2> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i)
  {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0)
      --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i)
  {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0)
      --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k > 0 ? k - 1 : 0);
  return polygonArea(h);
}

std::string lower(const std::string& s)
{
  std::string o(s);
  for (char& c : o)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return o;
}
}  // namespace

bool onLevel(const std::vector<std::string>& levels, const std::string& level)
{
  for (const std::string& l : levels)
    if (sameLevel(l, level))
      return true;
  return false;
}

bool RouteArea::isLevelConnector() const
{
  if (levels.size() < 2)
    return false;
  const std::string u = lower(usage);
  return u == "stairs" || u == "stair" || u == "staircase" || u == "steps" || u == "elevator" || u == "lift";
}

std::string RouteArea::label() const
{
  return (name.empty() ? std::string("?") : name) + " (way " + id + ")";
}

void RouteGraph::transform(double tx, double ty, double yaw)
{
  const double c = std::cos(yaw), sn = std::sin(yaw);
  auto move = [&](Vec2& p) { p = Vec2(c * p.x - sn * p.y + tx, sn * p.x + c * p.y + ty); };
  for (RouteArea& a : areas)
    for (Vec2& p : a.polygon)
      move(p);
  for (RouteDoor& d : doors)
  {
    move(d.a);
    move(d.b);
  }
  for (SemanticTarget& t : targets)
  {
    move(t.position);
    t.yaw += yaw;
  }
  finalize();
}

void RouteGraph::finalize()
{
  doors_of_.assign(areas.size(), std::vector<int>());
  for (RouteArea& a : areas)
  {
    a.area_m2 = polygonArea(a.polygon);
    const double hull = hullArea(a.polygon);
    a.hull_fill = hull > 0.0 ? a.area_m2 / hull : 0.0;
    a.min_x = a.min_y = std::numeric_limits<double>::infinity();
    a.max_x = a.max_y = -std::numeric_limits<double>::infinity();
    for (const Vec2& p : a.polygon)
    {
      a.min_x = std::min(a.min_x, p.x);
      a.min_y = std::min(a.min_y, p.y);
      a.max_x = std::max(a.max_x, p.x);
      a.max_y = std::max(a.max_y, p.y);
    }
  }
  for (size_t d = 0; d < doors.size(); ++d)
  {
    const RouteDoor& door = doors[d];
    if (door.area_a < 0 || door.area_b < 0 || door.area_a == door.area_b)
      continue;
    if (static_cast<size_t>(door.area_a) >= areas.size() || static_cast<size_t>(door.area_b) >= areas.size())
      continue;
    doors_of_[static_cast<size_t>(door.area_a)].push_back(static_cast<int>(d));
    doors_of_[static_cast<size_t>(door.area_b)].push_back(static_cast<int>(d));
  }
}

std::vector<int> RouteGraph::doorsOf(int area, const std::string& level) const
{
  std::vector<int> out;
  for (int d : doorsOf(area))
    if (onLevel(doors[static_cast<size_t>(d)].levels, level))
      out.push_back(d);
  return out;
}

std::vector<int> RouteGraph::findAreas(const std::string& key, const std::string& level) const
{
  std::vector<int> out;
  for (size_t i = 0; i < areas.size(); ++i)
  {
    const RouteArea& a = areas[i];
    const bool named = a.id == key || (!a.sid.empty() && a.sid == key) || a.name == key;
    if (named && (level.empty() || onLevel(a.levels, level)))
      out.push_back(static_cast<int>(i));
  }
  return out;
}

int RouteGraph::areaAt(const Vec2& p, const std::string& level) const
{
  int best = -1;
  for (size_t i = 0; i < areas.size(); ++i)
  {
    const RouteArea& a = areas[i];
    if (!onLevel(a.levels, level) || p.x < a.min_x || p.x > a.max_x || p.y < a.min_y || p.y > a.max_y ||
        !pointInPolygon(p, a.polygon))
      continue;
    if (best < 0)
    {
      best = static_cast<int>(i);
      continue;
    }
    const RouteArea& b = areas[static_cast<size_t>(best)];
    if ((a.isStructure() ? 1 : 0) < (b.isStructure() ? 1 : 0) ||
        ((a.isStructure() == b.isStructure()) && a.area_m2 < b.area_m2))
      best = static_cast<int>(i);
  }
  return best;
}

const SemanticTarget* RouteGraph::findTarget(const std::string& sid) const
{
  for (const SemanticTarget& t : targets)
    if (t.sid == sid)
      return &t;
  return nullptr;
}

std::vector<std::string> RouteGraph::levels() const
{
  std::vector<std::string> out;
  for (const RouteArea& a : areas)
    for (const std::string& l : a.levels)
      if (!onLevel(out, l))
        out.push_back(l);
  return out;
}

void AreaLabels::build(const RouteGraph& graph, const std::string& level, const GridGeometry& geometry)
{
  geometry_ = geometry;
  level_ = level;
  labels_.assign(geometry.size(), -1);
  counts_.assign(graph.areas.size(), 0);
  // painter's order: structures before rooms, larger before smaller; later ones overwrite
  std::vector<int> order;
  for (size_t i = 0; i < graph.areas.size(); ++i)
    if (onLevel(graph.areas[i].levels, level) && graph.areas[i].polygon.size() >= 3)
      order.push_back(static_cast<int>(i));
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const RouteArea& A = graph.areas[static_cast<size_t>(a)];
    const RouteArea& B = graph.areas[static_cast<size_t>(b)];
    if (A.isStructure() != B.isStructure())
      return A.isStructure();
    return A.area_m2 > B.area_m2;
  });
  const double res = geometry.resolution;
  std::vector<double> xs;
  for (int ai : order)
  {
    const RouteArea& a = graph.areas[static_cast<size_t>(ai)];
    const int y0 = std::max(0, static_cast<int>(std::floor((a.min_y - geometry.origin_y) / res - 0.5)));
    const int y1 = std::min(geometry.height - 1, static_cast<int>(std::ceil((a.max_y - geometry.origin_y) / res)));
    const size_t n = a.polygon.size();
    for (int y = y0; y <= y1; ++y)
    {
      const double yc = geometry.origin_y + (y + 0.5) * res;
      xs.clear();
      for (size_t i = 0, j = n - 1; i < n; j = i++)
      {
        const Vec2& p = a.polygon[i];
        const Vec2& q = a.polygon[j];
        if ((p.y > yc) != (q.y > yc))
          xs.push_back((q.x - p.x) * (yc - p.y) / (q.y - p.y) + p.x);
      }
      std::sort(xs.begin(), xs.end());
      for (size_t k = 0; k + 1 < xs.size(); k += 2)
      {
        // cells whose centre x satisfies xs[k] < xc < xs[k+1] (as pointInPolygon: p.x < crossing)
        const int xa = std::max(0, static_cast<int>(std::floor((xs[k] - geometry.origin_x) / res - 0.5)) + 1);
        const int xb = std::min(geometry.width - 1,
                                static_cast<int>(std::ceil((xs[k + 1] - geometry.origin_x) / res - 0.5)) - 1);
        for (int x = xa; x <= xb; ++x)
          labels_[static_cast<size_t>(geometry.index(x, y))] = ai;
      }
    }
  }
  for (int32_t l : labels_)
    if (l >= 0)
      ++counts_[static_cast<size_t>(l)];
}

int32_t AreaLabels::labelNear(const Vec2& p, double radius) const
{
  const GridGeometry& g = geometry_;
  const Cell c = g.worldToCell(p);
  if (g.contains(c) && labels_[static_cast<size_t>(g.index(c))] >= 0)
    return labels_[static_cast<size_t>(g.index(c))];
  const int rc = static_cast<int>(std::ceil(radius / g.resolution)) + 1;
  double best = std::numeric_limits<double>::infinity();
  int32_t label = -1;
  for (int y = std::max(0, c.y - rc); y <= std::min(g.height - 1, c.y + rc); ++y)
    for (int x = std::max(0, c.x - rc); x <= std::min(g.width - 1, c.x + rc); ++x)
    {
      const int32_t l = labels_[static_cast<size_t>(g.index(x, y))];
      if (l < 0)
        continue;
      const double d = distance(g.cellCentre(Cell(x, y)), p);
      if (d <= radius && d < best)
      {
        best = d;
        label = l;
      }
    }
  return label;
}

}  // namespace nav
}  // namespace osmag
