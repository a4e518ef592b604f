// One-to-many path lengths for `osmag plan --batch` (header-only, used by src/tools/osmag_plan.cpp): one Dijkstra
// from the start over the CostGrid with A*'s moves and step costs (8-connected, a diagonal needs both orthogonal
// neighbours traversable, entering cell c over a step of length L costs L * factor(c)), start and goals snapped to
// the nearest traversable cell within snap_radius as A* does; it stops when every goal cell is settled. Each
// length is the metric length (m) of the least-cost grid path, as A*'s unshortcut `length`. Used for requests with
// many goals (the executive's cost order asks for every remaining candidate at once).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "osmag_llm/planner/astar.h"
#include "osmag_llm/planner/cost_grid.h"

namespace plan_batch
{
/// Lengths (m) from `start` to each goal; -1 with status "no_path" / "goal_invalid" / "start_invalid".
inline std::vector<double> dijkstraLengths(const osmag::nav::CostGrid& grid, const osmag::nav::Vec2& start,
                                           const std::vector<osmag::nav::Vec2>& goals, double snap_radius,
                                           std::vector<std::string>* status)
{
  using osmag::nav::Cell;
  std::vector<double> out(goals.size(), -1.0);
  status->assign(goals.size(), "no_path");
  osmag::nav::AStar snapper(&grid);
  Cell s;
  double moved = 0.0;
  if (!grid.valid() || !snapper.snap(start, snap_radius, &s, &moved))
  {
    status->assign(goals.size(), "start_invalid");
    return out;
  }
  const auto& geo = grid.geometry();
  const int W = geo.width, H = geo.height;
  const size_t n = static_cast<size_t>(W) * static_cast<size_t>(H);
  std::vector<int> goal_cell(goals.size(), -1);
  std::vector<uint8_t> is_goal(n, 0);
  size_t left = 0;
  for (size_t i = 0; i < goals.size(); ++i)
  {
    Cell g;
    if (!snapper.snap(goals[i], snap_radius, &g, &moved))
    {
      (*status)[i] = "goal_invalid";
      continue;
    }
    goal_cell[i] = geo.index(g);
    if (!is_goal[static_cast<size_t>(goal_cell[i])]++)
      ++left;
  }
  std::vector<float> cost(n, std::numeric_limits<float>::infinity()), len(n, 0.0f);
  std::vector<uint8_t> done(n, 0);
  typedef std::pair<float, int> Entry;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int si = geo.index(s);
  cost[static_cast<size_t>(si)] = 0.0f;
  open.push(Entry(0.0f, si));
  const double res = geo.resolution, diag = geo.resolution * std::sqrt(2.0);
  static const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty() && left > 0)
  {
    const Entry e = open.top();
    open.pop();
    const size_t i = static_cast<size_t>(e.second);
    if (done[i])
      continue;
    done[i] = 1;
    if (is_goal[i])
      --left;
    const int x = e.second % W, y = e.second / W;
    for (int k = 0; k < 8; ++k)
    {
      const int nx = x + dx[k], ny = y + dy[k];
      if (nx < 0 || ny < 0 || nx >= W || ny >= H)
        continue;
      const int ni = ny * W + nx;
      if (done[static_cast<size_t>(ni)] || grid.blocked(ni))
        continue;
      if (k >= 4 && (grid.blocked(y * W + nx) || grid.blocked(ny * W + x)))
        continue;
      const double step = k < 4 ? res : diag;
      const float nc = static_cast<float>(e.first + step * grid.factor(ni));
      if (nc < cost[static_cast<size_t>(ni)])
      {
        cost[static_cast<size_t>(ni)] = nc;
        len[static_cast<size_t>(ni)] = static_cast<float>(len[i] + step);
        open.push(Entry(nc, ni));
      }
    }
  }
  for (size_t i = 0; i < goals.size(); ++i)
    if (goal_cell[i] >= 0 && done[static_cast<size_t>(goal_cell[i])])
    {
      out[i] = len[static_cast<size_t>(goal_cell[i])];
      (*status)[i] = "OK";
    }
  return out;
}
}  // namespace plan_batch
