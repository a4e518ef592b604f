// gtest of the navigator's goal loop (ROS-free, osmag_planner): the replan policy (asked, periodic), the blocked
// timeout (retry period, abort with and without sensor obstacles), the pursuit step, level-change legs.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "osmag_llm/planner/goal_loop.h"

using namespace osmag::nav;

namespace
{
struct FakePlanner
{
  int calls = 0;
  bool ok = true;
  Vec2 last_to;
  HierarchicalResult operator()(const Vec2& from, const Vec2& to)
  {
    ++calls;
    last_to = to;
    HierarchicalResult r;
    if (ok)
    {
      r.plan.status = PlanStatus::kOk;
      r.plan.points = {from, to};
    }
    else
    {
      r.plan.status = PlanStatus::kNoPath;
      r.plan.message = "start and goal are not connected";
    }
    return r;
  }
};

GoalLoop::PlanFn fn(FakePlanner* p)
{
  return [p](const Vec2& a, const Vec2& b) { return (*p)(a, b); };
}
}  // namespace

TEST(GoalLoop, PlansOnceThenDrivesUntilAskedOrPeriodic)
{
  GoalLoop loop;
  GoalLoopParams gp;
  gp.replan_period = 2.0;
  loop.setParams(gp);
  FakePlanner fp;
  loop.start(Vec2(5, 0), 0.0, "1", {});
  GoalTick t = loop.tick(Pose2(0, 0, 0), 10.0, fn(&fp), 0);
  EXPECT_EQ(GoalStep::kDrive, t.step);
  EXPECT_TRUE(t.planned);
  EXPECT_GT(t.cmd.v, 0.0);
  EXPECT_EQ(1, fp.calls);
  t = loop.tick(Pose2(0.1, 0, 0), 10.1, fn(&fp), 0);
  EXPECT_FALSE(t.planned);
  EXPECT_EQ(1, fp.calls);
  loop.requestReplan();
  EXPECT_TRUE(loop.tick(Pose2(0.2, 0, 0), 10.2, fn(&fp), 0).planned);
  EXPECT_FALSE(loop.tick(Pose2(0.3, 0, 0), 12.1, fn(&fp), 0).planned);  // 1.9 s after the last plan
  EXPECT_TRUE(loop.tick(Pose2(0.4, 0, 0), 12.3, fn(&fp), 0).planned);   // 2.1 s
  EXPECT_EQ(3, loop.plans());
}

TEST(GoalLoop, NoPathWithoutSensorObstaclesAbortsAtOnce)
{
  GoalLoop loop;
  FakePlanner fp;
  fp.ok = false;
  loop.start(Vec2(5, 0), 0.0, "1", {});
  const GoalTick t = loop.tick(Pose2(0, 0, 0), 1.0, fn(&fp), 0);
  EXPECT_EQ(GoalStep::kAbort, t.step);
  EXPECT_EQ("no path: start and goal are not connected", t.message);
}

TEST(GoalLoop, BlockedRetriesEveryRetryPeriodThenAbortsAfterTheTimeout)
{
  GoalLoop loop;
  GoalLoopParams gp;
  gp.blocked_timeout = 2.0;
  gp.retry_period = 0.5;
  loop.setParams(gp);
  FakePlanner fp;
  fp.ok = false;
  loop.start(Vec2(5, 0), 0.0, "1", {});
  GoalTick t = loop.tick(Pose2(0, 0, 0), 1.0, fn(&fp), 12);
  EXPECT_EQ(GoalStep::kWait, t.step);
  EXPECT_TRUE(t.blocked_started);
  t = loop.tick(Pose2(0, 0, 0), 1.2, fn(&fp), 12);  // within the retry period: no attempt
  EXPECT_EQ(GoalStep::kWait, t.step);
  EXPECT_EQ(1, fp.calls);
  t = loop.tick(Pose2(0, 0, 0), 1.6, fn(&fp), 12);
  EXPECT_EQ(2, fp.calls);
  EXPECT_FALSE(t.blocked_started);
  t = loop.tick(Pose2(0, 0, 0), 3.1, fn(&fp), 12);
  EXPECT_EQ(GoalStep::kAbort, t.step);
  EXPECT_NE(std::string::npos, t.message.find("blocked: no path for 2.1 s with 12 obstacle cells")) << t.message;
}

TEST(GoalLoop, BlockedPathFreedAgainReportsHowLong)
{
  GoalLoop loop;
  FakePlanner fp;
  fp.ok = false;
  loop.start(Vec2(5, 0), 0.0, "1", {});
  loop.tick(Pose2(0, 0, 0), 1.0, fn(&fp), 3);
  fp.ok = true;
  const GoalTick t = loop.tick(Pose2(0, 0, 0), 1.7, fn(&fp), 3);
  EXPECT_EQ(GoalStep::kDrive, t.step);
  EXPECT_NEAR(0.7, t.freed_after, 1e-9);
}

TEST(GoalLoop, ArrivesAtTheConnectorRidesThenDrivesToTheGoal)
{
  GoalLoop loop;
  FakePlanner fp;
  LevelHop hop;
  hop.area_id = "E";
  hop.from_level = "1";
  hop.to_level = "2";
  hop.entry = Vec2(2, 0);
  loop.start(Vec2(5, 0), 0.0, "2", {hop});
  loop.tick(Pose2(0, 0, 0), 1.0, fn(&fp), 0);
  EXPECT_DOUBLE_EQ(2.0, fp.last_to.x);  // the first leg ends in the connector
  GoalTick t = loop.tick(Pose2(2, 0, 0), 1.1, fn(&fp), 0);
  ASSERT_EQ(GoalStep::kChangeLevel, t.step);
  ASSERT_NE(nullptr, loop.goal().pendingHop());
  EXPECT_EQ("E", loop.goal().pendingHop()->area_id);
  loop.hopDone();
  t = loop.tick(Pose2(2, 0, 0), 5.0, fn(&fp), 0);
  EXPECT_TRUE(t.planned);
  EXPECT_DOUBLE_EQ(5.0, fp.last_to.x);
  for (int i = 1; i <= 6; ++i)  // along the leg: driving until the goal
  {
    t = loop.tick(Pose2(2.0 + 0.5 * i, 0, 0), 5.0 + 0.1 * i, fn(&fp), 0);
    if (i < 6)
      EXPECT_EQ(GoalStep::kDrive, t.step) << i;
  }
  EXPECT_EQ(GoalStep::kDone, t.step);
  EXPECT_EQ(2, loop.plans());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
