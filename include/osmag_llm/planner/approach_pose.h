// Approach poses for semantic nodes (ROS-free). Object nodes are centroids of things (on tables, in shelves), not
// goals: the robot should stop at a free spot near the object, in the same room, with nothing between it and the
// object, facing it. Viewpoint nodes are camera poses recorded while mapping: their own pose when it is free.
//
// Object (or a viewpoint whose pose is not usable): candidate positions on rings around the target, every grid
// cell's width from min_distance to max_distance, checked in order of |r - preferred_distance| (+ clearance_weight
// * cost level / 254, so open space wins over squeezing next to a wall). A candidate must be
//   * traversable in the CostGrid (not within robot_radius of an obstacle),
//   * in the target's area (the AreaLabels of the cell is the target's room) when require_same_area,
//   * in the same connected free region as the reference (the robot when given, else the doors of the area, else
//     the largest free region touching the area), so it is reachable,
//   * in line of sight: the segment to the target, except its last target_clearance metres, crosses no area outline
//     of the level (walls, from the map's polygons) and no occupied grid cell (furniture, overlay obstacles) other
//     than the object's support: the occupied cells connected to those within target_clearance of the target, up
//     to support_radius from it (the table or shelf the object stands on, which the camera looks over).
// The pose faces the target. A viewpoint whose own cell fails the first three tests is moved to the nearest cell
// that passes them (within max_distance), keeping its heading.
#ifndef OSMAG_LLM_PLANNER_APPROACH_POSE_H
#define OSMAG_LLM_PLANNER_APPROACH_POSE_H

#include <cstdint>
#include <string>
#include <vector>

#include "osmag_llm/planner/cost_grid.h"
#include "osmag_llm/planner/route_graph.h"

namespace osmag
{
namespace nav
{

struct ApproachParams
{
  double min_distance = 0.6;        ///< m, robot centre to target
  double max_distance = 1.5;
  double preferred_distance = 1.0;
  double target_clearance = 0.35;   ///< m around the target ignored by the line-of-sight test
  double support_radius = 1.0;      ///< m: how far the object's support (table, shelf) may extend
  double clearance_weight = 0.5;    ///< score weight of the cost level (0..1) against metres off preferred_distance
  bool require_same_area = true;
  bool viewpoint_own_pose = true;   ///< viewpoints: their own pose when usable
};

struct ApproachResult
{
  bool ok = false;
  std::string message;      ///< why it failed, or what was adjusted ("viewpoint moved 0.20 m")
  Vec2 position;
  double yaw = 0.0;         ///< rad, CCW from +x of the grid frame
  double distance = 0.0;    ///< m to the target
  int area = -1;            ///< area index of the pose
  bool from_viewpoint = false;
  int candidates = 0;       ///< candidate cells looked at
};

class ApproachPlanner
{
public:
  ApproachPlanner() = default;
  /// `labels` and `graph` may be null (no same-area test, no door reference).
  ApproachPlanner(const CostGrid* grid, const AreaLabels* labels, const RouteGraph* graph)
  {
    bind(grid, labels, graph);
  }
  void bind(const CostGrid* grid, const AreaLabels* labels, const RouteGraph* graph);
  /// Recomputes the connected free regions (after the grid or its overlay changed). Called by bind().
  void refresh();

  /// The approach pose of a semantic target (`target.area` = its room; -1: the area at its position).
  /// `robot` (optional): reachability is judged from there.
  ApproachResult approach(const SemanticTarget& target, const ApproachParams& params,
                          const Vec2* robot = nullptr) const;
  /// The approach pose of an arbitrary point of area `area` (-1: the area at the point).
  ApproachResult approachPoint(const Vec2& target, int area, const ApproachParams& params,
                               const Vec2* robot = nullptr) const;

  /// The line-of-sight test of the candidates (see above).
  bool lineOfSight(const Vec2& from, const Vec2& target, const ApproachParams& params) const;
  /// Free region id of a cell (-1 blocked); regions are 8-connected like A*'s moves.
  int32_t region(int index) const { return region_.empty() ? -1 : region_[static_cast<size_t>(index)]; }

private:
  int32_t referenceRegion(int area, const Vec2* robot) const;
  /// Occupied cells of the target's support (sorted indices).
  std::vector<int> support(const Vec2& target, const ApproachParams& params) const;
  bool lineOfSight(const Vec2& from, const Vec2& target, const ApproachParams& params,
                   const std::vector<int>& support) const;
  bool crossesOutline(const Vec2& from, const Vec2& target, double clearance) const;

  const CostGrid* grid_ = nullptr;
  const AreaLabels* labels_ = nullptr;
  const RouteGraph* graph_ = nullptr;
  std::vector<int32_t> region_;
  std::vector<size_t> region_size_;
};

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_APPROACH_POSE_H
