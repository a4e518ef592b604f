// The navigator's goal loop (ROS-free): one tick per control period decides between planning, driving (pure
// pursuit), waiting for a blocked path to clear, riding a level connector, arriving and aborting. The replan policy:
// plan when asked (new goal, new grid, the path crossed a new obstacle) and every `replan_period` s (0 = never);
// while no path exists, retry every `retry_period` s, abort after `blocked_timeout` s when sensor obstacles are in
// the grid, at once when there are none (the map itself has no path). osmag_navigator runs it under its grid lock.
#ifndef OSMAG_LLM_PLANNER_GOAL_LOOP_H
#define OSMAG_LLM_PLANNER_GOAL_LOOP_H

#include <functional>
#include <string>
#include <vector>

#include "osmag_llm/planner/hierarchical_planner.h"
#include "osmag_llm/planner/level_hops.h"
#include "osmag_llm/planner/pure_pursuit.h"

namespace osmag
{
namespace nav
{

struct GoalLoopParams
{
  double replan_period = 0.0;    ///< s, 0 = replan only when asked
  double blocked_timeout = 5.0;  ///< s without a path (sensor obstacles present) before the goal is aborted
  double retry_period = 0.5;     ///< s between plan attempts while blocked
};

enum class GoalStep
{
  kDrive,        ///< publish `cmd`
  kWait,         ///< stand still (no path yet, retrying)
  kChangeLevel,  ///< at the pending hop's connector: ride it, then hopDone()
  kDone,         ///< the goal is reached
  kAbort         ///< `message` says why
};

struct GoalTick
{
  GoalStep step = GoalStep::kWait;
  PursuitCommand cmd;
  std::string message;
  bool planned = false;          ///< a new path was planned this tick (`plan` holds it)
  HierarchicalResult plan;       ///< the plan attempt of this tick (when one was made)
  bool blocked_started = false;  ///< the first failed attempt of a blocked period
  double freed_after = -1.0;     ///< s the path was blocked before this plan (-1: it was not)
};

class GoalLoop
{
public:
  /// Plans from `from` to `to` on the current grid.
  using PlanFn = std::function<HierarchicalResult(const Vec2& from, const Vec2& to)>;

  void setParams(const GoalLoopParams& p) { params_ = p; }
  const GoalLoopParams& params() const { return params_; }
  PurePursuit& pursuit() { return pursuit_; }
  const PurePursuit& pursuit() const { return pursuit_; }
  const MultiLevelGoal& goal() const { return goal_; }

  /// A new goal (replacing any): `hops` are its level changes (empty on the current level).
  void start(const Vec2& goal, double yaw, const std::string& level, const std::vector<LevelHop>& hops);
  /// Plan again at the next tick (new grid, the path crossed a new obstacle).
  void requestReplan() { need_replan_ = true; }
  bool replanRequested() const { return need_replan_; }
  /// The pending hop was ridden: the next leg is planned at the next tick.
  void hopDone();
  /// No goal: forget the path.
  void clear();
  int plans() const { return plans_; }

  /// One control period at time `now` (s): `obstacle_cells` is the number of sensor obstacle cells in the grid.
  GoalTick tick(const Pose2& robot, double now, const PlanFn& plan, size_t obstacle_cells);

private:
  GoalLoopParams params_;
  PurePursuit pursuit_;
  MultiLevelGoal goal_;
  bool need_replan_ = false;
  bool has_plan_time_ = false, blocked_ = false;
  double last_plan_ = 0.0, last_attempt_ = 0.0, blocked_since_ = 0.0;
  int plans_ = 0;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_GOAL_LOOP_H
