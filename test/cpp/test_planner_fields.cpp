// gtest of the lazy per-area door costs (DoorFields), the hierarchical planner's path quality bound and CostGrid's
// parameter validation, on the hand-made building of planner_test_world.h.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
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
