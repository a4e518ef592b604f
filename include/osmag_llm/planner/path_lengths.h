// Batch path lengths (ROS-free): one start, many goals on the same level, each planned by the hierarchical planner
// (the same core as make_plan). Behind the navigator's osmag/path_lengths service (srv/PathLengths.srv).
#ifndef OSMAG_LLM_PLANNER_PATH_LENGTHS_H
#define OSMAG_LLM_PLANNER_PATH_LENGTHS_H

#include <string>
#include <vector>

#include "osmag_llm/planner/hierarchical_planner.h"

namespace osmag
{
namespace nav
{

struct PathLengths
{
  std::vector<double> lengths;  ///< m along the planned path (the grid path's length), -1 = no path
  std::vector<std::string> notes;  ///< per goal: "" or why it is -1
  size_t expanded = 0;          ///< cells expanded over all goals
  double ms = 0.0;
};

/// Plans start -> each goal. `skip[i]` (when given, same size as goals) marks goals not to plan (length -1, note
/// `skip_note`). Lengths are of the un-shortcut grid path (what a robot following the dense plan drives).
PathLengths pathLengths(HierarchicalPlanner& planner, const Vec2& start, const std::vector<Vec2>& goals,
                        const PlanOptions& opt, const HierarchicalOptions& hopt,
                        const std::vector<bool>* skip = nullptr, const std::string& skip_note = "");

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_PATH_LENGTHS_H
