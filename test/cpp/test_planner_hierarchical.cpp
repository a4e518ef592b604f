// gtest of the hierarchical and multi-level planners on the hand-made building of planner_test_world.h; the same
// checks on the shared maps and the demo map live in test_planner_maps.cpp (they need the map model + rasterizer).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "osmag_llm/planner/hierarchical_planner.h"
#include "osmag_llm/planner/multi_level_planner.h"
#include "planner_test_world.h"

using namespace osmag::nav;

namespace
{
struct World
{
  RouteGraph graph = planner_test::buildingGraph();
  NavGrid grid1 = planner_test::buildingGrid(graph, "1");
  NavGrid grid2 = planner_test::buildingGrid(graph, "2");
  CostGrid cost1, cost2;
  HierarchicalPlanner hp1, hp2;
  World()
  {
    CostParams p;
    p.robot_radius = 0.3;
    p.inflation_margin = 0.2;
    cost1.reset(grid1, p);
    cost2.reset(grid2, p);
    hp1.setLevel(&graph, "1", &cost1);
    hp2.setLevel(&graph, "2", &cost2);
  }
  HierarchicalPlanner* planner(const std::string& level)
  {
    return level == "1" ? &hp1 : (level == "2" ? &hp2 : nullptr);
  }
};

Vec2 randomPointIn(const RouteArea& a, std::mt19937& rng)
{
  std::uniform_real_distribution<double> ux(a.min_x + 0.6, a.max_x - 0.6), uy(a.min_y + 0.6, a.max_y - 0.6);
  return Vec2(ux(rng), uy(rng));
}
}  // namespace

TEST(AreaLabels, LabelsCellsByContainingArea)
{
  World w;
  const AreaLabels& L = w.hp1.labels();
  const GridGeometry& g = w.grid1.geometry;
  EXPECT_EQ(0, L.at(g.index(g.worldToCell(Vec2(10, 5)))));     // corridor
  EXPECT_EQ(3, L.at(g.index(g.worldToCell(Vec2(12, 8)))));     // N3
  EXPECT_EQ(18, L.at(g.index(g.worldToCell(Vec2(21, 1)))));    // stairs
  EXPECT_EQ(-1, L.at(g.index(g.worldToCell(Vec2(-0.5, 5)))));  // outside
  // every area on the level has about its m2 worth of cells
  for (size_t a = 0; a < w.graph.areas.size(); ++a)
  {
    const double want = onLevel(w.graph.areas[a].levels, "1") ? w.graph.areas[a].area_m2 : 0.0;
    EXPECT_NEAR(want, L.cellCounts()[a] * g.resolution * g.resolution, 0.05 * want + 1e-9) << a;
  }
}

TEST(HierarchicalPlanner, CoarseRouteFollowsDoors)
{
  World w;
  const CoarseRoute r = w.hp1.coarseRoute(Vec2(2, 8), 1, Vec2(17, 2), 8);  // N1 -> S4
  ASSERT_TRUE(r.ok);
  ASSERT_GE(r.areas.size(), 3u);
  EXPECT_EQ(1, r.areas.front());
  EXPECT_EQ(8, r.areas.back());
  ASSERT_EQ(r.areas.size() - 1, r.doors.size());
  for (size_t i = 0; i < r.doors.size(); ++i)  // each door joins the two areas it sits between
    EXPECT_EQ(r.areas[i + 1], w.graph.doors[static_cast<size_t>(r.doors[i])].other(r.areas[i]));
  EXPECT_GE(r.length, distance(Vec2(2, 8), Vec2(17, 2)));
  // the grid door metric is never below the straight line
  EXPECT_GE(w.hp1.doorCost(0, 0, 7), distance(w.graph.doors[0].midpoint(), w.graph.doors[7].midpoint()));
  EXPECT_TRUE(std::isfinite(w.hp1.doorCost(0, 0, 7)));
  const CoarseRoute r2 = w.hp1.coarseRoute(Vec2(4, 9), 1, Vec2(6, 9), 2);  // N1 -> N2: the door between them
  ASSERT_TRUE(r2.ok);
  EXPECT_EQ(2u, r2.areas.size());
}

