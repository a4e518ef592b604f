#include "osmag_llm/planner/goal_loop.h"

#include <cstdio>

namespace osmag
{
namespace nav
{

void GoalLoop::start(const Vec2& goal, double yaw, const std::string& level, const std::vector<LevelHop>& hops)
{
  goal_.reset(goal, yaw, level, hops);
  pursuit_.clear();
  need_replan_ = true;
  has_plan_time_ = false;
  blocked_ = false;
}

void GoalLoop::hopDone()
{
  goal_.hopDone();
  pursuit_.clear();
  need_replan_ = true;
  blocked_ = false;
}

void GoalLoop::clear()
{
  pursuit_.clear();
  need_replan_ = false;
  blocked_ = false;
}

GoalTick GoalLoop::tick(const Pose2& robot, double now, const PlanFn& plan, size_t obstacle_cells)
{
  GoalTick t;
  if (params_.replan_period > 0.0 && has_plan_time_ && now - last_plan_ > params_.replan_period)
    need_replan_ = true;
  if (need_replan_ && (!blocked_ || now - last_attempt_ >= params_.retry_period))
  {
    last_attempt_ = now;
    t.plan = plan(robot.position(), goal_.target());
    if (t.plan.plan.ok())
    {
      pursuit_.setPath(t.plan.plan.points, true, goal_.targetYaw(robot.yaw));
      need_replan_ = false;
      last_plan_ = now;
      has_plan_time_ = true;
      if (blocked_)
        t.freed_after = now - blocked_since_;
      blocked_ = false;
      ++plans_;
      t.planned = true;
    }
    else
    {
      pursuit_.clear();
      if (obstacle_cells == 0 || t.plan.plan.status == PlanStatus::kNoGrid)
      {
        t.step = GoalStep::kAbort;
        t.message = "no path: " + t.plan.plan.message;
        return t;
      }
      if (!blocked_)
      {
        blocked_ = true;
        blocked_since_ = now;
        t.blocked_started = true;
      }
      if (now - blocked_since_ > params_.blocked_timeout)
      {
        char buf[120];
        std::snprintf(buf, sizeof(buf), "blocked: no path for %.1f s with %zu obstacle cells from the sensors: ",
                      now - blocked_since_, obstacle_cells);
        t.step = GoalStep::kAbort;
        t.message = buf + t.plan.plan.message;
        return t;
      }
      t.step = GoalStep::kWait;
      t.message = t.plan.plan.message;
      return t;
    }
  }
  if (!pursuit_.hasPath())
  {
    t.step = GoalStep::kWait;  // blocked, retrying every retry_period: stand still
    return t;
  }
  t.cmd = pursuit_.compute(robot);
  if (!t.cmd.done)
  {
    t.step = GoalStep::kDrive;
    return t;
  }
  pursuit_.clear();
  t.step = goal_.pendingHop() ? GoalStep::kChangeLevel : GoalStep::kDone;
  return t;
}

}  // namespace nav
}  // namespace osmag
