// gtest of approach poses (hand-made building; the demo map's semantic nodes are checked in test_planner_maps.cpp)
// and of the pure-pursuit follower.
#include <gtest/gtest.h>

#include <cmath>

#include "osmag_llm/planner/approach_pose.h"
#include "osmag_llm/planner/astar.h"
#include "osmag_llm/planner/pure_pursuit.h"
#include "planner_test_world.h"

using namespace osmag::nav;

namespace
{
struct World
{
  RouteGraph graph = planner_test::buildingGraph();
  NavGrid grid = planner_test::buildingGrid(graph, "1");
  CostGrid cost;
  AreaLabels labels;
  ApproachPlanner ap;
  World()
  {
    // a 1 m box of shelving in N4's corner
    grid.fillBox(19.0, 9.0, 20.0, 10.0, kOccupiedCell);
    CostParams p;
    p.robot_radius = 0.3;
    p.inflation_margin = 0.2;
    cost.reset(grid, p);
    labels.build(graph, "1", grid.geometry);
    ap.bind(&cost, &labels, &graph);
  }
  SemanticTarget object(const std::string& sid, double x, double y) const
  {
    SemanticTarget t;
    t.sid = sid;
    t.kind = "object";
    t.label = sid;
    t.position = Vec2(x, y);
    t.level = "1";
    t.area = graph.areaAt(t.position, "1");
    return t;
  }
  void expectGood(const SemanticTarget& t, const ApproachResult& r, const ApproachParams& p) const
  {
    ASSERT_TRUE(r.ok) << t.sid << ": " << r.message;
    const GridGeometry& g = grid.geometry;
    const int i = g.index(g.worldToCell(r.position));
    EXPECT_FALSE(cost.blocked(i)) << t.sid;
    EXPECT_EQ(t.area, labels.at(i)) << t.sid;
    EXPECT_EQ(t.area, r.area) << t.sid;
    const double d = distance(r.position, t.position);
    EXPECT_GE(d, p.min_distance - 1e-9) << t.sid;
    EXPECT_LE(d, p.max_distance + 1e-9) << t.sid;
    EXPECT_TRUE(ap.lineOfSight(r.position, t.position, p)) << t.sid;
    EXPECT_NEAR(0.0, normalizeAngle(std::atan2(t.position.y - r.position.y, t.position.x - r.position.x) - r.yaw),
                1e-9);
  }
};
}  // namespace

TEST(ApproachPose, ObjectsGetAFreePoseInTheirRoomInRangeWithLineOfSight)
{
  World w;
  ApproachParams p;
  const SemanticTarget ts[] = {
      w.object("o_shelf", 2.5, 9.8),      // against N1's north wall
      w.object("o_corner", 0.2, 0.2),     // S1's south-west corner
      w.object("o_corridor", 10.0, 5.0),  // in the corridor
      w.object("o_table", 12.5, 2.0),     // middle of S3
      w.object("o_box", 19.5, 9.5),       // on the shelving in N4 (an occupied cell): still approachable
  };
  for (const SemanticTarget& t : ts)
  {
    ASSERT_GE(t.area, 0) << t.sid;
    w.expectGood(t, w.ap.approach(t, p), p);
  }
  // closer preferred distance -> closer pose
  ApproachParams near = p;
  near.preferred_distance = 0.6;
  const ApproachResult a = w.ap.approach(ts[3], near), b = w.ap.approach(ts[3], p);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_LT(a.distance, b.distance);
  EXPECT_NEAR(0.6, a.distance, 0.06);
}

TEST(ApproachPose, NeverThroughAWallAndNeverInAnotherRoom)
{
  World w;
  ApproachParams p;
  // 0.3 m from N2's wall to N3: the closest free cells are in N3, behind the wall: not allowed
  const SemanticTarget t = w.object("o_wall", 9.7, 8.0);
  const ApproachResult r = w.ap.approach(t, p);
  w.expectGood(t, r, p);
  EXPECT_LT(r.position.x, 10.0);
  // without the same-area rule it may pick N3 -- but never across the wall (line of sight)
  ApproachParams any = p;
  any.require_same_area = false;
  const ApproachResult r2 = w.ap.approach(t, any);
  ASSERT_TRUE(r2.ok) << r2.message;
  EXPECT_TRUE(w.ap.lineOfSight(r2.position, t.position, p));
}

TEST(ApproachPose, ClearFailureWhenNoPoseExists)
{
  World w;
  ApproachParams p;
  p.min_distance = 3.0;  // N1 is 5 x 4 m: from its centre nothing is 3..3.2 m away inside it
  p.max_distance = 3.2;
  p.preferred_distance = 3.1;
  const SemanticTarget t = w.object("o_mid", 2.5, 8.0);
  const ApproachResult r = w.ap.approach(t, p);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(std::string::npos, r.message.find("no approach pose 3.00-3.20 m")) << r.message;
  EXPECT_NE(std::string::npos, r.message.find("another area")) << r.message;
}

