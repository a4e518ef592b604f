// gtest of the lazy per-area door costs (DoorFields), the hierarchical planner's path quality bound and CostGrid's
// parameter validation, on the hand-made building of planner_test_world.h.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>
#include <random>
#include <stdexcept>

#include "osmag_llm/planner/hierarchical_planner.h"
#include "osmag_llm/planner/path_lengths.h"
#include "planner_test_world.h"

using namespace osmag::nav;

namespace
{
CostParams params()
{
  CostParams p;
  p.robot_radius = 0.3;
  p.inflation_margin = 0.2;
  return p;
}

Vec2 randomPointIn(const RouteArea& a, std::mt19937& rng)
{
  std::uniform_real_distribution<double> ux(a.min_x + 0.6, a.max_x - 0.6), uy(a.min_y + 0.6, a.max_y - 0.6);
  return Vec2(ux(rng), uy(rng));
}

/// Fine grid cost between the midpoints of doors d1 and d2 of area `a`, the search kept to `a` and the two areas
/// the doors open onto (and unlabelled door cells).
double fineDoorCost(const RouteGraph& G, const AreaLabels& L, const CostGrid& cost, int a, int d1, int d2)
{
  AStar astar(&cost);
  AreaFilter f;
  f.labels = &L.labels();
  f.allowed.assign(G.areas.size(), 0);
  f.allow_unlabelled = true;
  f.allowed[static_cast<size_t>(a)] = 1;
  f.allowed[static_cast<size_t>(G.doors[static_cast<size_t>(d1)].other(a))] = 1;
  f.allowed[static_cast<size_t>(G.doors[static_cast<size_t>(d2)].other(a))] = 1;
  const PlanResult r = astar.plan(G.doors[static_cast<size_t>(d1)].midpoint(),
                                  G.doors[static_cast<size_t>(d2)].midpoint(), PlanOptions(), &f);
  return r.ok() ? r.cost : std::numeric_limits<double>::infinity();
}
}  // namespace

/// The plain binary-heap Dijkstra over an area's coarse cells from door `slot` (the reference for DoorFields' buckets).
std::vector<float> heapField(const DoorFields::Area& ar, size_t slot, double cres)
{
  std::vector<float> d(ar.cells(), std::numeric_limits<float>::infinity());
  using QE = std::pair<double, int>;
  std::priority_queue<QE, std::vector<QE>, std::greater<QE>> pq;
  for (int s : ar.seeds[slot])
  {
    d[static_cast<size_t>(s)] = 0.0f;
    pq.push(QE(0.0, s));
  }
  const int ww = ar.window.width(), wh = ar.window.height();
  while (!pq.empty())
  {
    const QE t = pq.top();
    pq.pop();
    if (t.first > d[static_cast<size_t>(t.second)])
      continue;
    const int wi = ar.win[static_cast<size_t>(t.second)];
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
      {
        const int nx = wi % ww + dx, ny = wi / ww + dy;
        if ((!dx && !dy) || nx < 0 || ny < 0 || nx >= ww || ny >= wh)
          continue;
        const int nl = ar.local[static_cast<size_t>(ny * ww + nx)];
        if (nl < 0)
          continue;
        const float step = static_cast<float>(dx && dy ? cres * std::sqrt(2.0) : cres);
        const float nd = static_cast<float>(t.first) + step * ar.factor[static_cast<size_t>(nl)];
        if (nd < d[static_cast<size_t>(nl)])
        {
          d[static_cast<size_t>(nl)] = nd;
          pq.push(QE(nd, nl));
        }
      }
  }
  return d;
}

TEST(DoorFields, BucketDijkstraGivesTheHeapDijkstrasFields)
{
  // DoorFields runs Dial's buckets (every step costs at least a bucket's width): the same field as a binary heap,
  // on every area of the test building and of the wide-door floor (inflated walls: factors 1 .. 4)
  for (int world = 0; world < 2; ++world)
  {
    RouteGraph graph = world == 0 ? planner_test::buildingGraph() : planner_test::wideDoorGraph();
    NavGrid grid = world == 0 ? planner_test::buildingGrid(graph, "1") : planner_test::wideDoorGrid(graph);
    CostGrid cost(grid, params());
    const std::string level = world == 0 ? "1" : "0";
    AreaLabels labels;
    labels.build(graph, level, cost.geometry());
    DoorFields f;
    f.bind(&graph, level, &cost, &labels, 0.2);
    size_t compared = 0;
    for (size_t a = 0; a < graph.areas.size(); ++a)
    {
      const DoorFields::Area* ar = f.area(static_cast<int>(a));
      if (!ar || ar->cells() == 0)
        continue;
      for (size_t k = 0; k < ar->doors.size(); ++k)
      {
        const std::vector<float> ref = heapField(*ar, k, f.coarseResolution());
        for (size_t i = 0; i < ar->cells(); ++i)
        {
          const float got = ar->fields[k * ar->cells() + i];
          if (std::isinf(ref[i]))
            EXPECT_TRUE(std::isinf(got)) << world << " area " << a << " door " << k << " cell " << i;
          else
            EXPECT_NEAR(ref[i], got, 1e-4 * (1.0 + ref[i])) << world << " area " << a << " door " << k;
        }
        ++compared;
      }
    }
    EXPECT_GE(compared, world == 0 ? 20u : 8u);
  }
}

