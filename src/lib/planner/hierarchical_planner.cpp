#include "osmag_llm/planner/hierarchical_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>

#include "osmag_llm/planner/door_fields.h"
#include "route_heuristic.h"

namespace osmag
{
namespace nav
{

namespace
{
using Clock = std::chrono::steady_clock;
/// Largest goal area (coarse cells) that gets a per-plan cost field from the goal.
const size_t kGoalFieldCells = 40000;
double msSince(Clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

void HierarchicalPlanner::setLevel(const RouteGraph* graph, const std::string& level, const CostGrid* grid,
                                   DoorMetric metric)
{
  graph_ = graph;
  level_ = level;
  grid_ = grid;
  metric_ = metric;
  astar_.setGrid(grid);
  relabel();
}

void HierarchicalPlanner::setGrid(const CostGrid* grid)
{
  graph_ = nullptr;
  grid_ = grid;
  astar_.setGrid(grid);
  labels_ = AreaLabels();
}

void HierarchicalPlanner::relabel()
{
  const auto t0 = Clock::now();
  area_doors_.clear();
  convex_.clear();
  if (graph_ && grid_ && grid_->valid())
  {
    labels_.build(*graph_, level_, grid_->geometry());
    area_doors_.resize(graph_->areas.size());
    convex_.assign(graph_->areas.size(), 0);
    for (size_t a = 0; a < graph_->areas.size(); ++a)
    {
      area_doors_[a] = graph_->doorsOf(static_cast<int>(a), level_);
      // about convex: within 5 % of its convex hull's area (a structure's cells are what its rooms leave of it:
      // not convex whatever its outline)
      convex_[a] = graph_->areas[a].hull_fill >= 0.95 && !graph_->areas[a].isStructure();
    }
  }
  else
  {
    labels_ = AreaLabels();
  }
  fields_.bind(graph_, level_, grid_, &labels_, coarse_resolution_);
  setup_ms_ = msSince(t0);
}

double HierarchicalPlanner::doorCost(int area, int d1, int d2) const
{
  if (d1 == d2)
    return 0.0;
  if (metric_ == DoorMetric::kGrid && area >= 0 && static_cast<size_t>(area) < area_doors_.size())
    return fields_.doorCost(area, d1, d2);
  const RouteGraph& G = *graph_;
  return distance(G.doors[static_cast<size_t>(d1)].midpoint(), G.doors[static_cast<size_t>(d2)].midpoint());
}

size_t HierarchicalPlanner::invalidate(const CellWindow& window)
{
  return fields_.invalidate(window);
}

bool HierarchicalPlanner::doorOpen(int d) const
{
  if (!graph_ || !grid_ || !grid_->valid())
    return false;
  const RouteDoor& door = graph_->doors[static_cast<size_t>(d)];
  if (!onLevel(door.levels, level_))
    return false;
  const GridGeometry& g = grid_->geometry();
  const double len = door.width();
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * g.resolution))));
  for (int i = 0; i <= n; ++i)
  {
    const double t = static_cast<double>(i) / n;
    const Cell c = g.worldToCell(Vec2(door.a.x + t * (door.b.x - door.a.x), door.a.y + t * (door.b.y - door.a.y)));
    if (g.contains(c) && !grid_->blocked(g.index(c)))
      return true;
  }
  return false;
}

