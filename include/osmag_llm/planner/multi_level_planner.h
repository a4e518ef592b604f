// Routes across levels (ROS-free): a coarse Dijkstra over (door, level) and (stairs/elevator area, level) vertices
// finds the level-changing areas to use; each level's leg is then planned by that level's HierarchicalPlanner.
// A level-changing area is one with osmAG:area_usage stairs / elevator on two or more levels
// (RouteArea::isLevelConnector); a leg ends at a traversable point of it on one level and the next leg starts from
// one on the other. A robot that cannot change level (can_change_level false) gets PlanStatus::kOtherLevel.
#ifndef OSMAG_LLM_PLANNER_MULTI_LEVEL_PLANNER_H
#define OSMAG_LLM_PLANNER_MULTI_LEVEL_PLANNER_H

#include <functional>
#include <string>
#include <vector>

#include "osmag_llm/planner/hierarchical_planner.h"

namespace osmag
{
namespace nav
{

struct MultiLevelOptions
{
  bool can_change_level = true;
  double level_change_cost = 10.0;  ///< m-equivalent added per level changed in a stairs / elevator area
  /// osmAG:area_usage values (lower-case) a level change may use; empty = every stairs / elevator area.
  std::vector<std::string> connector_usages;
};

struct LevelLeg
{
  std::string level;
  Vec2 from, to;
  int via_area = -1;        ///< the stairs / elevator area this leg ends in to change level (-1 for the last leg)
  std::string next_level;   ///< the level the next leg is on ("" for the last leg)
  HierarchicalResult result;
};

struct MultiLevelResult
{
  PlanStatus status = PlanStatus::kNoPath;
  std::string message;
  std::vector<LevelLeg> legs;   ///< one per level visited, in order
  double length = 0.0;          ///< sum of the legs' lengths (m)
  double ms = 0.0;
  bool ok() const { return status == PlanStatus::kOk; }
};

class MultiLevelPlanner
{
public:
  /// `planner_for(level)` gives the planner of a level (bound to its grid) or nullptr when that level has none.
  using PlannerProvider = std::function<HierarchicalPlanner*(const std::string& level)>;

  MultiLevelPlanner(const RouteGraph* graph, PlannerProvider planner_for)
    : graph_(graph), planner_for_(std::move(planner_for))
  {
  }

  MultiLevelResult plan(const Vec2& start, const std::string& start_level, const Vec2& goal,
                        const std::string& goal_level, const PlanOptions& opt = PlanOptions(),
                        const HierarchicalOptions& hopt = HierarchicalOptions(),
                        const MultiLevelOptions& mopt = MultiLevelOptions());

  /// The coarse sequence of (level, level-changing area) hops from start to goal; empty when none. Each element
  /// is the area used to leave `levels[i]` for `levels[i+1]`.
  bool levelRoute(const Vec2& start, const std::string& start_level, const Vec2& goal, const std::string& goal_level,
                  const MultiLevelOptions& mopt, std::vector<std::string>* levels, std::vector<int>* via) const;

private:
  const RouteGraph* graph_;
  PlannerProvider planner_for_;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_MULTI_LEVEL_PLANNER_H
