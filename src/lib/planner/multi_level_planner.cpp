#include "osmag_llm/planner/multi_level_planner.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <limits>
#include <map>
#include <queue>
#include <tuple>

namespace osmag
{
namespace nav
{

namespace
{
using Clock = std::chrono::steady_clock;

struct CoarseNode
{
  int door = -1;  ///< door node: the door; connector node: -1
  int area = -1;  ///< connector node: the area
  std::string level;
  Vec2 pos;
};
}  // namespace

bool MultiLevelPlanner::levelRoute(const Vec2& start, const std::string& start_level, const Vec2& goal,
                                   const std::string& goal_level, const MultiLevelOptions& mopt,
                                   std::vector<std::string>* levels, std::vector<int>* via) const
{
  levels->clear();
  via->clear();
  const RouteGraph& G = *graph_;
  auto areaOf = [&](const Vec2& p, const std::string& level) {
    HierarchicalPlanner* hp = planner_for_ ? planner_for_(level) : nullptr;
    if (hp && !hp->labels().labels().empty())
    {
      const int32_t l = hp->labels().labelNear(p, 1.0);
      if (l >= 0)
        return static_cast<int>(l);
    }
    return G.areaAt(p, level);
  };
  const int sa = areaOf(start, start_level), ga = areaOf(goal, goal_level);
  if (sa < 0 || ga < 0)
    return false;

  std::vector<CoarseNode> nodes;
  std::map<std::pair<int, std::string>, int> door_node, conn_node;
  for (size_t d = 0; d < G.doors.size(); ++d)
  {
    const RouteDoor& door = G.doors[d];
    if (door.area_a < 0 || door.area_b < 0)
      continue;
    for (const std::string& L : door.levels)
    {
      HierarchicalPlanner* hp = planner_for_ ? planner_for_(L) : nullptr;
      if (hp && hp->grid() && !hp->doorOpen(static_cast<int>(d)))
        continue;
      door_node[std::make_pair(static_cast<int>(d), L)] = static_cast<int>(nodes.size());
      nodes.push_back(CoarseNode{static_cast<int>(d), -1, L, door.midpoint()});
    }
  }
  for (size_t a = 0; a < G.areas.size(); ++a)
  {
    if (!G.areas[a].isLevelConnector())
      continue;
    if (!mopt.connector_usages.empty())
    {
      std::string u = G.areas[a].usage;
      std::transform(u.begin(), u.end(), u.begin(), [](unsigned char ch) { return std::tolower(ch); });
      if (std::find(mopt.connector_usages.begin(), mopt.connector_usages.end(), u) == mopt.connector_usages.end())
        continue;
    }
    for (const std::string& L : G.areas[a].levels)
    {
      conn_node[std::make_pair(static_cast<int>(a), L)] = static_cast<int>(nodes.size());
      nodes.push_back(CoarseNode{-1, static_cast<int>(a), L, polygonCentroid(G.areas[a].polygon)});
    }
  }
  auto findDoorNode = [&](int d, const std::string& L) {
    for (const auto& kv : door_node)
      if (kv.first.first == d && sameLevel(kv.first.second, L))
        return kv.second;
    return -1;
  };
  auto findConnNode = [&](int a, const std::string& L) {
    for (const auto& kv : conn_node)
      if (kv.first.first == a && sameLevel(kv.first.second, L))
        return kv.second;
    return -1;
  };
  const int n = static_cast<int>(nodes.size());
  const int kGoal = n;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(static_cast<size_t>(n) + 1, inf);
  std::vector<int> prev(static_cast<size_t>(n) + 1, -1);
  using QE = std::pair<double, int>;
  std::priority_queue<QE, std::vector<QE>, std::greater<QE>> pq;
  auto relax = [&](int from, int to, double c) {
    if (c < dist[static_cast<size_t>(to)])
    {
      dist[static_cast<size_t>(to)] = c;
      prev[static_cast<size_t>(to)] = from;
      pq.push(QE(c, to));
    }
  };
  // the moves available inside area X on level L from a point p at cost c
  auto expandArea = [&](int from, int X, const std::string& L, const Vec2& p, double c) {
    for (int d : G.doorsOf(X))
    {
      const int nd = findDoorNode(d, L);
      if (nd >= 0 && nd != from)
        relax(from, nd, c + distance(p, nodes[static_cast<size_t>(nd)].pos));
    }
    const int cn = findConnNode(X, L);
    if (cn >= 0 && cn != from)
      relax(from, cn, c + distance(p, nodes[static_cast<size_t>(cn)].pos));
    if (X == ga && sameLevel(L, goal_level))
      relax(from, kGoal, c + distance(p, goal));
  };
  // start: a virtual node -1
  {
    for (int d : G.doorsOf(sa))
    {
      const int nd = findDoorNode(d, start_level);
      if (nd >= 0)
        relax(-1, nd, distance(start, nodes[static_cast<size_t>(nd)].pos));
    }
    const int cn = findConnNode(sa, start_level);
    if (cn >= 0)
      relax(-1, cn, distance(start, nodes[static_cast<size_t>(cn)].pos));
  }
  while (!pq.empty())
  {
    const QE top = pq.top();
    pq.pop();
    const int u = top.second;
    if (top.first > dist[static_cast<size_t>(u)])
      continue;
    if (u == kGoal)
      break;
    const CoarseNode& nu = nodes[static_cast<size_t>(u)];
    if (nu.door >= 0)
    {
      const RouteDoor& door = G.doors[static_cast<size_t>(nu.door)];
      expandArea(u, door.area_a, nu.level, nu.pos, top.first);
      expandArea(u, door.area_b, nu.level, nu.pos, top.first);
    }
    else
    {
      expandArea(u, nu.area, nu.level, nu.pos, top.first);
      const RouteArea& A = G.areas[static_cast<size_t>(nu.area)];
      for (size_t k = 0; k < A.levels.size(); ++k)
      {
        if (sameLevel(A.levels[k], nu.level))
          continue;
        const int other = findConnNode(nu.area, A.levels[k]);
        if (other < 0)
          continue;
        // cost: level_change_cost per level between them in this area's level list
        size_t ku = 0;
        for (size_t j = 0; j < A.levels.size(); ++j)
          if (sameLevel(A.levels[j], nu.level))
            ku = j;
        const double steps = static_cast<double>(ku > k ? ku - k : k - ku);
        relax(u, other, top.first + mopt.level_change_cost * steps);
      }
    }
  }
  if (!std::isfinite(dist[static_cast<size_t>(kGoal)]))
    return false;
  std::vector<int> seq;
  for (int u = prev[static_cast<size_t>(kGoal)]; u >= 0; u = prev[static_cast<size_t>(u)])
    seq.push_back(u);
  std::reverse(seq.begin(), seq.end());
  levels->push_back(start_level);
  for (size_t i = 1; i < seq.size(); ++i)
  {
    const CoarseNode& a = nodes[static_cast<size_t>(seq[i - 1])];
    const CoarseNode& b = nodes[static_cast<size_t>(seq[i])];
    if (a.door < 0 && b.door < 0 && a.area == b.area && !sameLevel(a.level, b.level))
    {
      via->push_back(a.area);
      levels->push_back(b.level);
    }
  }
  return true;
}

MultiLevelResult MultiLevelPlanner::plan(const Vec2& start, const std::string& start_level, const Vec2& goal,
                                         const std::string& goal_level, const PlanOptions& opt,
                                         const HierarchicalOptions& hopt, const MultiLevelOptions& mopt)
{
  const auto t0 = Clock::now();
  MultiLevelResult out;
  auto finish = [&]() {
    out.ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    return out;
  };
  std::vector<std::string> levels;
  std::vector<int> via;
  if (sameLevel(start_level, goal_level))
  {
    levels.push_back(start_level);
  }
  else
  {
    if (!mopt.can_change_level)
    {
      out.status = PlanStatus::kOtherLevel;
      out.message = "the goal is on level " + goal_level + " but the robot is on level " + start_level +
                    " and cannot change level (can_change_level is false)";
      return finish();
    }
    if (!graph_ || !levelRoute(start, start_level, goal, goal_level, mopt, &levels, &via))
    {
      out.status = PlanStatus::kNoPath;
      out.message = "no stairs or elevator route from level " + start_level + " to level " + goal_level;
      return finish();
    }
  }
  Vec2 from = start;
  for (size_t i = 0; i < levels.size(); ++i)
  {
    HierarchicalPlanner* hp = planner_for_ ? planner_for_(levels[i]) : nullptr;
    if (!hp || !hp->grid())
    {
      out.status = PlanStatus::kNoGrid;
      out.message = "no grid for level " + levels[i];
      return finish();
    }
    LevelLeg leg;
    leg.level = levels[i];
    leg.from = from;
    if (i + 1 < levels.size())
    {
      leg.via_area = via[i];
      leg.next_level = levels[i + 1];
      if (!hp->pointInArea(via[i], &leg.to))
      {
        out.status = PlanStatus::kNoPath;
        out.message = "the " + graph_->areas[static_cast<size_t>(via[i])].label() +
                      " has no traversable cell on level " +
                      levels[i];
        return finish();
      }
    }
    else
    {
      leg.to = goal;
    }
    leg.result = hp->plan(leg.from, leg.to, opt, hopt);
    if (!leg.result.plan.ok())
    {
      out.status = leg.result.plan.status;
      out.message = (levels.size() > 1 ? "level " + levels[i] + ": " : std::string()) + leg.result.plan.message;
      out.legs.push_back(leg);
      return finish();
    }
    out.length += leg.result.plan.length;
    if (i + 1 < levels.size())
    {
      HierarchicalPlanner* next = planner_for_ ? planner_for_(levels[i + 1]) : nullptr;
      if (!next || !next->grid())
      {
        out.status = PlanStatus::kNoGrid;
        out.message = "no grid for level " + levels[i + 1];
        out.legs.push_back(leg);
        return finish();
      }
      if (!next->pointInArea(via[i], &from))
      {
        out.status = PlanStatus::kNoPath;
        out.message = "the " + graph_->areas[static_cast<size_t>(via[i])].label() +
                      " has no traversable cell on level " + levels[i + 1];
        out.legs.push_back(leg);
        return finish();
      }
    }
    out.legs.push_back(leg);
  }
  out.status = PlanStatus::kOk;
  return finish();
}

}  // namespace nav
}  // namespace osmag