CoarseRoute HierarchicalPlanner::coarseRoute(const Vec2& start, int sa, const Vec2& goal, int ga, double slack) const
{
  CoarseRoute route;
  if (!graph_ || sa < 0 || ga < 0)
    return route;
  const RouteGraph& G = *graph_;
  const size_t nd = G.doors.size();
  // state 2*d + side: door d crossed into area_a (side 0) or area_b (side 1)
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> fwd(2 * nd, inf), bwd(2 * nd, inf);
  std::vector<int> hops(2 * nd, -1);
  std::vector<int> prev(2 * nd, -1);
  std::vector<signed char> open_cache(nd, -1);
  auto isOpen = [&](int d) {
    signed char& c = open_cache[static_cast<size_t>(d)];
    if (c < 0)
      c = doorOpen(d) ? 1 : 0;
    return c == 1;
  };
  auto entered = [&](int s) {
    const RouteDoor& door = G.doors[static_cast<size_t>(s / 2)];
    return (s % 2) ? door.area_b : door.area_a;
  };
  auto stateInto = [&](int d, int from_area) {  // crossing door d out of from_area
    return 2 * d + (G.doors[static_cast<size_t>(d)].area_a == from_area ? 1 : 0);
  };
  auto segDist = [&](const Vec2& p, int d) {
    const RouteDoor& door = G.doors[static_cast<size_t>(d)];
    return pointSegmentDistance(p, door.a, door.b);
  };
  using QE = std::pair<double, int>;
  const bool need_all = slack > 0.0;
  // the legs inside the start and goal areas: the doors' fields at the start / goal (kGrid), else the straight line
  const DoorFields::Area* sar = nullptr;
  const DoorFields::Area* gar = nullptr;
  int sl = -1, gl = -1;
  if (metric_ == DoorMetric::kGrid && !area_doors_.empty())
  {
    sar = fields_.area(sa);
    gar = fields_.area(ga);
    sl = sar ? fields_.localNear(*sar, start) : -1;
    gl = gar ? fields_.localNear(*gar, goal) : -1;
    // the goal's own field guides the search in the goal area, when that area is not too large for a per-plan
    // Dijkstra (else the octile distance does)
    if (gl >= 0 && need_all && gar->cells() <= kGoalFieldCells)
      route.goal_field = fields_.fieldFrom(ga, goal);
  }
  auto legOf = [&](const DoorFields::Area* ar, int l, int d, const Vec2& p) {
    if (!ar || l < 0)
      return segDist(p, d);
    const int slot = ar->slot(d);
    return slot < 0 ? inf : static_cast<double>(ar->fields[static_cast<size_t>(slot) * ar->cells() + l]);
  };
  auto startLeg = [&](int d) { return legOf(sar, sl, d, start); };
  auto goalLeg = [&](int d) { return legOf(gar, gl, d, goal); };

  // forward from the start
  double best = sa == ga ? distance(start, goal) : inf;
  if (sa == ga && !route.goal_field.empty() && sl >= 0 && std::isfinite(route.goal_field[static_cast<size_t>(sl)]))
    best = route.goal_field[static_cast<size_t>(sl)];
  int best_state = -1;
  {
    std::priority_queue<QE, std::vector<QE>, std::greater<QE>> pq;
    for (int d : area_doors_.empty() ? G.doorsOf(sa, level_) : area_doors_[static_cast<size_t>(sa)])
    {
      if (!isOpen(d))
        continue;
      const int s = stateInto(d, sa);
      const double c = startLeg(d);
      if (!std::isfinite(c))
        continue;
      if (c < fwd[static_cast<size_t>(s)])
      {
        fwd[static_cast<size_t>(s)] = c;
        pq.push(QE(c + segDist(goal, d), s));
      }
    }
    // A* over the door states (the straight line to the goal is a lower bound): areas are computed only when the
    // search enters them, and states beyond the slack are never expanded
    while (!pq.empty())
    {
      const QE top = pq.top();
      pq.pop();
      const int s = top.second;
      const int d = s / 2;
      const double gs = fwd[static_cast<size_t>(s)];
      if (top.first > gs + segDist(goal, d) + 1e-9)
        continue;
      if (top.first >= best * (need_all ? 1.0 + slack : 1.0) + 1e-9)
        break;
      const int Y = entered(s);
      if (Y == ga)
      {
        const double c = gs + goalLeg(d);
        if (c < best)
        {
          best = c;
          best_state = s;
        }
      }
      for (int d2 : area_doors_.empty() ? G.doorsOf(Y, level_) : area_doors_[static_cast<size_t>(Y)])
      {
        if (d2 == d || !isOpen(d2))
          continue;
        const double dc = doorCost(Y, d, d2);
        if (!std::isfinite(dc))
          continue;
        const int s2 = stateInto(d2, Y);
        const double c = gs + dc;
        if (c < fwd[static_cast<size_t>(s2)])
        {
          fwd[static_cast<size_t>(s2)] = c;
          prev[static_cast<size_t>(s2)] = s;
          pq.push(QE(c + segDist(goal, d2), s2));
        }
      }
    }
  }
  if (!std::isfinite(best))
    return route;
  route.ok = true;
  route.length = best;
  route.areas.push_back(sa);
  if (best_state >= 0)
  {
    std::vector<int> states;
    for (int s = best_state; s >= 0; s = prev[static_cast<size_t>(s)])
      states.push_back(s);
    std::reverse(states.begin(), states.end());
    for (int s : states)
    {
      route.doors.push_back(s / 2);
      route.areas.push_back(entered(s));
    }
  }
  std::vector<uint8_t> in(G.areas.size(), 0);
  for (int a : route.areas)
    in[static_cast<size_t>(a)] = 1;
  if (need_all)
  {
    // backward from the goal: bwd(s) = cost from having crossed into entered(s) to the goal
    std::priority_queue<QE, std::vector<QE>, std::greater<QE>> pq;
    for (int d : area_doors_.empty() ? G.doorsOf(ga, level_) : area_doors_[static_cast<size_t>(ga)])
    {
      if (!isOpen(d))
        continue;
      const int s = 2 * d + (G.doors[static_cast<size_t>(d)].area_b == ga ? 1 : 0);
      const double c = goalLeg(d);
      if (!std::isfinite(c))
        continue;
      if (c < bwd[static_cast<size_t>(s)])
      {
        bwd[static_cast<size_t>(s)] = c;
        hops[static_cast<size_t>(s)] = 1;
        pq.push(QE(c + segDist(start, d), s));
      }
    }
    const double limit = (1.0 + slack) * best + 1e-9;
    while (!pq.empty())
    {
      const QE top = pq.top();
      pq.pop();
      const int s = top.second;
      const int d = s / 2;
      const double gs = bwd[static_cast<size_t>(s)];
      if (top.first > gs + segDist(start, d) + 1e-9)
        continue;
      if (top.first > limit)
        break;
      const int Z = G.doors[static_cast<size_t>(d)].other(entered(s));  // the area before crossing d
      if (Z < 0)
        continue;
      for (int d0 : area_doors_.empty() ? G.doorsOf(Z, level_) : area_doors_[static_cast<size_t>(Z)])
      {
        if (d0 == d || !isOpen(d0))
          continue;
        const double dc = doorCost(Z, d0, d);
        if (!std::isfinite(dc))
          continue;
        const int s0 = 2 * d0 + (G.doors[static_cast<size_t>(d0)].area_b == Z ? 1 : 0);  // crossed into Z
        const double c = gs + dc;
        if (c < bwd[static_cast<size_t>(s0)])
        {
          bwd[static_cast<size_t>(s0)] = c;
          hops[static_cast<size_t>(s0)] = hops[static_cast<size_t>(s)] + 1;
          pq.push(QE(c + segDist(start, d0), s0));
        }
      }
    }
    route.near_optimal.assign(2 * nd, 0);
    for (size_t s = 0; s < 2 * nd; ++s)
    {
      if (fwd[s] + bwd[s] > limit)
        continue;
      route.near_optimal[s] = 1;
      const RouteDoor& door = G.doors[s / 2];
      in[static_cast<size_t>(door.area_a)] = 1;
      in[static_cast<size_t>(door.area_b)] = 1;
    }
    route.to_goal.swap(bwd);
    route.to_goal_doors.swap(hops);
  }
  for (size_t a = 0; a < in.size(); ++a)
    if (in[a])
      route.corridor.push_back(static_cast<int>(a));
  return route;
}

