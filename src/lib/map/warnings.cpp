#include "warnings.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>

namespace osmag
{
namespace detail
{
namespace
{
constexpr double kMinAreaM2 = 1e-3;
constexpr double kCrossTol = 1e-6;  // m

double side(const Point& a, const Point& b, const Point& c)
{
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double n = std::sqrt(dx * dx + dy * dy);
  if (n == 0.0)
    return 0.0;
  return (dx * (c.y - a.y) - dy * (c.x - a.x)) / n;
}

bool opposite(double d1, double d2)
{
  return (d1 > kCrossTol && d2 < -kCrossTol) || (d1 < -kCrossTol && d2 > kCrossTol);
}

bool cross(const Point& p1, const Point& p2, const Point& q1, const Point& q2)
{
  return opposite(side(p1, p2, q1), side(p1, p2, q2)) && opposite(side(q1, q2, p1), side(q1, q2, p2));
}

int findRoot(std::vector<int>& parent, int x)
{
  int root = x;
  while (parent[static_cast<size_t>(root)] != root)
    root = parent[static_cast<size_t>(root)];
  while (parent[static_cast<size_t>(x)] != root)
  {
    const int next = parent[static_cast<size_t>(x)];
    parent[static_cast<size_t>(x)] = root;
    x = next;
  }
  return root;
}

bool onLevel(const Area& a, const std::string& lv)
{
  return std::find(a.levels.begin(), a.levels.end(), lv) != a.levels.end();
}

// Union-find of the areas on one level (indices are file order; -1 = not on the level).
struct LevelGroups
{
  std::vector<int> parent;
  std::vector<int> size;  // by root
  int members = 0;
  int main = -1;          // the largest group's root; ties: the group holding the area first in file order
};

LevelGroups groups(const std::vector<Area>& areas, const std::vector<Passage>& passages, const std::string& lv)
{
  LevelGroups g;
  const int n = static_cast<int>(areas.size());
  g.parent.assign(areas.size(), -1);
  g.size.assign(areas.size(), 0);
  for (int i = 0; i < n; ++i)
    if (onLevel(areas[static_cast<size_t>(i)], lv))
    {
      g.parent[static_cast<size_t>(i)] = i;
      ++g.members;
    }
  for (const Passage& p : passages)
  {
    if (p.from < 0 || p.to < 0 || p.from == p.to || g.parent[static_cast<size_t>(p.from)] < 0 ||
        g.parent[static_cast<size_t>(p.to)] < 0)
      continue;
    const int ra = findRoot(g.parent, p.from), rb = findRoot(g.parent, p.to);
    if (ra != rb)
      g.parent[static_cast<size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  for (int i = 0; i < n; ++i)
    if (g.parent[static_cast<size_t>(i)] >= 0)
      ++g.size[static_cast<size_t>(findRoot(g.parent, i))];
  for (int i = 0; i < n; ++i)  // roots are the smallest index of their group: first max in index order wins ties
    if (g.size[static_cast<size_t>(i)] > 0 && (g.main < 0 || g.size[static_cast<size_t>(i)] >
                                                                 g.size[static_cast<size_t>(g.main)]))
      g.main = i;
  return g;
}
}  // namespace

bool selfIntersects(const Polygon& poly)
{
  const size_t n = poly.size();
  if (n < 4)
    return false;
  std::vector<std::tuple<double, double, size_t>> edges;
  edges.reserve(n);
  for (size_t i = 0; i < n; ++i)
  {
    const Point& a = poly[i];
    const Point& b = poly[(i + 1) % n];
    edges.emplace_back(std::min(a.x, b.x), std::max(a.x, b.x), i);
  }
  std::sort(edges.begin(), edges.end());
  for (size_t k = 0; k < n; ++k)
  {
    const double x1 = std::get<1>(edges[k]);
    const size_t i = std::get<2>(edges[k]);
    for (size_t m = k + 1; m < n; ++m)
    {
      if (std::get<0>(edges[m]) > x1)
        break;
      const size_t j = std::get<2>(edges[m]);
      const size_t d = i > j ? i - j : j - i;
      if (d == 1 || d == n - 1)
        continue;
      if (cross(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n]))
        return true;
    }
  }
  return false;
}

std::vector<MapWarning> geometryWarnings(const std::vector<Area>& areas, const std::vector<Passage>& passages)
{
  std::vector<MapWarning> out;
  for (const Area& a : areas)
  {
    if (a.area_m2 < kMinAreaM2)
      out.push_back(MapWarning{ warn::kZeroArea, "polygon encloses (nearly) no area (under 0.001 m2)", a.label(),
                                a.line });
    if (selfIntersects(a.polygon))
      out.push_back(MapWarning{ warn::kSelfIntersecting, "polygon edges cross (self-intersecting ring)", a.label(),
                                a.line });
  }
  std::map<std::string, LevelGroups> cache;
  for (size_t i = 0; i < areas.size(); ++i)
  {
    const Area& a = areas[i];
    if (a.isStructure())
      continue;
    for (const std::string& lv : a.levels)
    {
      auto it = cache.find(lv);
      if (it == cache.end())
        it = cache.emplace(lv, groups(areas, passages, lv)).first;
      LevelGroups& g = it->second;
      if (g.members < 2)
        continue;
      const int r = findRoot(g.parent, static_cast<int>(i));
      if (r != g.main)
        out.push_back(MapWarning{ warn::kRoomDisconnected,
                                  "no passage connects it to the rest of level " + lv + " (its group: " +
                                      std::to_string(g.size[static_cast<size_t>(r)]) + " of the level's " +
                                      std::to_string(g.members) + " areas)",
                                  a.label(), a.line });
    }
  }
  return out;
}

}  // namespace detail
}  // namespace osmag
