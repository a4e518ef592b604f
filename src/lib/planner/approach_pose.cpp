#include "osmag_llm/planner/approach_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <map>

namespace osmag
{
namespace nav
{

void ApproachPlanner::bind(const CostGrid* grid, const AreaLabels* labels, const RouteGraph* graph)
{
  grid_ = grid;
  labels_ = labels;
  graph_ = graph;
  refresh();
}

void ApproachPlanner::refresh()
{
  region_.clear();
  region_size_.clear();
  if (!grid_ || !grid_->valid())
    return;
  const GridGeometry& g = grid_->geometry();
  region_.assign(g.size(), -1);
  std::deque<int> q;
  static const int dxs[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int dys[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  for (int s = 0; s < static_cast<int>(g.size()); ++s)
  {
    if (region_[static_cast<size_t>(s)] >= 0 || grid_->blocked(s))
      continue;
    const int32_t id = static_cast<int32_t>(region_size_.size());
    region_size_.push_back(0);
    region_[static_cast<size_t>(s)] = id;
    q.push_back(s);
    while (!q.empty())
    {
      const int i = q.front();
      q.pop_front();
      ++region_size_.back();
      const int x = i % g.width, y = i / g.width;
      for (int k = 0; k < 8; ++k)
      {
        const int nx = x + dxs[k], ny = y + dys[k];
        if (!g.contains(nx, ny))
          continue;
        const int ni = g.index(nx, ny);
        if (region_[static_cast<size_t>(ni)] >= 0 || grid_->blocked(ni))
          continue;
        if (k >= 4 && (grid_->blocked(g.index(nx, y)) || grid_->blocked(g.index(x, ny))))
          continue;
        region_[static_cast<size_t>(ni)] = id;
        q.push_back(ni);
      }
    }
  }
}

std::vector<int> ApproachPlanner::support(const Vec2& target, const ApproachParams& params) const
{
  std::vector<int> out;
  const GridGeometry& g = grid_->geometry();
  const Cell c = g.worldToCell(target);
  const int rc = static_cast<int>(std::ceil(params.support_radius / g.resolution)) + 1;
  const CellWindow w = CellWindow(c.x - rc, c.y - rc, c.x + rc, c.y + rc).clipped(g);
  if (w.empty())
    return out;
  std::vector<uint8_t> seen(static_cast<size_t>(w.width()) * static_cast<size_t>(w.height()), 0);
  auto local = [&](int x, int y) { return static_cast<size_t>((y - w.y0) * w.width() + (x - w.x0)); };
  std::deque<Cell> q;
  for (int y = w.y0; y <= w.y1; ++y)
    for (int x = w.x0; x <= w.x1; ++x)
      if (grid_->occupied(g.index(x, y)) && distance(g.cellCentre(Cell(x, y)), target) <= params.target_clearance)
      {
        seen[local(x, y)] = 1;
        q.push_back(Cell(x, y));
      }
  while (!q.empty())
  {
    const Cell k = q.front();
    q.pop_front();
    out.push_back(g.index(k));
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
      {
        const int nx = k.x + dx, ny = k.y + dy;
        if (!w.contains(nx, ny) || seen[local(nx, ny)] || !grid_->occupied(g.index(nx, ny)) ||
            distance(g.cellCentre(Cell(nx, ny)), target) > params.support_radius)
          continue;
        seen[local(nx, ny)] = 1;
        q.push_back(Cell(nx, ny));
      }
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool ApproachPlanner::crossesOutline(const Vec2& from, const Vec2& target, double clearance) const
{
  if (!graph_ || !labels_)
    return false;
  const std::string& level = labels_->level();
  const double bx0 = std::min(from.x, target.x), bx1 = std::max(from.x, target.x);
  const double by0 = std::min(from.y, target.y), by1 = std::max(from.y, target.y);
  const Vec2 d = target - from;
  for (const RouteArea& a : graph_->areas)
  {
    if (a.max_x < bx0 || a.min_x > bx1 || a.max_y < by0 || a.min_y > by1 || !onLevel(a.levels, level))
      continue;
    const size_t n = a.polygon.size();
    for (size_t i = 0; i < n; ++i)
    {
      const Vec2 p = a.polygon[i], q = a.polygon[(i + 1) % n];
      const Vec2 e = q - p;
      const double den = d.x * e.y - d.y * e.x;
      if (std::abs(den) < 1e-12)
        continue;  // parallel: touching along an edge is not crossing it
      const Vec2 w = p - from;
      const double t = (w.x * e.y - w.y * e.x) / den;  // along from -> target
      const double u = (w.x * d.y - w.y * d.x) / den;  // along the edge
      if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0)
        continue;
      if ((1.0 - t) * d.norm() <= clearance)
        continue;
      return true;
    }
  }
  return false;
}

bool ApproachPlanner::lineOfSight(const Vec2& from, const Vec2& target, const ApproachParams& params,
                                  const std::vector<int>& sup) const
{
  const GridGeometry& g = grid_->geometry();
  const double len = distance(from, target);
  const double step = 0.25 * g.resolution;
  const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
  for (int i = 0; i <= n; ++i)
  {
    const double t = static_cast<double>(i) / n;
    if ((1.0 - t) * len <= params.target_clearance)
      break;
    const Cell c = g.worldToCell(Vec2(from.x + t * (target.x - from.x), from.y + t * (target.y - from.y)));
    if (!g.contains(c))
      return false;
    const int idx = g.index(c);
    if (grid_->occupied(idx) && !std::binary_search(sup.begin(), sup.end(), idx))
      return false;
  }
  return !crossesOutline(from, target, params.target_clearance);
}

bool ApproachPlanner::lineOfSight(const Vec2& from, const Vec2& target, const ApproachParams& params) const
{
  if (!grid_ || !grid_->valid())
    return false;
  return lineOfSight(from, target, params, support(target, params));
}

int32_t ApproachPlanner::referenceRegion(int area, const Vec2* robot) const
{
  const GridGeometry& g = grid_->geometry();
  if (robot)
  {
    // the robot's cell, or the nearest traversable one within 0.5 m
    const Cell c = g.worldToCell(*robot);
    const int rc = static_cast<int>(std::ceil(0.5 / g.resolution));
    double best = std::numeric_limits<double>::infinity();
    int32_t reg = -1;
    for (int y = c.y - rc; y <= c.y + rc; ++y)
      for (int x = c.x - rc; x <= c.x + rc; ++x)
      {
        if (!g.contains(x, y))
          continue;
        const int32_t r = region(g.index(x, y));
        const double d = distance(g.cellCentre(Cell(x, y)), *robot);
        if (r >= 0 && d < best)
        {
          best = d;
          reg = r;
        }
      }
    return reg;
  }
  std::map<int32_t, size_t> votes;
  if (graph_ && labels_ && area >= 0)
  {
    for (int d : graph_->doorsOf(area, labels_->level()))
    {
      const RouteDoor& door = graph_->doors[static_cast<size_t>(d)];
      const int n = std::max(1, static_cast<int>(std::ceil(door.width() / (0.5 * g.resolution))));
      for (int i = 0; i <= n; ++i)
      {
        const double t = static_cast<double>(i) / n;
        const Cell c = g.worldToCell(Vec2(door.a.x + t * (door.b.x - door.a.x), door.a.y + t * (door.b.y - door.a.y)));
        if (g.contains(c) && region(g.index(c)) >= 0)
          ++votes[region(g.index(c))];
      }
    }
  }
  if (votes.empty() && labels_ && area >= 0)
  {
    // no open door: the largest free region with cells in the area
    for (int i = 0; i < static_cast<int>(g.size()); ++i)
      if (labels_->at(i) == area && region(i) >= 0)
        votes[region(i)] = region_size_[static_cast<size_t>(region(i))];
  }
  int32_t best = -1;
  size_t best_votes = 0;
  for (const auto& kv : votes)
    if (kv.second > best_votes)
    {
      best = kv.first;
      best_votes = kv.second;
    }
  return best;
}

ApproachResult ApproachPlanner::approach(const SemanticTarget& target, const ApproachParams& params,
                                         const Vec2* robot) const
{
  ApproachResult r;
  if (!grid_ || !grid_->valid())
  {
    r.message = "no grid";
    return r;
  }
  if (!(target.isViewpoint() && target.has_yaw && params.viewpoint_own_pose))
    return approachPoint(target.position, target.area, params, robot);

  const GridGeometry& g = grid_->geometry();
  int area = target.area;
  if (area < 0 && labels_)
    area = labels_->labelNear(target.position, 0.5);
  const int32_t ref = referenceRegion(area, robot);
  auto usable = [&](int i) {
    if (grid_->blocked(i))
      return false;
    if (params.require_same_area && labels_ && area >= 0 && labels_->at(i) != area)
      return false;
    return ref < 0 || region(i) == ref;
  };
  const Cell own = g.worldToCell(target.position);
  if (g.contains(own) && usable(g.index(own)))
  {
    r.ok = true;
    r.position = target.position;
    r.yaw = target.yaw;
    r.area = labels_ ? labels_->at(g.index(own)) : area;
    r.from_viewpoint = true;
    r.candidates = 1;
    return r;
  }
  // nearest usable cell within max_distance, same heading
  const int rc = static_cast<int>(std::ceil(params.max_distance / g.resolution)) + 1;
  double best = std::numeric_limits<double>::infinity();
  Cell best_cell;
  for (int y = own.y - rc; y <= own.y + rc; ++y)
    for (int x = own.x - rc; x <= own.x + rc; ++x)
    {
      if (!g.contains(x, y))
        continue;
      ++r.candidates;
      const double d = distance(g.cellCentre(Cell(x, y)), target.position);
      if (d <= params.max_distance && d < best && usable(g.index(x, y)))
      {
        best = d;
        best_cell = Cell(x, y);
      }
    }
  if (!std::isfinite(best))
  {
    char buf[200];
    std::snprintf(buf, sizeof(buf), "viewpoint %s: no free, reachable cell of its area within %.2f m of its pose",
                  target.sid.c_str(), params.max_distance);
    r.message = buf;
    return r;
  }
  r.ok = true;
  r.position = g.cellCentre(best_cell);
  r.yaw = target.yaw;
  r.distance = best;
  r.area = labels_ ? labels_->at(g.index(best_cell)) : area;
  r.from_viewpoint = true;
  char buf[120];
  std::snprintf(buf, sizeof(buf), "viewpoint pose not free: moved %.2f m", best);
  r.message = buf;
  return r;
}

ApproachResult ApproachPlanner::approachPoint(const Vec2& target, int area, const ApproachParams& params,
                                              const Vec2* robot) const
{
  ApproachResult r;
  if (!grid_ || !grid_->valid())
  {
    r.message = "no grid";
    return r;
  }
  const GridGeometry& g = grid_->geometry();
  if (area < 0 && labels_)
    area = labels_->labelNear(target, 0.5);
  const int32_t ref = referenceRegion(area, robot);
  struct Cand
  {
    double score;
    int index;
    double dist;
  };
  std::vector<Cand> cands;
  const Cell c = g.worldToCell(target);
  const int rc = static_cast<int>(std::ceil(params.max_distance / g.resolution)) + 1;
  int n_blocked = 0, n_area = 0, n_region = 0, n_los = 0;
  for (int y = c.y - rc; y <= c.y + rc; ++y)
    for (int x = c.x - rc; x <= c.x + rc; ++x)
    {
      if (!g.contains(x, y))
        continue;
      const int i = g.index(x, y);
      const double d = distance(g.cellCentre(Cell(x, y)), target);
      if (d < params.min_distance || d > params.max_distance)
        continue;
      ++r.candidates;
      if (grid_->blocked(i))
      {
        ++n_blocked;
        continue;
      }
      if (params.require_same_area && labels_ && area >= 0 && labels_->at(i) != area)
      {
        ++n_area;
        continue;
      }
      if (ref >= 0 && region(i) != ref)
      {
        ++n_region;
        continue;
      }
      cands.push_back(Cand{std::abs(d - params.preferred_distance) +
                               params.clearance_weight * grid_->cost(i) / static_cast<double>(CostGrid::kMaxCost),
                           i, d});
    }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
    return a.score < b.score || (a.score == b.score && a.index < b.index);
  });
  const std::vector<int> sup = support(target, params);
  for (const Cand& k : cands)
  {
    const Vec2 p = g.cellCentre(k.index);
    if (!lineOfSight(p, target, params, sup))
    {
      ++n_los;
      continue;
    }
    r.ok = true;
    r.position = p;
    r.yaw = std::atan2(target.y - p.y, target.x - p.x);
    r.distance = k.dist;
    r.area = labels_ ? labels_->at(k.index) : area;
    return r;
  }
  char buf[400];
  const std::string aname = (graph_ && area >= 0) ? graph_->areas[static_cast<size_t>(area)].label() : "its area";
  std::snprintf(buf, sizeof(buf),
                "no approach pose %.2f-%.2f m from (%.2f, %.2f) in %s: of %d cells in range %d are blocked, %d in "
                "another area, %d not reachable%s, %d without line of sight",
                params.min_distance, params.max_distance, target.x, target.y, aname.c_str(), r.candidates, n_blocked,
                n_area, n_region, ref < 0 ? " (no free reference region)" : "", n_los);
  r.message = buf;
  return r;
}

}  // namespace nav
}  // namespace osmag
