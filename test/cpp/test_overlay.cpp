// gtest of the OctoMap obstacle overlay: marking in the height band, no marking above / below it or beyond
// obstacle_range, ray-traced clearing (also by clear-only laser beams), projection onto the grid and the cost grid.
#include <gtest/gtest.h>

#include <octomap/OcTree.h>

#include "osmag_llm/planner/astar.h"
#include "osmag_llm/planner/obstacle_overlay.h"

using namespace osmag::nav;

namespace
{
// a 6 m x 4 m grid, origin (-1, -2), 0.05 m
GridGeometry geom()
{
  GridGeometry g;
  g.width = 120;
  g.height = 80;
  g.resolution = 0.05;
  g.origin_x = -1.0;
  g.origin_y = -2.0;
  return g;
}

bool lethalAt(const ObstacleOverlay& ov, const GridGeometry& g, double x, double y)
{
  const CellWindow w(0, 0, g.width - 1, g.height - 1);
  std::vector<uint8_t> patch;
  ov.project(g, w, &patch);
  const Cell c = g.worldToCell(Vec2(x, y));
  return patch[static_cast<size_t>(g.index(c))] != 0;
}

size_t lethalCount(const ObstacleOverlay& ov, const GridGeometry& g)
{
  std::vector<uint8_t> patch;
  ov.project(g, CellWindow(0, 0, g.width - 1, g.height - 1), &patch);
  size_t n = 0;
  for (uint8_t v : patch)
    n += v;
  return n;
}

const Point3 kSensor(0.0, 0.0, 1.0);  // a head camera 1 m above the floor
}  // namespace

TEST(ObstacleOverlay, PointsInTheBandMark)
{
  const GridGeometry g = geom();
  ObstacleOverlay ov;
  const Box2 box = ov.insertScan(kSensor, {Point3(2.02, 0.52, 0.5), Point3(1.02, -1.03, 0.1), Point3(3.0, 1.0, 1.7)});
  EXPECT_TRUE(lethalAt(ov, g, 2.02, 0.52));
  EXPECT_TRUE(lethalAt(ov, g, 1.02, -1.03));
  EXPECT_TRUE(lethalAt(ov, g, 3.0, 1.0));
  EXPECT_EQ(3u, lethalCount(ov, g));
  EXPECT_EQ(3u, ov.occupiedCount());
  // the returned box covers the sensor and every point
  EXPECT_LE(box.min_x, 0.0);
  EXPECT_GE(box.max_x, 3.0);
  EXPECT_LE(box.min_y, -1.03);
  EXPECT_GE(box.max_y, 1.0);
  const Box2 occ = ov.occupiedBox();
  EXPECT_NEAR(1.0, occ.min_x, 0.051);
  EXPECT_NEAR(3.05, occ.max_x, 0.051);
}

TEST(ObstacleOverlay, PointsAboveOrBelowTheBandOrOutOfRangeDoNotMark)
{
  const GridGeometry g = geom();
  OverlayParams p;
  p.min_height = 0.05;
  p.max_height = 1.8;
  p.obstacle_range = 3.5;
  ObstacleOverlay ov(p);
  ov.insertScan(kSensor, {Point3(2.0, 0.0, 0.01),   // the floor
                          Point3(2.0, 0.5, -0.2),   // below it
                          Point3(2.0, -0.5, 2.3),   // the ceiling
                          Point3(4.5, 0.0, 0.5)});  // in the band, 3.6 m away: beyond obstacle_range
  EXPECT_EQ(0u, lethalCount(ov, g));
  EXPECT_EQ(0u, ov.occupiedCount());
}

TEST(ObstacleOverlay, ALaterRayThroughAMarkedCellClearsIt)
{
  const GridGeometry g = geom();
  ObstacleOverlay ov;
  ov.insertScan(kSensor, {Point3(1.5, 0.0, 0.75)});
  ASSERT_TRUE(lethalAt(ov, g, 1.5, 0.0));
  // the obstacle is gone: the camera now sees a wall 3 m away, straight through the marked voxel
  const Point3 beyond(3.0, 0.0, 0.5);
  int scans = 0;
  while (lethalAt(ov, g, 1.5, 0.0) && scans < 10)
  {
    ov.insertScan(kSensor, {beyond});
    ++scans;
  }
  EXPECT_FALSE(lethalAt(ov, g, 1.5, 0.0));
  EXPECT_LE(scans, 3);  // one hit (+0.85 log-odds) against misses of -0.41 each
  EXPECT_TRUE(lethalAt(ov, g, 3.0, 0.0));
  // a ray that misses the voxel does not clear it
  ObstacleOverlay ov2;
  ov2.insertScan(kSensor, {Point3(1.5, 0.0, 0.75)});
  for (int i = 0; i < 5; ++i)
    ov2.insertScan(kSensor, {Point3(3.0, 1.0, 0.5)});
  EXPECT_TRUE(lethalAt(ov2, g, 1.5, 0.0));
}

