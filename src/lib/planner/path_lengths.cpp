#include "osmag_llm/planner/path_lengths.h"

#include <chrono>

namespace osmag
{
namespace nav
{

PathLengths pathLengths(HierarchicalPlanner& planner, const Vec2& start, const std::vector<Vec2>& goals,
                        const PlanOptions& opt, const HierarchicalOptions& hopt, const std::vector<bool>* skip,
                        const std::string& skip_note)
{
  const auto t0 = std::chrono::steady_clock::now();
  PathLengths out;
  out.lengths.assign(goals.size(), -1.0);
  out.notes.assign(goals.size(), std::string());
  PlanOptions o = opt;
  o.shortcut = false;  // the length of the dense path
  for (size_t i = 0; i < goals.size(); ++i)
  {
    if (skip && i < skip->size() && (*skip)[i])
    {
      out.notes[i] = skip_note;
      continue;
    }
    const HierarchicalResult r = planner.plan(start, goals[i], o, hopt);
    out.expanded += r.expanded_total;
    if (r.plan.ok())
      out.lengths[i] = r.plan.grid_length + r.plan.start_snap + r.plan.goal_snap;
    else
      out.notes[i] = r.plan.message;
  }
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace nav
}  // namespace osmag
