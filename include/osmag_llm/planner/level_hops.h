// Multi-level goals of the navigator (ROS-free): which level connectors a goal on another level needs, and the
// sequence the navigator executes: drive to the connector on the current level, ChangeLevel, continue on the next.
// A level connector is a RouteArea::isLevelConnector() whose osmAG:area_usage is allowed
// (MultiLevelOptions::connector_usages; the navigator's ~level_change_areas, elevators only by default).
// A goal's level travels in its frame id: "osmag@2" = the pose is in frame "osmag", on level "2" (docs/navigation.md).
#ifndef OSMAG_LLM_PLANNER_LEVEL_HOPS_H
#define OSMAG_LLM_PLANNER_LEVEL_HOPS_H

#include <string>
#include <vector>

#include "osmag_llm/planner/multi_level_planner.h"
#include "osmag_llm/planner/route_graph.h"

namespace osmag
{
namespace nav
{

/// One level change: ride `area` (index into the graph) from `from_level` to `to_level`, entered at `entry`.
struct LevelHop
{
  int area = -1;
  std::string area_id;     ///< OSM way id (the ChangeLevel goal's connector_area_id)
  std::string area_label;  ///< "name (way id)"
  std::string from_level, to_level;
  Vec2 entry;              ///< a point inside the connector (where the robot drives before the ride)
};

struct LevelHopPlan
{
  bool ok = false;
  std::string message;          ///< why not, naming the levels and the allowed usages
  std::vector<LevelHop> hops;   ///< empty when the goal is on the start level
};

/// "osmag@2" -> frame "osmag", level "2"; without '@' the frame is `frame_id` and the level "". A bad suffix
/// ("osmag@", "@2") returns false with `*err` naming it.
bool splitGoalFrame(const std::string& frame_id, std::string* frame, std::string* level, std::string* err);

/// Lower-case usages; empty strings dropped.
std::vector<std::string> normalizedUsages(const std::vector<std::string>& usages);

/// A point strictly inside the polygon (the centroid when inside, else the centroid of a fan triangle inside it).
Vec2 insidePoint(const std::vector<Vec2>& poly);

/// The level connectors from (start, start_level) to (goal, goal_level) over the passage graph.
LevelHopPlan planLevelHops(const RouteGraph& graph, const Vec2& start, const std::string& start_level,
                           const Vec2& goal, const std::string& goal_level, const MultiLevelOptions& mopt);

/// The execution state of one multi-level goal: the legs' targets in order and the hop pending after each.
class MultiLevelGoal
{
public:
  void reset(const Vec2& goal, double goal_yaw, const std::string& goal_level, const std::vector<LevelHop>& hops)
  {
    goal_ = goal;
    goal_yaw_ = goal_yaw;
    goal_level_ = goal_level;
    hops_ = hops;
    next_ = 0;
  }
  /// The hop to ride at the end of the current leg; nullptr on the last leg.
  const LevelHop* pendingHop() const { return next_ < hops_.size() ? &hops_[next_] : nullptr; }
  /// The current leg's target: the pending hop's entry, else the goal.
  Vec2 target() const { return pendingHop() ? pendingHop()->entry : goal_; }
  /// The heading wanted at the current target: the goal's on the last leg, `here_yaw` (keep it) at a connector.
  double targetYaw(double here_yaw) const { return pendingHop() ? here_yaw : goal_yaw_; }
  /// The level the current leg is driven on ("" = the goal's when no hop).
  const std::string& legLevel() const { return pendingHop() ? pendingHop()->from_level : goal_level_; }
  /// The pending hop was ridden: the next leg starts.
  void hopDone()
  {
    if (next_ < hops_.size())
      ++next_;
  }
  size_t hopsLeft() const { return hops_.size() - next_; }
  size_t hopCount() const { return hops_.size(); }
  const std::string& goalLevel() const { return goal_level_; }

private:
  Vec2 goal_;
  double goal_yaw_ = 0.0;
  std::string goal_level_;
  std::vector<LevelHop> hops_;
  size_t next_ = 0;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_LEVEL_HOPS_H
