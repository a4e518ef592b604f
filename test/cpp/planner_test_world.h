// A small hand-made two-level building for the planner tests: a RouteGraph and, per level, a grid drawn the way the
// rasterizer draws one (areas free, outlines as 0.1 m walls, doors carved through the walls, outside unknown).
//
// wideDoorGraph / wideDoorGrid: five large open rooms behind wide doors (see there); drawWalls draws any outline.
//
// Level "1" and "2", each: a corridor x 0..20, y 4..6; rooms N1..N4 above it (y 6..10, 5 m wide each) and S1..S4
// below (y 0..4); every room has a 1 m door onto the corridor at its centre; N1-N2 and N2-N3 have doors between
// them. A stairs area x 20..23, y 0..10 (levels 1;2, usage stairs) opens onto each corridor at x 20, y 4.5..5.5.
#ifndef OSMAG_LLM_TEST_PLANNER_TEST_WORLD_H
#define OSMAG_LLM_TEST_PLANNER_TEST_WORLD_H

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "osmag_llm/planner/nav_grid.h"
#include "osmag_llm/planner/route_graph.h"

namespace planner_test
{
using osmag::nav::NavGrid;
using osmag::nav::RouteArea;
using osmag::nav::RouteDoor;
using osmag::nav::RouteGraph;
using osmag::nav::Vec2;

inline RouteArea rect(const std::string& name, double x0, double y0, double x1, double y1,
                      const std::vector<std::string>& levels, const std::string& usage = "")
{
  RouteArea a;
  a.id = "w_" + name;
  a.name = name;
  a.area_type = "room";
  a.usage = usage;
  a.levels = levels;
  a.polygon = {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
  return a;
}

inline int addDoor(RouteGraph& g, int a, int b, Vec2 p, Vec2 q, const std::string& level)
{
  RouteDoor d;
  d.id = "d" + std::to_string(g.doors.size());
  d.name = g.areas[static_cast<size_t>(a)].name + "-" + g.areas[static_cast<size_t>(b)].name + "@" + level;
  d.area_a = a;
  d.area_b = b;
  d.a = p;
  d.b = q;
  d.levels = {level};
  g.doors.push_back(d);
  return static_cast<int>(g.doors.size()) - 1;
}

/// Area indices: per level L (0, 1): corridor 9L, N1..N4 9L+1..9L+4, S1..S4 9L+5..9L+8; stairs 18.
inline RouteGraph buildingGraph()
{
  RouteGraph g;
  for (int L = 0; L < 2; ++L)
  {
    const std::string lv = L == 0 ? "1" : "2";
    const std::string p = L == 0 ? "" : "2";
    g.areas.push_back(rect(p + "corridor", 0, 4, 20, 6, {lv}, "corridor"));
    for (int i = 0; i < 4; ++i)
      g.areas.push_back(rect(p + "N" + std::to_string(i + 1), 5.0 * i, 6, 5.0 * (i + 1), 10, {lv}));
    for (int i = 0; i < 4; ++i)
      g.areas.push_back(rect(p + "S" + std::to_string(i + 1), 5.0 * i, 0, 5.0 * (i + 1), 4, {lv}));
  }
  g.areas.push_back(rect("stairs", 20, 0, 23, 10, {"1", "2"}, "stairs"));
  for (int L = 0; L < 2; ++L)
  {
    const std::string lv = L == 0 ? "1" : "2";
    const int c = 9 * L;
    for (int i = 0; i < 4; ++i)
    {
      const double xm = 5.0 * i + 2.5;
      addDoor(g, c + 1 + i, c, Vec2(xm - 0.5, 6), Vec2(xm + 0.5, 6), lv);
      addDoor(g, c + 5 + i, c, Vec2(xm - 0.5, 4), Vec2(xm + 0.5, 4), lv);
    }
    addDoor(g, c + 1, c + 2, Vec2(5, 8), Vec2(5, 9), lv);
    addDoor(g, c + 2, c + 3, Vec2(10, 8), Vec2(10, 9), lv);
    addDoor(g, c, 18, Vec2(20, 4.5), Vec2(20, 5.5), lv);
  }
  g.finalize();
  return g;
}

/// Draws the rasterizer's way on `grid`: every outline edge of the areas on `level` a 0.1 m wall, then each door
/// of the level carved across its wall (any outline, not only rectangles; the areas' insides are the caller's).
inline void drawWalls(NavGrid& grid, const RouteGraph& g, const std::string& level)
{
  const double t = 0.05;  // half wall thickness
  for (const RouteArea& a : g.areas)
  {
    if (!osmag::nav::onLevel(a.levels, level))
      continue;
    for (size_t i = 0; i < a.polygon.size(); ++i)
    {
      const Vec2& p = a.polygon[i];
      const Vec2& q = a.polygon[(i + 1) % a.polygon.size()];
      grid.fillBox(std::min(p.x, q.x) - t, std::min(p.y, q.y) - t, std::max(p.x, q.x) + t, std::max(p.y, q.y) + t,
                   osmag::nav::kOccupiedCell);
    }
  }
  for (const RouteDoor& d : g.doors)
  {
    if (!osmag::nav::onLevel(d.levels, level))
      continue;
    const bool horizontal = std::abs(d.a.y - d.b.y) < 1e-9;
    const double ex = horizontal ? 0.0 : 0.12, ey = horizontal ? 0.12 : 0.0;  // carve across the wall only
    grid.fillBox(std::min(d.a.x, d.b.x) - ex, std::min(d.a.y, d.b.y) - ey, std::max(d.a.x, d.b.x) + ex,
                 std::max(d.a.y, d.b.y) + ey, osmag::nav::kFreeCell);
  }
}

/// A grid of `width` x `height` m from (-1, -1): unknown outside, the (rectangular) areas of `level` free, walls and
/// doors by drawWalls.
inline NavGrid rectangleGrid(const RouteGraph& g, const std::string& level, double width, double height, double res)
{
  NavGrid grid(static_cast<int>(width / res), static_cast<int>(height / res), res, -1.0, -1.0,
               osmag::nav::kUnknownCell);
  for (const RouteArea& a : g.areas)
    if (osmag::nav::onLevel(a.levels, level))
      grid.fillBox(a.polygon[0].x, a.polygon[0].y, a.polygon[2].x, a.polygon[2].y, osmag::nav::kFreeCell);
  drawWalls(grid, g, level);
  return grid;
}

/// The grid of one level: unknown outside, areas free, 0.1 m walls on every outline, doors carved.
inline NavGrid buildingGrid(const RouteGraph& g, const std::string& level, double res = 0.05)
{
  return rectangleGrid(g, level, 25.0, 12.0, res);
}

/// A floor of five 30 x 30 m open rooms in a row (room k: x 30k..30(k+1), y 0..30), each joined to the next by a
/// 12 m door, alternately at the north end (y 17..29) and the south end (y 1..13) of their wall: the template maps'
/// case of large rooms behind wide doors. Level "0"; the grid drawn as buildingGrid draws one.
inline RouteGraph wideDoorGraph()
{
  RouteGraph g;
  for (int k = 0; k < 5; ++k)
    g.areas.push_back(rect(std::string(1, static_cast<char>('A' + k)), 30.0 * k, 0, 30.0 * (k + 1), 30, {"0"}));
  for (int k = 0; k < 4; ++k)
  {
    const double x = 30.0 * (k + 1);
    if (k % 2 == 0)
      addDoor(g, k, k + 1, Vec2(x, 17), Vec2(x, 29), "0");
    else
      addDoor(g, k, k + 1, Vec2(x, 1), Vec2(x, 13), "0");
  }
  g.finalize();
  return g;
}

inline NavGrid wideDoorGrid(const RouteGraph& g, double res = 0.05)
{
  return rectangleGrid(g, "0", 152.0, 32.0, res);
}
}  // namespace planner_test

#endif  // OSMAG_LLM_TEST_PLANNER_TEST_WORLD_H