TEST(DoorFields, ComputedOnlyWhenAPlanNeedsThem)
{
  RouteGraph graph = planner_test::buildingGraph();
  NavGrid grid = planner_test::buildingGrid(graph, "1");
  CostGrid cost(grid, params());
  HierarchicalPlanner hp;
  hp.setLevel(&graph, "1", &cost);
  EXPECT_EQ(0u, hp.doorFields().computedAreas());  // set-up = labels only
  // N1 -> N2 through their shared door: the coarse search needs only a few areas, not every one of the level
  const HierarchicalResult h = hp.plan(Vec2(2.5, 8.0), Vec2(7.5, 8.0));
  ASSERT_TRUE(h.plan.ok()) << h.plan.message;
  EXPECT_GT(h.areas_computed, 0u);
  size_t on_level = 0;
  for (const RouteArea& a : graph.areas)
    on_level += onLevel(a.levels, "1");
  EXPECT_LT(hp.doorFields().computedAreas(), on_level);
  // warm: nothing more to compute for the same plan
  const HierarchicalResult again = hp.plan(Vec2(2.5, 8.0), Vec2(7.5, 8.0));
  EXPECT_EQ(0u, again.areas_computed);
  EXPECT_DOUBLE_EQ(h.plan.cost, again.plan.cost);
  // a changed window drops exactly the areas that touch it (N1 at x 0..5, y 6..10)
  const GridGeometry& g = cost.geometry();
  const Cell c = g.worldToCell(Vec2(2.5, 8.0));
  ASSERT_NE(nullptr, hp.doorFields().cached(1));
  EXPECT_GE(hp.invalidate(CellWindow(c.x, c.y, c.x, c.y)), 1u);
  EXPECT_EQ(nullptr, hp.doorFields().cached(1));
  const HierarchicalResult after = hp.plan(Vec2(2.5, 8.0), Vec2(7.5, 8.0));
  EXPECT_GE(after.areas_computed, 1u);
  EXPECT_DOUBLE_EQ(h.plan.cost, after.plan.cost);
}

TEST(DoorFields, DoorCostsAreCloseToTheFineGridCost)
{
  RouteGraph graph = planner_test::buildingGraph();
  NavGrid grid = planner_test::buildingGrid(graph, "1");
  CostGrid cost(grid, params());
  HierarchicalPlanner hp;
  hp.setLevel(&graph, "1", &cost);
  const std::vector<int> ds = graph.doorsOf(0, "1");  // the corridor's doors
  ASSERT_GE(ds.size(), 5u);
  int checked = 0;
  for (size_t i = 0; i < ds.size(); ++i)
    for (size_t j = i + 1; j < ds.size(); ++j)
    {
      const double coarse = hp.doorCost(0, ds[i], ds[j]);
      const double fine = fineDoorCost(graph, hp.labels(), cost, 0, ds[i], ds[j]);
      if (!std::isfinite(fine))
        continue;
      ASSERT_TRUE(std::isfinite(coarse)) << ds[i] << " " << ds[j];
      // the coarse cost may cut a door's width (any point of the segment) but stays near the fine cost
      EXPECT_LE(coarse, fine * 1.02 + 0.1) << "doors " << ds[i] << " " << ds[j];
      EXPECT_GE(coarse, 0.85 * fine - 1.0) << "doors " << ds[i] << " " << ds[j];
      ++checked;
    }
  EXPECT_GE(checked, 10);
  // a door the area does not have is infinitely far
  EXPECT_FALSE(std::isfinite(hp.doorCost(1, ds[0], ds[1]) + hp.doorCost(5, ds[0], ds[1])));
}

