// Helpers of the rasterizer tests: hand-made inputs (rooms, boxes, passages), connected components of free cells,
// reference rules evaluated cell by cell.
#ifndef OSMAG_LLM_TEST_RENDER_TEST_UTILS_H
#define OSMAG_LLM_TEST_RENDER_TEST_UTILS_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "osmag_llm/rasterizer.h"

namespace osmag
{
namespace test
{

/// Labels of the 8-connected (or 4-connected) components of free cells; -1 for cells that are not free.
inline std::vector<int> freeComponents(const Grid& g, bool eight = true)
{
  const int w = g.spec.width, h = g.spec.height;
  std::vector<int> label(g.data.size(), -1);
  int next = 0;
  std::deque<int> q;
  for (int start = 0; start < w * h; ++start)
  {
    if (g.data[start] != kCellFree || label[start] >= 0)
      continue;
    label[start] = next;
    q.push_back(start);
    while (!q.empty())
    {
      const int c = q.front();
      q.pop_front();
      const int ci = c % w, cj = c / w;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
        {
          if ((di == 0 && dj == 0) || (!eight && di != 0 && dj != 0))
            continue;
          const int ni = ci + di, nj = cj + dj;
          if (ni < 0 || nj < 0 || ni >= w || nj >= h)
            continue;
          const int n = nj * w + ni;
          if (g.data[n] == kCellFree && label[n] < 0)
          {
            label[n] = next;
            q.push_back(n);
          }
        }
    }
    ++next;
  }
  return label;
}

inline int labelAt(const Grid& g, const std::vector<int>& labels, double x, double y)
{
  int i, j;
  if (!g.spec.worldToCell(x, y, &i, &j))
    return -2;
  return labels[static_cast<std::size_t>(j) * g.spec.width + i];
}

inline RenderArea area(const std::string& id, const Polygon& poly, RenderAreaKind kind = RenderAreaKind::Room)
{
  RenderArea a;
  a.id = id;
  a.name = id;
  a.kind = kind;
  a.polygon = poly;
  return a;
}

inline Polygon box(double x0, double y0, double x1, double y1)
{
  return Polygon{Point(x0, y0), Point(x1, y0), Point(x1, y1), Point(x0, y1)};
}

inline RenderPassage passage(const std::string& id, Point a, Point b, bool closed = false)
{
  RenderPassage p;
  p.id = id;
  p.name = "name_" + id;
  p.a = a;
  p.b = b;
  p.closed = closed;
  return p;
}

/// Rooms A = [0,4]x[0,3] and B = [4,8]x[0,3] sharing the wall x = 4.
inline RenderInput twoRooms()
{
  RenderInput in;
  in.level = "1";
  in.areas.push_back(area("A", box(0, 0, 4, 3)));
  in.areas.push_back(area("B", box(4, 0, 8, 3)));
  return in;
}

/// Parallelograms A and B sharing the slanted edge (4, 0) -> (4 + d, 3) (d = 0: twoRooms' boxes).
inline RenderInput slantedPair(double d)
{
  RenderInput in;
  in.areas.push_back(area("A", Polygon{Point(0, 0), Point(4, 0), Point(4 + d, 3), Point(d, 3)}));
  in.areas.push_back(area("B", Polygon{Point(4, 0), Point(8, 0), Point(8 + d, 3), Point(4 + d, 3)}));
  return in;
}

inline GridSpec specFor(const RenderInput& in, double r = 0.05, double pad = 0.5)
{
  return GridSpec::fit(in.extent(), r, pad);
}

inline bool connected(const Grid& g, Point p, Point q, bool eight = true)
{
  const std::vector<int> l = freeComponents(g, eight);
  const int a = labelAt(g, l, p.x, p.y), b = labelAt(g, l, q.x, q.y);
  return a >= 0 && a == b;
}

inline int8_t cellAt(const Grid& g, double x, double y)
{
  int i, j;
  EXPECT_TRUE(g.spec.worldToCell(x, y, &i, &j)) << x << " " << y;
  return g.at(i, j);
}

inline bool refInPolygon(const Point& p, const Polygon& poly)
{
  bool inside = false;
  const std::size_t n = poly.size();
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

inline double refSegDist(const Point& p, const Point& a, const Point& b)
{
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double L2 = dx * dx + dy * dy;
  const double t = L2 <= 0.0 ? 0.0 : std::max(0.0, std::min(1.0, ((p.x - a.x) * dx + (p.y - a.y) * dy) / L2));
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

/// Does segment a-b meet the closed axis-aligned square [x0, x1] x [y0, y1]?  (Liang-Barsky clip)
inline bool refSegTouchesBox(const Point& a, const Point& b, double x0, double y0, double x1, double y1)
{
  double t0 = 0.0, t1 = 1.0;
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - x0, x1 - a.x, a.y - y0, y1 - a.y};
  for (int k = 0; k < 4; ++k)
  {
    if (p[k] == 0.0)
    {
      if (q[k] < 0.0)
        return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0.0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1)
      return false;
  }
  return true;
}

}  // namespace test
}  // namespace osmag

#endif  // OSMAG_LLM_TEST_RENDER_TEST_UTILS_H