bool HierarchicalPlanner::pointInArea(int a, Vec2* out) const
{
  if (!graph_ || !grid_ || !grid_->valid() || a < 0)
    return false;
  const RouteArea& area = graph_->areas[static_cast<size_t>(a)];
  const GridGeometry& g = grid_->geometry();
  const Vec2 c = polygonCentroid(area.polygon);
  const Cell lo = g.worldToCell(Vec2(area.min_x, area.min_y)), hi = g.worldToCell(Vec2(area.max_x, area.max_y));
  double best = std::numeric_limits<double>::infinity();
  for (int y = std::max(0, lo.y); y <= std::min(g.height - 1, hi.y); ++y)
    for (int x = std::max(0, lo.x); x <= std::min(g.width - 1, hi.x); ++x)
    {
      const int i = g.index(x, y);
      if (labels_.at(i) != a || grid_->blocked(i))
        continue;
      const double d = distance(g.cellCentre(Cell(x, y)), c);
      if (d < best)
      {
        best = d;
        *out = g.cellCentre(Cell(x, y));
      }
    }
  return std::isfinite(best);
}

HierarchicalResult HierarchicalPlanner::plan(const Vec2& start, const Vec2& goal, const PlanOptions& opt,
                                             const HierarchicalOptions& hopt)
{
  const size_t n0 = fields_.computedAreas();
  const double ms0 = fields_.computeMs();
  HierarchicalResult hr = planImpl(start, goal, opt, hopt);
  hr.areas_computed = fields_.computedAreas() - n0;
  hr.areas_ms = fields_.computeMs() - ms0;
  return hr;
}