TEST(ObstacleOverlay, FloorAndNoReturnRaysClearToo)
{
  const GridGeometry g = geom();
  OverlayParams p;
  p.raytrace_range = 3.0;
  ObstacleOverlay ov(p);
  // a low obstacle at (1, 0, 0.6) seen from 1 m up; then the floor behind it at (2.5, 0, 0) is seen through it
  ov.insertScan(kSensor, {Point3(1.0, 0.0, 0.6)});
  ASSERT_TRUE(lethalAt(ov, g, 1.0, 0.0));
  for (int i = 0; i < 3; ++i)
    ov.insertScan(kSensor, {Point3(2.5, 0.0, 0.0)});
  EXPECT_FALSE(lethalAt(ov, g, 1.0, 0.0));
  // a laser at 0.3 m: a mark at 1 m, then "no return" beams (range_max) through it clear it
  const Point3 laser(0.0, 0.0, 0.3);
  ov.insertScan(laser, {Point3(1.0, 1.0, 0.3)});
  ASSERT_TRUE(lethalAt(ov, g, 1.0, 1.0));
  for (int i = 0; i < 3; ++i)
    ov.insertScan(laser, {}, {Point3(10.0, 10.0, 0.3)});  // far beyond raytrace_range: cleared up to 3 m
  EXPECT_FALSE(lethalAt(ov, g, 1.0, 1.0));
  EXPECT_EQ(0u, lethalCount(ov, g));
  ov.insertScan(kSensor, {Point3(1.0, 0.0, 0.6)});
  ov.clear();
  EXPECT_EQ(0u, ov.occupiedCount());
}

TEST(ObstacleOverlay, ProjectsIntoTheCostGridAndBlocksAPath)
{
  // a free 6 x 4 m room; a wall of points across it at x = 2 (every 5 cm, 0.2..1.0 m high) seen from (0, 0, 1)
  const GridGeometry g = geom();
  NavGrid grid(g.width, g.height, g.resolution, g.origin_x, g.origin_y, kFreeCell);
  CostParams cp;
  cp.robot_radius = 0.2;
  cp.inflation_margin = 0.1;
  CostGrid cg(grid, cp);
  AStar astar(&cg);
  ASSERT_TRUE(astar.plan(Vec2(-0.5, 0.0), Vec2(4.0, 0.0)).ok());
  ObstacleOverlay ov;
  std::vector<Point3> wall;
  for (double y = -1.975; y < 2.0; y += 0.05)
    for (double z = 0.2; z <= 1.0; z += 0.2)
      wall.push_back(Point3(2.025, y, z));
  const Box2 box = ov.insertScan(kSensor, wall);
  const CellWindow w = box.cells(g, 1);
  std::vector<uint8_t> patch;
  ov.project(g, w, &patch);
  const CellWindow changed = cg.setOverlay(w, patch);
  EXPECT_FALSE(changed.empty());
  EXPECT_EQ(static_cast<size_t>(g.height), cg.overlayCount());  // one column of cells, the whole grid's height
  const PlanResult r = astar.plan(Vec2(-0.5, 0.0), Vec2(4.0, 0.0));
  EXPECT_EQ(PlanStatus::kNoPath, r.status) << r.message;
  // the wall is gone: the camera sees the floor behind it and a farther wall, and those rays clear it
  std::vector<Point3> far;
  for (double y = -1.975; y < 2.0; y += 0.025)
  {
    for (double x = 2.1; x < 3.3; x += 0.01)
      far.push_back(Point3(x, y, 0.0));
    for (double z = 0.0; z <= 1.6; z += 0.02)
      far.push_back(Point3(3.3, y, z));
  }
  for (int i = 0; i < 4; ++i)
  {
    const Box2 b = ov.insertScan(kSensor, far);
    const CellWindow w2 = b.cells(g, 1);
    ov.project(g, w2, &patch);
    cg.setOverlay(w2, patch);
  }
  EXPECT_FALSE(lethalAt(ov, g, 2.025, 0.0));
  EXPECT_TRUE(astar.plan(Vec2(-0.5, 0.0), Vec2(2.5, 0.0)).ok());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