TEST(ApproachPose, ViewpointsUseTheirOwnPoseWhenFree)
{
  World w;
  ApproachParams p;
  SemanticTarget v = w.object("v_free", 7.0, 8.0);
  v.kind = "viewpoint";
  v.has_yaw = true;
  v.yaw = 1.2;
  const ApproachResult r = w.ap.approach(v, p);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_TRUE(r.from_viewpoint);
  EXPECT_EQ(7.0, r.position.x);
  EXPECT_EQ(8.0, r.position.y);
  EXPECT_EQ(1.2, r.yaw);
  // a viewpoint recorded 0.1 m from a wall (inside the robot's radius) is moved out, keeping its heading
  SemanticTarget vb = w.object("v_wall", 7.0, 9.9);
  vb.kind = "viewpoint";
  vb.has_yaw = true;
  vb.yaw = -1.0;
  const ApproachResult rb = w.ap.approach(vb, p);
  ASSERT_TRUE(rb.ok) << rb.message;
  EXPECT_NE(std::string::npos, rb.message.find("moved")) << rb.message;
  EXPECT_FALSE(w.cost.blocked(w.grid.geometry.index(w.grid.geometry.worldToCell(rb.position))));
  EXPECT_NEAR(0.2, rb.distance, 0.06);
  EXPECT_EQ(-1.0, rb.yaw);
}

TEST(ApproachPose, ReachableFromTheRobot)
{
  World w;
  // wall off S2 completely (its door shut): an object in S2 has no pose reachable from the corridor
  const RouteDoor& d = w.graph.doors[3];
  w.grid.fillBox(d.a.x - 0.1, d.a.y - 0.2, d.b.x + 0.1, d.b.y + 0.2, kOccupiedCell);
  w.cost.reset(w.grid, w.cost.params());
  w.ap.refresh();
  ApproachParams p;
  const SemanticTarget t = w.object("o_locked", 7.5, 2.0);
  const Vec2 robot(10.0, 5.0);
  const ApproachResult r = w.ap.approach(t, p, &robot);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(std::string::npos, r.message.find("not reachable")) << r.message;
  // and every pose returned for a reachable room is reachable by A*
  const SemanticTarget t2 = w.object("o_ok", 12.5, 2.0);
  const ApproachResult r2 = w.ap.approach(t2, p, &robot);
  ASSERT_TRUE(r2.ok) << r2.message;
  AStar astar(&w.cost);
  EXPECT_TRUE(astar.plan(robot, r2.position).ok());
}

namespace
{
// integrates (v, w) for dt
Pose2 step(const Pose2& p, double v, double w, double dt)
{
  return Pose2(p.x + v * std::cos(p.yaw) * dt, p.y + v * std::sin(p.yaw) * dt, normalizeAngle(p.yaw + w * dt));
}

double distToPolyline(const Vec2& p, const std::vector<Vec2>& pts)
{
  double best = 1e9;
  for (size_t i = 1; i < pts.size(); ++i)
  {
    const Vec2 a = pts[i - 1], b = pts[i];
    const Vec2 ab = b - a, ap = p - a;
    const double t = std::max(0.0, std::min(1.0, (ab.x * ap.x + ab.y * ap.y) / (ab.x * ab.x + ab.y * ab.y)));
    best = std::min(best, distance(p, a + ab * t));
  }
  return best;
}
}  // namespace

TEST(PurePursuit, FollowsAnLShapedPathAndStopsAtTheGoalHeading)
{
  PursuitParams pp;
  PurePursuit ctl(pp);
  const std::vector<Vec2> path = {Vec2(0, 0), Vec2(4, 0), Vec2(4, 3)};
  ctl.setPath(path, true, M_PI);
  Pose2 pose(0.0, 0.0, M_PI / 2);  // facing away from the path: turns in place first
  double worst = 0.0, t = 0.0;
  const double dt = 0.05;
  bool done = false;
  for (; t < 60.0 && !done; t += dt)
  {
    const PursuitCommand c = ctl.compute(pose);
    done = c.done;
    EXPECT_LE(std::abs(c.v), pp.max_vel + 1e-9);
    EXPECT_LE(std::abs(c.w), pp.max_rot_vel + 1e-9);
    pose = step(pose, c.v, c.w, dt);
    worst = std::max(worst, distToPolyline(pose.position(), path));
  }
  ASSERT_TRUE(done);
  EXPECT_LE(distance(pose.position(), Vec2(4, 3)), pp.xy_goal_tolerance + 0.02);
  EXPECT_LE(std::abs(normalizeAngle(pose.yaw - M_PI)), pp.yaw_goal_tolerance);
  EXPECT_LT(worst, 0.3);   // the corner is cut by less than the lookahead allows
  EXPECT_LT(t, 25.0);      // 7 m at 0.5 m/s plus turns
  // an empty path is done at once
  PurePursuit none;
  EXPECT_TRUE(none.compute(pose).done);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