HierarchicalResult HierarchicalPlanner::planImpl(const Vec2& start, const Vec2& goal, const PlanOptions& opt,
                                                 const HierarchicalOptions& hopt)
{
  const auto t0 = Clock::now();
  HierarchicalResult hr;
  if (!hopt.enabled || !graph_ || labels_.labels().empty())
  {
    hr.mode = "full";
    hr.plan = astar_.plan(start, goal, opt);
    hr.expanded_total = hr.plan.expanded;
    hr.total_ms = msSince(t0);
    return hr;
  }
  const RouteGraph& G = *graph_;
  hr.start_area = labels_.labelNear(start, hopt.area_snap);
  hr.goal_area = labels_.labelNear(goal, hopt.area_snap);
  if (hr.start_area < 0 || hr.goal_area < 0)
  {
    hr.mode = "full_no_area";
    hr.note = hr.start_area < 0 ? "the start is in no area of this level" : "the goal is in no area of this level";
    hr.plan = astar_.plan(start, goal, opt);
    hr.expanded_total = hr.plan.expanded;
    hr.total_ms = msSince(t0);
    return hr;
  }
  const auto tc = Clock::now();
  hr.route = coarseRoute(start, hr.start_area, goal, hr.goal_area, hopt.route_slack);
  hr.coarse_ms = msSince(tc);
  if (hr.route.ok)
  {
    AreaFilter filter;
    filter.labels = &labels_.labels();
    filter.allowed.assign(G.areas.size(), 0);
    for (int a : hr.route.corridor)
      filter.allowed[static_cast<size_t>(a)] = 1;
    for (int k = 0; k < hopt.corridor_expand; ++k)
    {
      const std::vector<uint8_t> cur = filter.allowed;
      for (size_t a = 0; a < cur.size(); ++a)
        if (cur[a])
          for (int d : G.doorsOf(static_cast<int>(a), level_))
          {
            const int o = G.doors[static_cast<size_t>(d)].other(static_cast<int>(a));
            if (o >= 0)
              filter.allowed[static_cast<size_t>(o)] = 1;
          }
    }
    std::unique_ptr<RouteHeuristic> heur;
    if (hopt.route_heuristic && metric_ == DoorMetric::kGrid && !hr.route.to_goal.empty())
    {
      // allowance per door crossed for the coarse grid's discretisation, so the estimate stays about a lower bound
      const double per_door = fields_.coarseResolution() * hopt.field_allowance;
      heur.reset(new RouteHeuristic(&fields_, labels_.labels(), G.areas.size(), per_door, hopt.field_scale,
                                    hopt.chain_fields, convex_, hopt.chain_dijkstra_cells));
      const double cres = fields_.coarseResolution();
      const GridGeometry& g = grid_->geometry();
      const DoorFields::Area* gar = fields_.area(hr.goal_area);  // before goalEstimate, which reads it
      heur->setGoal(hr.goal_area, gar, (goal.x - g.origin_x) / cres, (goal.y - g.origin_y) / cres,
                    goalEstimate(hr, goal));
      addRouteAreas(hr, filter, heur.get());
    }
    PlanOptions ropt = opt;
    ropt.heuristic_weight = opt.heuristic_weight * std::max(1.0, hopt.heuristic_weight);
    ropt.reopen = hopt.reopen;
    hr.plan = astar_.plan(start, goal, ropt, &filter, heur.get());
    hr.expanded_total = hr.plan.expanded;
    if (hr.plan.ok() || !hopt.fallback)
    {
      hr.mode = hr.route.areas.size() == 1 ? "same_area" : "route";
      hr.total_ms = msSince(t0);
      return hr;
    }
    hr.note = "the route's areas have no path (" + hr.plan.message + ")";
  }
  else
  {
    hr.note = "no open door route from " + G.areas[static_cast<size_t>(hr.start_area)].label() + " to " +
              G.areas[static_cast<size_t>(hr.goal_area)].label();
    if (!hopt.fallback)
    {
      hr.mode = "route";
      hr.plan = PlanResult();
      hr.plan.status = PlanStatus::kNoPath;
      hr.plan.message = hr.note;
      hr.total_ms = msSince(t0);
      return hr;
    }
  }
  hr.mode = "fallback";
  const size_t before = hr.expanded_total;
  hr.plan = astar_.plan(start, goal, opt);
  hr.expanded_total = before + hr.plan.expanded;
  hr.total_ms = msSince(t0);
  return hr;
}