TEST(HierarchicalPlanner, NearlyOptimalAndFasterThanFullAStar)
{
  World w;
  std::mt19937 rng(11);
  std::vector<int> rooms = {1, 2, 3, 4, 5, 6, 7, 8};
  std::uniform_int_distribution<size_t> pick(0, rooms.size() - 1);
  HierarchicalOptions full;
  full.enabled = false;
  double worst = 0.0;
  size_t exp_h = 0, exp_f = 0;
  for (int k = 0; k < 40; ++k)
  {
    const Vec2 s = randomPointIn(w.graph.areas[static_cast<size_t>(rooms[pick(rng)])], rng);
    const Vec2 e = randomPointIn(w.graph.areas[static_cast<size_t>(rooms[pick(rng)])], rng);
    const HierarchicalResult h = w.hp1.plan(s, e);
    const HierarchicalResult f = w.hp1.plan(s, e, PlanOptions(), full);
    ASSERT_TRUE(f.plan.ok()) << f.plan.message;
    ASSERT_TRUE(h.plan.ok()) << h.plan.message;
    EXPECT_NE("fallback", h.mode) << h.note;
    worst = std::max(worst, h.plan.cost / f.plan.cost);
    exp_h += h.expanded_total;
    exp_f += f.expanded_total;
  }
  EXPECT_LE(worst, 1.03);
  EXPECT_LT(exp_h, exp_f);
  RecordProperty("worst_cost_ratio", std::to_string(worst));
}

TEST(HierarchicalPlanner, ClosedDoorIsRoutedAround)
{
  World w;
  // shut N3's corridor door (door 4 of level 1): N3 is still reachable through N2
  const RouteDoor& d = w.graph.doors[4];
  w.grid1.fillBox(d.a.x - 0.1, d.a.y - 0.2, d.b.x + 0.1, d.b.y + 0.2, kOccupiedCell);
  w.cost1.reset(w.grid1, w.cost1.params());
  EXPECT_FALSE(w.hp1.doorOpen(4));
  const HierarchicalResult h = w.hp1.plan(Vec2(17, 2), Vec2(12.5, 8.5));  // S4 -> N3
  ASSERT_TRUE(h.plan.ok()) << h.plan.message;
  EXPECT_EQ("route", h.mode);
  ASSERT_GE(h.route.areas.size(), 4u);
  EXPECT_EQ(2, h.route.areas[h.route.areas.size() - 2]);  // ... N2, N3
}

TEST(HierarchicalPlanner, BlockedCorridorFallsBackToFullAStar)
{
  World w;
  // an obstacle across the corridor at x 8.5 (between N2's and N3's doors): S1 -> S3 must then go through N2 and N3
  // (their room door), which is not on any coarse route within the slack (they were computed without the obstacle)
  const GridGeometry& g = w.grid1.geometry;
  // door costs computed before the obstacle appears (they are cached per area; overlay changes do not drop them)
  ASSERT_TRUE(w.hp1.plan(Vec2(2.5, 2.0), Vec2(12.5, 2.0)).plan.ok());
  const Cell c0 = g.worldToCell(Vec2(8.5, 3.9));
  std::vector<uint8_t> wall(static_cast<size_t>(4 * 46), 1);
  w.cost1.setOverlay(CellWindow(c0.x, c0.y, c0.x + 3, c0.y + 45), wall);
  const HierarchicalResult h = w.hp1.plan(Vec2(2.5, 2.0), Vec2(12.5, 2.0));
  ASSERT_TRUE(h.plan.ok()) << h.plan.message;
  // the corridor of near-optimal routes may already hold the detour (route); else full A* runs (fallback)
  if (h.mode != "route")
  {
    EXPECT_EQ("fallback", h.mode);
    EXPECT_NE(std::string::npos, h.note.find("no path")) << h.note;
  }
  HierarchicalOptions off;
  off.enabled = false;
  const HierarchicalResult f = w.hp1.plan(Vec2(2.5, 2.0), Vec2(12.5, 2.0), PlanOptions(), off);
  ASSERT_TRUE(f.plan.ok());
  EXPECT_LE(h.plan.cost, 1.03 * f.plan.cost);
  // without the detour in any near-optimal route (no slack): the restricted search fails and full A* runs
  HierarchicalOptions tight;
  tight.route_slack = 0.0;
  const HierarchicalResult t = w.hp1.plan(Vec2(2.5, 2.0), Vec2(12.5, 2.0), PlanOptions(), tight);
  ASSERT_TRUE(t.plan.ok()) << t.plan.message;
  EXPECT_EQ("fallback", t.mode);
  EXPECT_NE(std::string::npos, t.note.find("no path")) << t.note;
  // fully blocked: N2-N3 door shut as well -> a clear failure
  const RouteDoor& d = w.graph.doors[9];  // N2-N3 on level 1
  std::vector<uint8_t> block(static_cast<size_t>(9 * 30), 1);
  const Cell c1 = g.worldToCell(Vec2(d.a.x - 0.2, d.a.y - 0.2));
  w.cost1.setOverlay(CellWindow(c1.x, c1.y, c1.x + 8, c1.y + 29), block);
  const HierarchicalResult h2 = w.hp1.plan(Vec2(2.5, 2.0), Vec2(12.5, 2.0));
  EXPECT_EQ(PlanStatus::kNoPath, h2.plan.status);
  EXPECT_NE(std::string::npos, h2.plan.message.find("not connected")) << h2.plan.message;
}

