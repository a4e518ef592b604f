#include "osmag_llm/planner/hierarchical_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>

namespace osmag
{
namespace nav
{

namespace
{
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
/// Octile distance (the 8-connected grid metric without cost) from p to the nearest point of segment a-b: the
/// minimum of a convex piecewise-linear function of the segment parameter, at one of its breakpoints.
double octileToSegment(const Vec2& p, const Vec2& a, const Vec2& b)
{
  const Vec2 d = b - a;
  auto oct = [&](double t) {
    const double vx = std::abs(p.x - (a.x + t * d.x)), vy = std::abs(p.y - (a.y + t * d.y));
    return vx > vy ? vx + 0.41421356237309515 * vy : vy + 0.41421356237309515 * vx;
  };
  double best = std::min(oct(0.0), oct(1.0));
  const double ts[4] = {std::abs(d.x) > 1e-12 ? (p.x - a.x) / d.x : -1.0,
                        std::abs(d.y) > 1e-12 ? (p.y - a.y) / d.y : -1.0,
                        std::abs(d.x - d.y) > 1e-12 ? ((p.x - a.x) - (p.y - a.y)) / (d.x - d.y) : -1.0,
                        std::abs(d.x + d.y) > 1e-12 ? ((p.x - a.x) + (p.y - a.y)) / (d.x + d.y) : -1.0};
  for (double t : ts)
    if (t > 0.0 && t < 1.0)
      best = std::min(best, oct(t));
  return best;
}

/// The coarse cost-to-go as an A* heuristic (see the header).
class RouteHeuristic : public CellHeuristic
{
public:
  struct Exit
  {
    Vec2 a, b;
    double rest;  ///< lower bound of the cost from the door to the goal
  };
  RouteHeuristic(const GridGeometry& g, const std::vector<int32_t>& labels, int goal_area, size_t areas)
    : g_(g), labels_(labels), goal_area_(goal_area), exits_(areas)
  {
  }
  void add(int area, const Exit& e) { exits_[static_cast<size_t>(area)].push_back(e); }
  double estimate(int index, int x, int y) const override
  {
    const int32_t l = labels_[static_cast<size_t>(index)];
    if (l < 0 || l == goal_area_)
      return 0.0;
    const std::vector<Exit>& ex = exits_[static_cast<size_t>(l)];
    if (ex.empty())
      return 0.0;
    const Vec2 c(g_.origin_x + (x + 0.5) * g_.resolution, g_.origin_y + (y + 0.5) * g_.resolution);
    double best = std::numeric_limits<double>::infinity();
    for (const Exit& e : ex)
      best = std::min(best, octileToSegment(c, e.a, e.b) + e.rest);
    return std::isfinite(best) ? best : 0.0;
  }

private:
  const GridGeometry& g_;
  const std::vector<int32_t>& labels_;
  int goal_area_;
  std::vector<std::vector<Exit>> exits_;
};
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
  door_cost_.clear();
  area_doors_.clear();
  if (graph_ && grid_ && grid_->valid())
  {
    labels_.build(*graph_, level_, grid_->geometry());
    computeDoorCosts();
  }
  else
  {
    labels_ = AreaLabels();
  }
  setup_ms_ = msSince(t0);
}

void HierarchicalPlanner::computeDoorCosts()
{
  const RouteGraph& G = *graph_;
  const size_t na = G.areas.size();
  door_cost_.assign(na, std::vector<double>());
  area_doors_.assign(na, std::vector<int>());
  for (size_t a = 0; a < na; ++a)
    area_doors_[a] = G.doorsOf(static_cast<int>(a), level_);
  if (metric_ != DoorMetric::kGrid)
    return;
  const GridGeometry& g = grid_->geometry();
  const double inf = std::numeric_limits<double>::infinity();
  const double res = g.resolution;
  static const int dxs[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int dys[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const double steps[8] = {res, res, res, res, res * std::sqrt(2.0), res * std::sqrt(2.0), res * std::sqrt(2.0),
                           res * std::sqrt(2.0)};
  std::vector<double> dist;
  std::vector<int> seed_of;  // door slot + 1 of a seed cell, 0 otherwise (window-local)
  using QE = std::pair<double, int>;
  for (size_t a = 0; a < na; ++a)
  {
    const std::vector<int>& ds = area_doors_[a];
    const size_t n = ds.size();
    if (n < 2)
      continue;
    const RouteArea& A = G.areas[a];
    const Cell lo = g.worldToCell(Vec2(A.min_x, A.min_y)), hi = g.worldToCell(Vec2(A.max_x, A.max_y));
    const CellWindow w = CellWindow(lo.x, lo.y, hi.x, hi.y).grown(3).clipped(g);
    if (w.empty())
      continue;
    const int ww = w.width(), wh = w.height();
    const size_t wn = static_cast<size_t>(ww) * static_cast<size_t>(wh);
    seed_of.assign(wn, 0);
    std::vector<std::vector<int>> seeds(n);
    for (size_t k = 0; k < n; ++k)
    {
      const RouteDoor& door = G.doors[static_cast<size_t>(ds[k])];
      const int steps_n = std::max(1, static_cast<int>(std::ceil(door.width() / (0.5 * res))));
      for (int i = 0; i <= steps_n; ++i)
      {
        const double t = static_cast<double>(i) / steps_n;
        const Cell c = g.worldToCell(Vec2(door.a.x + t * (door.b.x - door.a.x), door.a.y + t * (door.b.y - door.a.y)));
        if (!w.contains(c.x, c.y) || grid_->blocked(g.index(c)))
          continue;
        const int li = (c.y - w.y0) * ww + (c.x - w.x0);
        if (seed_of[static_cast<size_t>(li)] == 0)
        {
          seed_of[static_cast<size_t>(li)] = static_cast<int>(k) + 1;
          seeds[k].push_back(li);
        }
      }
    }
    std::vector<double>& M = door_cost_[a];
    M.assign(n * n, inf);
    for (size_t k = 0; k < n; ++k)
      M[k * n + k] = 0.0;
    auto admitted = [&](int x, int y, int li) {
      const int gi = g.index(x, y);
      return !grid_->blocked(gi) && (labels_.at(gi) == static_cast<int32_t>(a) || seed_of[static_cast<size_t>(li)]);
    };
    for (size_t k = 0; k + 1 < n; ++k)
    {
      if (seeds[k].empty())
        continue;
      dist.assign(wn, inf);
      std::priority_queue<QE, std::vector<QE>, std::greater<QE>> pq;
      for (int li : seeds[k])
      {
        dist[static_cast<size_t>(li)] = 0.0;
        pq.push(QE(0.0, li));
      }
      // only doors j > k are needed from this one: stop once all their seed cells are settled
      size_t targets = 0;
      for (size_t j = k + 1; j < n; ++j)
        targets += seeds[j].size();
      while (!pq.empty() && targets > 0)
      {
        const QE top = pq.top();
        pq.pop();
        if (top.first > dist[static_cast<size_t>(top.second)])
          continue;
        const int so = seed_of[static_cast<size_t>(top.second)];
        if (so > static_cast<int>(k) + 1)
          --targets;
        const int x = w.x0 + top.second % ww, y = w.y0 + top.second / ww;
        for (int q = 0; q < 8; ++q)
        {
          const int nx = x + dxs[q], ny = y + dys[q];
          if (!w.contains(nx, ny))
            continue;
          const int nl = (ny - w.y0) * ww + (nx - w.x0);
          if (!admitted(nx, ny, nl))
            continue;
          if (q >= 4 && (!admitted(nx, y, (y - w.y0) * ww + (nx - w.x0)) ||
                         !admitted(x, ny, (ny - w.y0) * ww + (x - w.x0))))
            continue;
          const double nd = top.first + steps[q] * grid_->factor(g.index(nx, ny));
          if (nd < dist[static_cast<size_t>(nl)])
          {
            dist[static_cast<size_t>(nl)] = nd;
            pq.push(QE(nd, nl));
          }
        }
      }
      for (size_t j = k + 1; j < n; ++j)
      {
        double best = inf;
        for (int li : seeds[j])
          best = std::min(best, dist[static_cast<size_t>(li)]);
        M[k * n + j] = M[j * n + k] = best;
      }
    }
  }
}

double HierarchicalPlanner::doorCost(int area, int d1, int d2) const
{
  if (d1 == d2)
    return 0.0;
  const RouteGraph& G = *graph_;
  if (area >= 0 && static_cast<size_t>(area) < door_cost_.size() && !door_cost_[static_cast<size_t>(area)].empty())
  {
    const std::vector<int>& ds = area_doors_[static_cast<size_t>(area)];
    const size_t n = ds.size();
    size_t i = n, j = n;
    for (size_t k = 0; k < n; ++k)
    {
      if (ds[k] == d1)
        i = k;
      if (ds[k] == d2)
        j = k;
    }
    if (i < n && j < n)
      return door_cost_[static_cast<size_t>(area)][i * n + j];
  }
  return distance(G.doors[static_cast<size_t>(d1)].midpoint(), G.doors[static_cast<size_t>(d2)].midpoint());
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
  auto mid = [&](int d) { return G.doors[static_cast<size_t>(d)].midpoint(); };
  auto segDist = [&](const Vec2& p, int d) {
    const RouteDoor& door = G.doors[static_cast<size_t>(d)];
    return pointSegmentDistance(p, door.a, door.b);
  };
  using QE = std::pair<double, int>;
  const bool need_all = slack > 0.0;

  // forward from the start
  double best = sa == ga ? distance(start, goal) : inf;
  int best_state = -1;
  {
    std::priority_queue<QE, std::vector<QE>, std::greater<QE>> pq;
    for (int d : area_doors_.empty() ? G.doorsOf(sa, level_) : area_doors_[static_cast<size_t>(sa)])
    {
      if (!isOpen(d))
        continue;
      const int s = stateInto(d, sa);
      const double c = segDist(start, d);
      if (c < fwd[static_cast<size_t>(s)])
      {
        fwd[static_cast<size_t>(s)] = c;
        pq.push(QE(c, s));
      }
    }
    while (!pq.empty())
    {
      const QE top = pq.top();
      pq.pop();
      const int s = top.second;
      if (top.first > fwd[static_cast<size_t>(s)])
        continue;
      if (!need_all && top.first >= best)
        break;
      const int d = s / 2;
      const int Y = entered(s);
      if (Y == ga)
      {
        const double c = top.first + segDist(goal, d);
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
        const double c = top.first + dc;
        if (c < fwd[static_cast<size_t>(s2)])
        {
          fwd[static_cast<size_t>(s2)] = c;
          prev[static_cast<size_t>(s2)] = s;
          pq.push(QE(c, s2));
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
      const double c = segDist(goal, d);
      if (c < bwd[static_cast<size_t>(s)])
      {
        bwd[static_cast<size_t>(s)] = c;
        hops[static_cast<size_t>(s)] = 1;
        pq.push(QE(c, s));
      }
    }
    const double limit = (1.0 + slack) * best + 1e-9;
    while (!pq.empty())
    {
      const QE top = pq.top();
      pq.pop();
      const int s = top.second;
      if (top.first > bwd[static_cast<size_t>(s)])
        continue;
      const int d = s / 2;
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
        const double c = top.first + dc;
        if (c < bwd[static_cast<size_t>(s0)])
        {
          bwd[static_cast<size_t>(s0)] = c;
          hops[static_cast<size_t>(s0)] = hops[static_cast<size_t>(s)] + 1;
          pq.push(QE(c, s0));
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
    if (hopt.route_heuristic && !hr.route.to_goal.empty())
    {
      // allowance per door for the discretisation of the door costs (a door is crossed up to a cell off its seed
      // cells), at the largest step factor
      const double fmax = 1.0 + std::max(0.0, grid_->params().cost_scale) +
                          (grid_->params().unknown == UnknownPolicy::kPenalty ? grid_->params().unknown_penalty : 0.0);
      const double per_door = grid_->geometry().resolution * fmax;
      heur.reset(new RouteHeuristic(grid_->geometry(), labels_.labels(), hr.goal_area, G.areas.size()));
      for (size_t a = 0; a < G.areas.size(); ++a)
      {
        if (!filter.allowed[a] || static_cast<int>(a) == hr.goal_area)
          continue;
        for (int d : area_doors_.empty() ? G.doorsOf(static_cast<int>(a), level_) : area_doors_[a])
        {
          const RouteDoor& door = G.doors[static_cast<size_t>(d)];
          const int other = door.other(static_cast<int>(a));
          if (other < 0 || !filter.allowed[static_cast<size_t>(other)])
            continue;
          const size_t s = static_cast<size_t>(2 * d + (door.area_b == other ? 1 : 0));
          const double rest = hr.route.to_goal[s];
          if (!std::isfinite(rest) || !hr.route.near_optimal[s])
            continue;
          heur->add(static_cast<int>(a),
                    RouteHeuristic::Exit{door.a, door.b, std::max(0.0, rest - per_door * hr.route.to_goal_doors[s])});
        }
      }
    }
    PlanOptions ropt = opt;
    ropt.heuristic_weight = opt.heuristic_weight * std::max(1.0, hopt.heuristic_weight);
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

}  // namespace nav
}  // namespace osmag
