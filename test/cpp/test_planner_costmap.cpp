// gtest of the ROS-free logic behind OsmagGlobalPlanner's fixes: the mirrored costmap (tile updates equal a full
// rebuild; only changed tiles are re-read), the dense published plan, the passage graph moved into the costmap frame.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "osmag_llm/planner/costmap_mirror.h"
#include "osmag_llm/planner/hierarchical_planner.h"
#include "planner_test_world.h"

using namespace osmag::nav;

TEST(CostmapMirror, TileUpdatesEqualAFullRebuildAndTouchOnlyChangedTiles)
{
  GridGeometry g;
  g.width = 300;
  g.height = 200;
  g.resolution = 0.05;
  g.origin_x = -2.0;
  g.origin_y = 1.0;
  std::mt19937 rng(3);
  std::vector<unsigned char> cm(g.size());
  for (unsigned char& c : cm)
    c = static_cast<unsigned char>(rng() % 5 == 0 ? 254 : rng() % 200);
  CostmapMirror mirror(3.0, false, 1.0);
  CostGrid mirrored;
  const CostmapMirror::Update first = mirror.sync(g, cm.data(), &mirrored);
  EXPECT_TRUE(first.reset);
  const CostmapMirror::Update same = mirror.sync(g, cm.data(), &mirrored);
  EXPECT_FALSE(same.reset);
  EXPECT_TRUE(same.changed.empty());
  // change cells in two places: exactly the tiles holding them are re-read
  cm[static_cast<size_t>(g.index(10, 10))] = 254;
  cm[static_cast<size_t>(g.index(250, 150))] = 255;
  const CostmapMirror::Update two = mirror.sync(g, cm.data(), &mirrored);
  ASSERT_EQ(2u, two.changed.size());
  EXPECT_TRUE(two.changed[0].contains(10, 10));
  EXPECT_TRUE(two.changed[1].contains(250, 150));
  CostGrid full;
  full.resetFromCostmap(g, cm.data(), 3.0, false, 1.0);
  for (size_t i = 0; i < g.size(); ++i)
  {
    ASSERT_EQ(full.cost(static_cast<int>(i)), mirrored.cost(static_cast<int>(i))) << i;
    ASSERT_EQ(full.factor(static_cast<int>(i)), mirrored.factor(static_cast<int>(i))) << i;
  }
  EXPECT_TRUE(mirrored.blocked(g.index(10, 10)));
  EXPECT_TRUE(mirrored.unknown(g.index(250, 150)));
  // a resized costmap (per-level extent) rebuilds
  g.width = 280;
  cm.resize(g.size());
  EXPECT_TRUE(mirror.sync(g, cm.data(), &mirrored).reset);
  EXPECT_EQ(280, mirrored.geometry().width);
}

TEST(DensifyPolyline, NoGapLongerThanTheSpacingAndVerticesKept)
{
  const std::vector<Vec2> pts = {Vec2(0, 0), Vec2(43, 0), Vec2(43, 0.01), Vec2(43, 10)};
  const std::vector<Vec2> d = densifyPolyline(pts, 0.05);
  ASSERT_GE(d.size(), 1060u);
  for (size_t i = 1; i < d.size(); ++i)
    EXPECT_LE(distance(d[i - 1], d[i]), 0.05 + 1e-9) << i;
  EXPECT_NEAR(polylineLength(pts), polylineLength(d), 1e-9);
  size_t kept = 0;
  for (const Vec2& p : pts)
    for (const Vec2& q : d)
      kept += distance(p, q) < 1e-12;
  EXPECT_EQ(pts.size(), kept);
  EXPECT_EQ(pts.size(), densifyPolyline(pts, 0.0).size());  // spacing 0: unchanged
}

TEST(RouteGraphTransform, PlansInTheCostmapFrameMatchTheOsmagFrame)
{
  // the building drawn in a frame rotated by 30 degrees and shifted: the same plan, moved
  RouteGraph graph = planner_test::buildingGraph();
  const double yaw = 0.5235987755982988, tx = 3.0, ty = -2.0;
  RouteGraph moved = graph;
  moved.transform(tx, ty, yaw);
  const double c = std::cos(yaw), s = std::sin(yaw);
  auto apply = [&](const Vec2& p) { return Vec2(c * p.x - s * p.y + tx, s * p.x + c * p.y + ty); };
  for (size_t d = 0; d < graph.doors.size(); ++d)
  {
    EXPECT_NEAR(0.0, distance(apply(graph.doors[d].a), moved.doors[d].a), 1e-9);
    EXPECT_NEAR(0.0, distance(apply(graph.doors[d].b), moved.doors[d].b), 1e-9);
  }
  for (size_t a = 0; a < graph.areas.size(); ++a)
  {
    EXPECT_NEAR(graph.areas[a].area_m2, moved.areas[a].area_m2, 1e-6);
    EXPECT_EQ(graph.doorsOf(static_cast<int>(a)).size(), moved.doorsOf(static_cast<int>(a)).size());
  }
  // a point of N1 is in N1 in both frames
  EXPECT_EQ(graph.areaAt(Vec2(2.5, 8.0), "1"), moved.areaAt(apply(Vec2(2.5, 8.0)), "1"));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