TEST(HierarchicalPlanner, WorstCostRatioToFullAStarAtMost103)
{
  RouteGraph graph = planner_test::buildingGraph();
  NavGrid grid = planner_test::buildingGrid(graph, "1");
  CostGrid cost(grid, params());
  HierarchicalPlanner hp;
  hp.setLevel(&graph, "1", &cost);
  std::mt19937 rng(5);
  const std::vector<int> rooms = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  std::uniform_int_distribution<size_t> pick(0, rooms.size() - 1);
  HierarchicalOptions full;
  full.enabled = false;
  double worst = 0.0;
  for (int k = 0; k < 100; ++k)
  {
    const Vec2 s = randomPointIn(graph.areas[static_cast<size_t>(rooms[pick(rng)])], rng);
    const Vec2 e = randomPointIn(graph.areas[static_cast<size_t>(rooms[pick(rng)])], rng);
    const HierarchicalResult h = hp.plan(s, e);
    const HierarchicalResult f = hp.plan(s, e, PlanOptions(), full);
    ASSERT_TRUE(f.plan.ok()) << f.plan.message;
    ASSERT_TRUE(h.plan.ok()) << h.plan.message;
    worst = std::max(worst, h.plan.cost / f.plan.cost);
  }
  EXPECT_LE(worst, 1.03);
  RecordProperty("worst_cost_ratio", std::to_string(worst));
}

TEST(HierarchicalPlanner, ChainedHeuristicDoesNotFloodRoomsBehindWideDoors)
{
  // Large rooms behind 12 m doors at opposite ends: a door's field plus the door's cost-to-go misses by up to the
  // door's width per door, and the search floods the rooms (the template maps: 1 M cells for a 4,000-cell path).
  // Chained through the doors' cells the estimate is about exact: the search expands little more than the path.
  RouteGraph graph = planner_test::wideDoorGraph();
  NavGrid grid = planner_test::wideDoorGrid(graph);
  CostGrid cost(grid, params());
  HierarchicalPlanner hp;
  hp.setLevel(&graph, "0", &cost);
  HierarchicalOptions chained, unchained, full;
  unchained.chain_fields = false;
  full.enabled = false;
  const std::vector<std::pair<Vec2, Vec2>> pairs = {{Vec2(2, 2), Vec2(148, 28)}, {Vec2(2, 28), Vec2(148, 2)},
                                                    {Vec2(15, 5), Vec2(135, 25)}, {Vec2(28, 3), Vec2(122, 27)},
                                                    {Vec2(148, 15), Vec2(2, 15)}};
  size_t exp_c = 0, exp_u = 0, path = 0;
  for (const std::pair<Vec2, Vec2>& p : pairs)
  {
    const HierarchicalResult c = hp.plan(p.first, p.second, PlanOptions(), chained);
    const HierarchicalResult u = hp.plan(p.first, p.second, PlanOptions(), unchained);
    const HierarchicalResult f = hp.plan(p.first, p.second, PlanOptions(), full);
    ASSERT_TRUE(c.plan.ok() && u.plan.ok() && f.plan.ok()) << c.plan.message << u.plan.message << f.plan.message;
    EXPECT_EQ("route", c.mode);
    EXPECT_LE(c.plan.cost, 1.03 * f.plan.cost) << p.first.x << "," << p.first.y;
    EXPECT_LE(u.plan.cost, 1.03 * f.plan.cost);
    exp_c += c.expanded_total;
    exp_u += u.expanded_total;
    path += c.plan.cells.size();
  }
  EXPECT_LE(exp_c, 3 * path);   // about the path's cells (measured: 18.5 k for 13.5 k path cells)
  EXPECT_GE(exp_u, 10 * exp_c);  // the unchained estimate floods a room or more (measured: 537 k)
  RecordProperty("expanded_chained", std::to_string(exp_c));
  RecordProperty("expanded_unchained", std::to_string(exp_u));
  RecordProperty("path_cells", std::to_string(path));
}

