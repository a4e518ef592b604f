// gtest of the navigator's multi-level goals (ROS-free, osmag_planner): level connectors chosen by usage
// (elevators only when asked: never stairs), the goal frame's level suffix, the leg / hop sequence.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "osmag_llm/planner/level_hops.h"

using namespace osmag::nav;

namespace
{
RouteArea box(const std::string& id, const std::string& usage, std::vector<std::string> levels, double x0, double x1)
{
  RouteArea a;
  a.id = id;
  a.name = id;
  a.usage = usage;
  a.area_type = "room";
  a.levels = std::move(levels);
  a.polygon = {Vec2(x0, 0), Vec2(x1, 0), Vec2(x1, 4), Vec2(x0, 4)};
  return a;
}

RouteDoor door(const std::string& id, int a, int b, double x, const std::string& level)
{
  RouteDoor d;
  d.id = id;
  d.area_a = a;
  d.area_b = b;
  d.a = Vec2(x, 1.0);
  d.b = Vec2(x, 2.0);
  d.levels = {level};
  return d;
}

// level 1: stairs S x -2..0 | room A x 0..5 | elevator E x 5..7 (far from the start); level 2: room B x 0..5.
// S and E are on levels 1 and 2 and open onto A (level 1) and B (level 2).
RouteGraph building()
{
  RouteGraph g;
  g.areas = {box("A", "office", {"1"}, 0, 5), box("B", "office", {"2"}, 0, 5), box("S", "Stairs", {"1", "2"}, -2, 0),
             box("E", "elevator", {"1", "2"}, 5, 7)};
  g.doors = {door("dAS", 0, 2, 0.0, "1"), door("dBS", 1, 2, 0.0, "2"), door("dAE", 0, 3, 5.0, "1"),
             door("dBE", 1, 3, 5.0, "2")};
  g.finalize();
  return g;
}
}  // namespace

TEST(LevelHops, EveryConnectorAllowedTakesTheNearestStairs)
{
  const RouteGraph g = building();
  MultiLevelOptions mopt;
  const LevelHopPlan p = planLevelHops(g, Vec2(0.5, 2), "1", Vec2(1, 2), "2", mopt);
  ASSERT_TRUE(p.ok) << p.message;
  ASSERT_EQ(1u, p.hops.size());
  EXPECT_EQ("S", p.hops[0].area_id);
}

TEST(LevelHops, ElevatorsOnlyNeverStairs)
{
  const RouteGraph g = building();
  MultiLevelOptions mopt;
  mopt.connector_usages = normalizedUsages({" Elevator "});
  ASSERT_EQ(std::vector<std::string>{"elevator"}, mopt.connector_usages);
  const LevelHopPlan p = planLevelHops(g, Vec2(0.5, 2), "1", Vec2(1, 2), "2", mopt);
  ASSERT_TRUE(p.ok) << p.message;
  ASSERT_EQ(1u, p.hops.size());
  const LevelHop& h = p.hops[0];
  EXPECT_EQ("E", h.area_id);
  EXPECT_EQ("1", h.from_level);
  EXPECT_EQ("2", h.to_level);
  EXPECT_TRUE(pointInPolygon(h.entry, g.areas[static_cast<size_t>(h.area)].polygon));
}

TEST(LevelHops, NoAllowedConnectorNamesTheUsagesAndSameLevelNeedsNoHop)
{
  const RouteGraph g = building();
  MultiLevelOptions mopt;
  mopt.connector_usages = {"ramp"};
  const LevelHopPlan p = planLevelHops(g, Vec2(0.5, 2), "1", Vec2(1, 2), "2", mopt);
  EXPECT_FALSE(p.ok);
  EXPECT_NE(std::string::npos, p.message.find("(ramp)")) << p.message;
  const LevelHopPlan same = planLevelHops(g, Vec2(0.5, 2), "1", Vec2(4, 2), "1.0", mopt);
  EXPECT_TRUE(same.ok);
  EXPECT_TRUE(same.hops.empty());
  mopt.connector_usages.clear();
  mopt.can_change_level = false;
  EXPECT_FALSE(planLevelHops(g, Vec2(0.5, 2), "1", Vec2(1, 2), "2", mopt).ok);
  mopt.can_change_level = true;
  const LevelHopPlan nowhere = planLevelHops(g, Vec2(0.5, 2), "1", Vec2(50, 2), "2", mopt);
  EXPECT_FALSE(nowhere.ok);
  EXPECT_NE(std::string::npos, nowhere.message.find("no area of level 2")) << nowhere.message;
}

TEST(LevelHops, GoalFrameCarriesTheLevel)
{
  std::string frame, level, err;
  ASSERT_TRUE(splitGoalFrame("osmag@2", &frame, &level, &err));
  EXPECT_EQ("osmag", frame);
  EXPECT_EQ("2", level);
  ASSERT_TRUE(splitGoalFrame("map", &frame, &level, &err));
  EXPECT_EQ("map", frame);
  EXPECT_EQ("", level);
  EXPECT_FALSE(splitGoalFrame("osmag@", &frame, &level, &err));
  EXPECT_NE(std::string::npos, err.find("'osmag@'"));
  EXPECT_FALSE(splitGoalFrame("@2", &frame, &level, &err));
}

TEST(LevelHops, GoalSequenceDrivesToTheConnectorThenToTheGoal)
{
  const RouteGraph g = building();
  MultiLevelOptions mopt;
  mopt.connector_usages = {"elevator"};
  const LevelHopPlan p = planLevelHops(g, Vec2(0.5, 2), "1", Vec2(1, 2), "2", mopt);
  ASSERT_TRUE(p.ok);
  MultiLevelGoal goal;
  goal.reset(Vec2(1, 2), 0.7, "2", p.hops);
  ASSERT_NE(nullptr, goal.pendingHop());
  EXPECT_EQ(1u, goal.hopsLeft());
  EXPECT_EQ("1", goal.legLevel());
  EXPECT_DOUBLE_EQ(p.hops[0].entry.x, goal.target().x);
  EXPECT_DOUBLE_EQ(-1.0, goal.targetYaw(-1.0));  // at the connector: keep the heading
  goal.hopDone();
  EXPECT_EQ(nullptr, goal.pendingHop());
  EXPECT_EQ("2", goal.legLevel());
  EXPECT_DOUBLE_EQ(1.0, goal.target().x);
  EXPECT_DOUBLE_EQ(0.7, goal.targetYaw(-1.0));
  goal.hopDone();  // no-op on the last leg
  EXPECT_EQ(0u, goal.hopsLeft());
}

TEST(LevelHops, InsidePointOfAUShape)
{
  // U: the centroid (x 2, y ~1.3) lies in the notch x 1..3, y 1..4
  const std::vector<Vec2> u = {Vec2(0, 0), Vec2(4, 0), Vec2(4, 4), Vec2(3, 4), Vec2(3, 1), Vec2(1, 1), Vec2(1, 4),
                               Vec2(0, 4)};
  const Vec2 p = insidePoint(u);
  EXPECT_TRUE(pointInPolygon(p, u)) << p.x << ", " << p.y;
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