std::vector<float> HierarchicalPlanner::goalEstimate(const HierarchicalResult& hr, const Vec2& goal) const
{
  if (!hr.route.goal_field.empty())
    return hr.route.goal_field;
  const DoorFields::Area* gar = fields_.cached(hr.goal_area);
  if (!gar || gar->cells() == 0 || gar->doors.empty())
    return std::vector<float>();
  // a goal area too large for a per-plan field: its doors as landmarks (ALT), |f_d(cell) - f_d(goal)| <= the
  // cost between them for every door field f_d
  const Cell gc = grid_->geometry().worldToCell(goal);
  const int gl = fields_.localOf(*gar, gc.x, gc.y);
  if (gl < 0)
    return std::vector<float>();
  const size_t n = gar->cells();
  std::vector<float> alt(n, 0.0f);
  for (size_t k = 0; k < gar->doors.size(); ++k)
  {
    const float* f = &gar->fields[k * n];
    const float fg = f[gl];
    if (!std::isfinite(fg))
      continue;
    for (size_t i = 0; i < n; ++i)
      if (std::isfinite(f[i]))
        alt[i] = std::max(alt[i], std::abs(f[i] - fg));
  }
  return alt;
}

void HierarchicalPlanner::addRouteAreas(const HierarchicalResult& hr, const AreaFilter& filter,
                                        RouteHeuristic* heur)
{
  const RouteGraph& G = *graph_;
  for (size_t a = 0; a < G.areas.size(); ++a)
  {
    if (!filter.allowed[a] || static_cast<int>(a) == hr.goal_area)
      continue;
    const DoorFields::Area* ar = fields_.area(static_cast<int>(a));
    if (!ar || ar->cells() == 0)
      continue;
    std::vector<RouteHeuristic::Exit> exits;
    double best = std::numeric_limits<double>::infinity();
    for (int d : area_doors_[a])
    {
      const RouteDoor& door = G.doors[static_cast<size_t>(d)];
      const int other = door.other(static_cast<int>(a));
      if (other < 0 || !filter.allowed[static_cast<size_t>(other)])
        continue;
      const size_t s = static_cast<size_t>(2 * d + (door.area_b == other ? 1 : 0));
      const double rest = hr.route.to_goal[s];
      const int slot = ar->slot(d);
      if (!std::isfinite(rest) || !hr.route.near_optimal[s] || slot < 0)
        continue;
      exits.push_back(RouteHeuristic::Exit{d, other, slot, rest, hr.route.to_goal_doors[s]});
      best = std::min(best, rest);
    }
    if (!exits.empty())
      heur->addArea(static_cast<int>(a), std::move(exits), best);
  }
}

}  // namespace nav
}  // namespace osmag