TEST(MultiLevelPlanner, RoutesThroughStairsSplitPerLevel)
{
  World w;
  MultiLevelPlanner ml(&w.graph, [&](const std::string& l) { return w.planner(l); });
  const MultiLevelResult r = ml.plan(Vec2(2, 8), "1", Vec2(7, 2), "2");  // N1 on level 1 -> 2S2 on level 2
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(2u, r.legs.size());
  EXPECT_EQ("1", r.legs[0].level);
  EXPECT_EQ(18, r.legs[0].via_area);
  EXPECT_EQ("2", r.legs[0].next_level);
  EXPECT_EQ("2", r.legs[1].level);
  EXPECT_EQ(-1, r.legs[1].via_area);
  EXPECT_TRUE(pointInPolygon(r.legs[0].to, w.graph.areas[18].polygon));
  EXPECT_TRUE(pointInPolygon(r.legs[1].from, w.graph.areas[18].polygon));
  EXPECT_NEAR(r.length, r.legs[0].result.plan.length + r.legs[1].result.plan.length, 1e-9);
  // same level: one leg
  const MultiLevelResult same = ml.plan(Vec2(2, 8), "2", Vec2(7, 2), "2");
  ASSERT_TRUE(same.ok()) << same.message;
  EXPECT_EQ(1u, same.legs.size());
}

TEST(MultiLevelPlanner, RobotThatCannotChangeLevelGetsOtherLevelFailure)
{
  World w;
  MultiLevelPlanner ml(&w.graph, [&](const std::string& l) { return w.planner(l); });
  MultiLevelOptions mo;
  mo.can_change_level = false;
  const MultiLevelResult r = ml.plan(Vec2(2, 8), "1", Vec2(7, 2), "2", PlanOptions(), HierarchicalOptions(), mo);
  EXPECT_EQ(PlanStatus::kOtherLevel, r.status);
  EXPECT_NE(std::string::npos, r.message.find("cannot change level")) << r.message;
  EXPECT_TRUE(r.legs.empty());
  // a stairs area that is walled off on level 2: no route
  World w2;
  const RouteDoor& d = w2.graph.doors[21];  // corridor-stairs on level 2
  w2.grid2.fillBox(d.a.x - 0.2, d.a.y - 0.2, d.b.x + 0.2, d.b.y + 0.2, kOccupiedCell);
  w2.cost2.reset(w2.grid2, w2.cost2.params());
  MultiLevelPlanner ml2(&w2.graph, [&](const std::string& l) { return w2.planner(l); });
  const MultiLevelResult r2 = ml2.plan(Vec2(2, 8), "1", Vec2(7, 2), "2");
  EXPECT_EQ(PlanStatus::kNoPath, r2.status);
  EXPECT_NE(std::string::npos, r2.message.find("no stairs or elevator route")) << r2.message;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