TEST(HierarchicalPlanner, ChainedHeuristicFollowsAUShapedRoomByDijkstra)
{
  // Room A (x 0..30, y 0..30) opens by a 12 m door (y 17..29) onto a U-shaped room B: a base x 30..90, y 0..12 and
  // two arms up to y 30, x 30..45 (the door's) and x 75..90. From the top of the east arm the way to the door runs
  // south, west, then north again: the octile distance to the door cuts straight across the U's gap (no octile
  // path is monotone here), so B (70 % of its hull) is chained by a Dijkstra over its cells.
  RouteGraph g;
  g.areas.push_back(planner_test::rect("A", 0, 0, 30, 30, {"0"}));
  RouteArea b = planner_test::rect("B", 30, 0, 90, 30, {"0"});
  b.polygon = {Vec2(30, 0),  Vec2(90, 0),  Vec2(90, 30), Vec2(75, 30),
               Vec2(75, 12), Vec2(45, 12), Vec2(45, 30), Vec2(30, 30)};
  g.areas.push_back(b);
  planner_test::addDoor(g, 0, 1, Vec2(30, 17), Vec2(30, 29), "0");
  g.finalize();
  EXPECT_NEAR(1.0, g.areas[0].hull_fill, 1e-9);
  EXPECT_NEAR(0.7, g.areas[1].hull_fill, 1e-9);
  NavGrid grid(static_cast<int>(92.0 / 0.05), static_cast<int>(32.0 / 0.05), 0.05, -1.0, -1.0, kUnknownCell);
  grid.fillBox(0, 0, 30, 30, kFreeCell);
  grid.fillBox(30, 0, 90, 12, kFreeCell);
  grid.fillBox(30, 12, 45, 30, kFreeCell);
  grid.fillBox(75, 12, 90, 30, kFreeCell);
  planner_test::drawWalls(grid, g, "0");  // every edge of both outlines a 0.1 m wall, the door carved
  CostGrid cost(grid, params());
  HierarchicalPlanner hp;
  hp.setLevel(&g, "0", &cost);
  HierarchicalOptions dijkstra, octile, full;
  octile.chain_dijkstra_cells = 0;
  full.enabled = false;
  size_t exp_d = 0, exp_o = 0, path = 0;
  for (const std::pair<Vec2, Vec2>& p :
       std::vector<std::pair<Vec2, Vec2>>{{Vec2(88, 28), Vec2(2, 2)}, {Vec2(80, 25), Vec2(10, 25)}})
  {
    const HierarchicalResult d = hp.plan(p.first, p.second, PlanOptions(), dijkstra);
    const HierarchicalResult o = hp.plan(p.first, p.second, PlanOptions(), octile);
    const HierarchicalResult f = hp.plan(p.first, p.second, PlanOptions(), full);
    ASSERT_TRUE(d.plan.ok() && o.plan.ok() && f.plan.ok());
    EXPECT_LE(d.plan.cost, 1.03 * f.plan.cost);
    EXPECT_LE(o.plan.cost, 1.03 * f.plan.cost);
    exp_d += d.expanded_total;
    exp_o += o.expanded_total;
    path += d.plan.cells.size();
  }
  EXPECT_LE(exp_d, 3 * path);
  EXPECT_GE(exp_o, 3 * exp_d);
  RecordProperty("expanded_dijkstra", std::to_string(exp_d));
  RecordProperty("expanded_octile", std::to_string(exp_o));
}

TEST(PathLengths, OneStartManyGoalsMinusOneWhenUnreachable)
{
  RouteGraph graph = planner_test::buildingGraph();
  NavGrid grid = planner_test::buildingGrid(graph, "1");
  CostGrid cost(grid, params());
  HierarchicalPlanner hp;
  hp.setLevel(&graph, "1", &cost);
  const Vec2 start(2.5, 8.0);  // N1
  const std::vector<Vec2> goals = {Vec2(17.5, 2.0), Vec2(7.5, 8.0), Vec2(-5.0, -5.0), Vec2(12.5, 2.0)};
  const std::vector<bool> skip = {false, false, false, true};
  const PathLengths r = pathLengths(hp, start, goals, PlanOptions(), HierarchicalOptions(), &skip, "skipped");
  ASSERT_EQ(4u, r.lengths.size());
  for (size_t i = 0; i < 2; ++i)
  {
    const HierarchicalResult h = hp.plan(start, goals[i]);
    ASSERT_TRUE(h.plan.ok());
    EXPECT_NEAR(h.plan.grid_length, r.lengths[i], 1e-6) << i;  // the dense path's length
    EXPECT_GT(r.lengths[i], distance(start, goals[i]));
    EXPECT_EQ("", r.notes[i]);
  }
  EXPECT_EQ(-1.0, r.lengths[2]);
  EXPECT_NE(std::string::npos, r.notes[2].find("goal")) << r.notes[2];
  EXPECT_EQ(-1.0, r.lengths[3]);
  EXPECT_EQ("skipped", r.notes[3]);
}

TEST(CostGrid, RejectsUnusableRadiusAndMarginWithAClearError)
{
  NavGrid grid(40, 40, 0.05);
  auto message = [&](double radius, double margin) {
    CostParams p;
    p.robot_radius = radius;
    p.inflation_margin = margin;
    try
    {
      CostGrid c(grid, p);
    }
    catch (const std::invalid_argument& e)
    {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(std::string::npos, message(1e9, 0.25).find("robot_radius 1e+09"));
  EXPECT_NE(std::string::npos, message(-0.1, 0.25).find("robot_radius -0.1"));
  EXPECT_NE(std::string::npos, message(std::nan(""), 0.25).find("robot_radius"));
  EXPECT_NE(std::string::npos, message(0.3, std::numeric_limits<double>::infinity()).find("inflation_margin"));
  EXPECT_NE(std::string::npos, message(0.3, -1).find("inflation_margin -1"));
  EXPECT_EQ("", message(0.3, 0.25));
  EXPECT_EQ("", message(0.0, 0.0));
  // setParams checks the same
  CostGrid ok(grid, CostParams());
  CostParams bad;
  bad.robot_radius = 1e9;
  EXPECT_THROW(ok.setParams(bad), std::invalid_argument);
  EXPECT_DOUBLE_EQ(0.30, ok.params().robot_radius);  // unchanged
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
