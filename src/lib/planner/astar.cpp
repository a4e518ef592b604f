#include "osmag_llm/planner/astar.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace osmag
{
namespace nav
{

const char* planStatusName(PlanStatus s)
{
  switch (s)
  {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kNoGrid:
      return "no_grid";
    case PlanStatus::kStartInvalid:
      return "start_invalid";
    case PlanStatus::kGoalInvalid:
      return "goal_invalid";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kOtherLevel:
      return "other_level";
    case PlanStatus::kBadRequest:
      return "bad_request";
  }
  return "?";
}

double polylineLength(const std::vector<Vec2>& pts)
{
  double l = 0.0;
  for (size_t i = 1; i < pts.size(); ++i)
    l += distance(pts[i - 1], pts[i]);
  return l;
}

std::vector<Vec2> densifyPolyline(const std::vector<Vec2>& pts, double spacing)
{
  if (!(spacing > 0.0) || pts.size() < 2)
    return pts;
  std::vector<Vec2> out;
  out.reserve(pts.size());
  out.push_back(pts.front());
  for (size_t i = 1; i < pts.size(); ++i)
  {
    const Vec2& a = pts[i - 1];
    const Vec2& b = pts[i];
    const int n = static_cast<int>(std::ceil(distance(a, b) / spacing - 1e-9));
    for (int k = 1; k < n; ++k)
    {
      const double t = static_cast<double>(k) / n;
      out.push_back(Vec2(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)));
    }
    out.push_back(b);
  }
  return out;
}

namespace
{
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string fmtPoint(const Vec2& p)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), "(%.2f, %.2f)", p.x, p.y);
  return buf;
}

const double kSqrt2 = std::sqrt(2.0);
const uint64_t kGBits = 22;
const uint64_t kGMask = (uint64_t(1) << kGBits) - 1;
}  // namespace

bool AStar::snap(const Vec2& p, double radius, Cell* out, double* moved, const AreaFilter* filter) const
{
  if (!grid_ || !grid_->valid())
    return false;
  const GridGeometry& g = grid_->geometry();
  const Cell c = g.worldToCell(p);
  if (g.contains(c) && !grid_->blocked(g.index(c)) && (!filter || filter->admits(g.index(c))))
  {
    *out = c;
    *moved = 0.0;
    return true;
  }
  const int rc = static_cast<int>(std::ceil(radius / g.resolution)) + 1;
  double best = std::numeric_limits<double>::infinity();
  Cell best_cell;
  for (int y = std::max(0, c.y - rc); y <= std::min(g.height - 1, c.y + rc); ++y)
  {
    for (int x = std::max(0, c.x - rc); x <= std::min(g.width - 1, c.x + rc); ++x)
    {
      const int i = g.index(x, y);
      if (grid_->blocked(i) || (filter && !filter->admits(i)))
        continue;
      const double d = distance(g.cellCentre(Cell(x, y)), p);
      if (d <= radius && d < best)
      {
        best = d;
        best_cell = Cell(x, y);
      }
    }
  }
  if (!std::isfinite(best))
    return false;
  *out = best_cell;
  *moved = best;
  return true;
}

PlanResult AStar::plan(const Vec2& start, const Vec2& goal, const PlanOptions& opt, const AreaFilter* filter,
                       const CellHeuristic* heuristic)
{
  const auto t0 = Clock::now();
  PlanResult r;
  if (!grid_ || !grid_->valid())
  {
    r.status = PlanStatus::kNoGrid;
    r.message = "no grid to plan on";
    return r;
  }
  const GridGeometry& g = grid_->geometry();
  Cell s, e;
  double ms = 0.0, mg = 0.0;
  const char* where_s = g.contains(g.worldToCell(start)) ? "" : " (outside the grid)";
  if (!snap(start, opt.snap_radius, &s, &ms, filter))
  {
    r.status = PlanStatus::kStartInvalid;
    char buf[200];
    std::snprintf(buf, sizeof(buf), "start %s%s is not traversable and no free cell lies within snap_radius %.2f m",
                  fmtPoint(start).c_str(), where_s, opt.snap_radius);
    r.message = buf;
    r.ms = msSince(t0);
    return r;
  }
  const char* where_g = g.contains(g.worldToCell(goal)) ? "" : " (outside the grid)";
  if (!snap(goal, opt.snap_radius, &e, &mg, filter))
  {
    r.status = PlanStatus::kGoalInvalid;
    char buf[200];
    std::snprintf(buf, sizeof(buf), "goal %s%s is not traversable and no free cell lies within snap_radius %.2f m",
                  fmtPoint(goal).c_str(), where_g, opt.snap_radius);
    r.message = buf;
    r.ms = msSince(t0);
    return r;
  }
  r = planCells(s, e, opt, filter, heuristic);
  r.start_snap = ms;
  r.goal_snap = mg;
  if (r.status == PlanStatus::kNoPath)
  {
    char buf[240];
    std::snprintf(buf, sizeof(buf), "no path from %s to %s: they are not connected (%zu cells searched)",
                  fmtPoint(start).c_str(), fmtPoint(goal).c_str(), r.expanded);
    r.message = buf;
  }
  r.ms = msSince(t0);
  return r;
}

PlanResult AStar::planCells(const Cell& start, const Cell& goal, const PlanOptions& opt, const AreaFilter* filter,
                            const CellHeuristic* heuristic)
{
  const auto t0 = Clock::now();
  PlanResult r;
  r.start = start;
  r.goal = goal;
  if (!grid_ || !grid_->valid())
  {
    r.status = PlanStatus::kNoGrid;
    r.message = "no grid to plan on";
    return r;
  }
  const GridGeometry& g = grid_->geometry();
  const CostGrid& cg = *grid_;
  if (!g.contains(start) || cg.blocked(g.index(start)) || (filter && !filter->admits(g.index(start))))
  {
    r.status = PlanStatus::kStartInvalid;
    r.message = "start cell is not traversable";
    return r;
  }
  if (!g.contains(goal) || cg.blocked(g.index(goal)) || (filter && !filter->admits(g.index(goal))))
  {
    r.status = PlanStatus::kGoalInvalid;
    r.message = "goal cell is not traversable";
    return r;
  }
  const size_t n = g.size();
  if (state_.size() != n || generation_ >= std::numeric_limits<uint32_t>::max() - 4)
  {
    if (!state_.reset(n))
    {
      r.status = PlanStatus::kNoGrid;
      r.message = "out of memory for the search state of " + std::to_string(n) + " cells";
      return r;
    }
    generation_ = 0;
  }
  generation_ += 2;
  const uint32_t open = generation_, closed = generation_ + 1;

  const double res = g.resolution;
  const double w = opt.heuristic_weight;
  const int gx = goal.x, gy = goal.y;
  const double diag_extra = (kSqrt2 - 1.0) * res;
  auto h = [&](int idx, int x, int y) {
    const int dx = std::abs(x - gx), dy = std::abs(y - gy);
    double v = dx > dy ? res * dx + diag_extra * dy : res * dy + diag_extra * dx;
    if (heuristic)
      v = std::max(v, heuristic->estimate(idx, x, y));
    return w * v;
  };
  auto makeKey = [](double f, double gv) {
    // rounded to 10 um (not llround: a libm call, twice per cell; the same function at push and pop)
    const uint64_t fq = static_cast<uint64_t>(std::max(0.0, f) * 1e5 + 0.5);
    uint64_t gq = static_cast<uint64_t>(std::max(0.0, gv) * 4e3);
    if (gq > kGMask)
      gq = kGMask;
    return (fq << kGBits) | (kGMask - gq);
  };

  heap_.clear();
  const int si = g.index(start), gi = g.index(goal);
  NodeState* st = state_.data();
  st[si] = NodeState{0.0, static_cast<float>(h(si, start.x, start.y)), open, -1};
  heapPush(HeapEntry{makeKey(st[si].h, 0.0), si});

  const int W = g.width, H = g.height;
  const int offs[8] = {1, -1, W, -W, W + 1, -W + 1, W - 1, -W - 1};
  static const int dxs[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int dys[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const double steps[8] = {res, res, res, res, res * kSqrt2, res * kSqrt2, res * kSqrt2, res * kSqrt2};
  const float* fac = cg.factors();
  const float kInf = std::numeric_limits<float>::infinity();
  const bool reopen = opt.reopen && heuristic != nullptr;
  bool found = false;
  size_t expanded = 0;
  while (!heap_.empty())
  {
    const HeapEntry top = heapPop();
    NodeState& ts = st[top.index];
    if (ts.stamp == closed || top.key != makeKey(ts.g + ts.h, ts.g))
      continue;  // closed, or a stale entry (the cell was reached cheaper since)
    ts.stamp = closed;
    ++expanded;
    if (top.index == gi)
    {
      found = true;
      break;
    }
    if (opt.max_expansions && expanded >= opt.max_expansions)
      break;
    const int x = top.index % W, y = top.index / W;
    const bool interior = x > 0 && y > 0 && x < W - 1 && y < H - 1;
    const double gcur = ts.g;
    for (int k = 0; k < 8; ++k)
    {
      if (!interior)
      {
        const int nx = x + dxs[k], ny = y + dys[k];
        if (nx < 0 || ny < 0 || nx >= W || ny >= H)
          continue;
      }
      const int ni = top.index + offs[k];
      const float f = fac[ni];
      if (!(f < kInf) || (filter && !filter->admits(ni)))
        continue;
      if (k >= 4)
      {
        const int a = top.index + dxs[k], b = top.index + dys[k] * W;
        if (!(fac[a] < kInf) || !(fac[b] < kInf) || (filter && (!filter->admits(a) || !filter->admits(b))))
          continue;
      }
      NodeState& ns = st[ni];
      const double ng = gcur + steps[k] * f;
      if (ns.stamp == closed && !(reopen && ng < ns.g))
        continue;
      const bool fresh = ns.stamp != open && ns.stamp != closed;
      if (fresh || ng < ns.g)
      {
        if (fresh)
          ns.h = static_cast<float>(h(ni, x + dxs[k], y + dys[k]));
        ns.g = ng;
        ns.parent = top.index;
        ns.stamp = open;
        heapPush(HeapEntry{makeKey(ng + ns.h, ng), ni});
      }
    }
  }
  r.expanded = expanded;
  if (!found)
  {
    r.status = PlanStatus::kNoPath;
    r.message = "no path: start and goal are not connected";
    r.ms = msSince(t0);
    return r;
  }
  for (int i = gi; i >= 0; i = st[i].parent)
  {
    r.cells.push_back(g.cellOf(i));
    if (i == si)
      break;
  }
  std::reverse(r.cells.begin(), r.cells.end());
  double cost = 0.0, len = 0.0;
  for (size_t i = 1; i < r.cells.size(); ++i)
  {
    const bool diag = r.cells[i].x != r.cells[i - 1].x && r.cells[i].y != r.cells[i - 1].y;
    const double step = diag ? res * kSqrt2 : res;
    len += step;
    cost += step * cg.factor(g.index(r.cells[i]));
  }
  r.cost = cost;
  r.grid_length = len;
  r.status = PlanStatus::kOk;
  if (opt.shortcut)
  {
    const auto t1 = Clock::now();
    r.points = shortcut(r.cells, opt.shortcut_max_length);
    r.shortcut_ms = msSince(t1);
  }
  else
  {
    r.points.reserve(r.cells.size());
    for (const Cell& c : r.cells)
      r.points.push_back(g.cellCentre(c));
  }
  r.length = polylineLength(r.points);
  r.ms = msSince(t0);
  return r;
}

bool AStar::StateBuffer::reset(size_t n)
{
  std::free(data_);
  data_ = static_cast<NodeState*>(std::calloc(n, sizeof(NodeState)));
  size_ = data_ ? n : 0;
  return data_ != nullptr;
}

void AStar::heapPush(const HeapEntry& e)
{
  heap_.push_back(e);
  size_t i = heap_.size() - 1;
  while (i > 0)
  {
    const size_t p = (i - 1) / 4;
    if (heap_[p].key <= e.key)
      break;
    heap_[i] = heap_[p];
    i = p;
  }
  heap_[i] = e;
}

AStar::HeapEntry AStar::heapPop()
{
  const HeapEntry top = heap_.front();
  const HeapEntry last = heap_.back();
  heap_.pop_back();
  const size_t n = heap_.size();
  if (n == 0)
    return top;
  size_t i = 0;
  for (;;)
  {
    const size_t c = 4 * i + 1;
    if (c >= n)
      break;
    size_t m = c;
    const size_t end = std::min(c + 4, n);
    for (size_t k = c + 1; k < end; ++k)
      if (heap_[k].key < heap_[m].key)
        m = k;
    if (heap_[m].key >= last.key)
      break;
    heap_[i] = heap_[m];
    i = m;
  }
  heap_[i] = last;
  return top;
}

// Exact traversal of the cells the segment a -> b passes through (Amanatides & Woo); at an exact corner crossing
// both side cells are visited. fn(index, length of the segment inside that cell) returns false to stop.
namespace
{
template <class Fn>
bool traverse(const GridGeometry& g, const Vec2& a, const Vec2& b, Fn fn)
{
  const double res = g.resolution;
  const double ax = (a.x - g.origin_x) / res, ay = (a.y - g.origin_y) / res;
  const double bx = (b.x - g.origin_x) / res, by = (b.y - g.origin_y) / res;
  int x = static_cast<int>(std::floor(ax)), y = static_cast<int>(std::floor(ay));
  const int ex = static_cast<int>(std::floor(bx)), ey = static_cast<int>(std::floor(by));
  const double dx = bx - ax, dy = by - ay;
  const double total = std::hypot(dx, dy) * res;
  const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0), sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  const double inf = std::numeric_limits<double>::infinity();
  double tdx = sx ? std::abs(1.0 / dx) : inf, tdy = sy ? std::abs(1.0 / dy) : inf;
  double tmx = sx > 0 ? (x + 1 - ax) * tdx : (sx < 0 ? (ax - x) * tdx : inf);
  double tmy = sy > 0 ? (y + 1 - ay) * tdy : (sy < 0 ? (ay - y) * tdy : inf);
  double t = 0.0;
  const int max_steps = std::abs(ex - x) + std::abs(ey - y) + 2;
  for (int step = 0; step <= max_steps; ++step)
  {
    if (!g.contains(x, y))
      return false;
    const double tn = std::min(1.0, std::min(tmx, tmy));
    if (!fn(g.index(x, y), (tn - t) * total))
      return false;
    t = tn;
    if (x == ex && y == ey)
      return true;
    if (std::abs(tmx - tmy) < 1e-9)
    {
      // through a corner: the two side cells are touched too
      if (g.contains(x + sx, y) && !fn(g.index(x + sx, y), 0.0))
        return false;
      if (g.contains(x, y + sy) && !fn(g.index(x, y + sy), 0.0))
        return false;
      x += sx;
      y += sy;
      tmx += tdx;
      tmy += tdy;
    }
    else if (tmx < tmy)
    {
      x += sx;
      tmx += tdx;
    }
    else
    {
      y += sy;
      tmy += tdy;
    }
  }
  return true;
}
}  // namespace

bool AStar::lineTraversable(const Vec2& a, const Vec2& b) const
{
  if (!grid_)
    return false;
  const CostGrid& cg = *grid_;
  return traverse(cg.geometry(), a, b, [&](int i, double) { return !cg.blocked(i); });
}

double AStar::lineCost(const Vec2& a, const Vec2& b) const
{
  if (!grid_)
    return std::numeric_limits<double>::infinity();
  const CostGrid& cg = *grid_;
  double c = 0.0;
  const bool ok = traverse(cg.geometry(), a, b, [&](int i, double len) {
    if (cg.blocked(i))
      return false;
    c += len * cg.factor(i);
    return true;
  });
  return ok ? c : std::numeric_limits<double>::infinity();
}

std::vector<Vec2> AStar::shortcut(const std::vector<Cell>& cells, double max_length) const
{
  std::vector<Vec2> out;
  if (!grid_ || cells.empty())
    return out;
  const GridGeometry& g = grid_->geometry();
  const size_t n = cells.size();
  std::vector<Vec2> pts(n);
  std::vector<double> pc(n, 0.0);  // continuous cost of the grid path up to i: half of each step in each cell
  for (size_t i = 0; i < n; ++i)
  {
    pts[i] = g.cellCentre(cells[i]);
    if (i > 0)
    {
      const double step = distance(pts[i - 1], pts[i]);
      pc[i] = pc[i - 1] + 0.5 * step * (grid_->factor(g.index(cells[i - 1])) + grid_->factor(g.index(cells[i])));
    }
  }
  out.push_back(pts[0]);
  auto ok = [&](size_t a, size_t j) {
    if (max_length > 0.0 && distance(pts[a], pts[j]) > max_length)
      return false;
    return lineCost(pts[a], pts[j]) <= (pc[j] - pc[a]) * (1.0 + 1e-9) + 1e-9;
  };
  // the farthest vertex the segment from the anchor may reach: galloping (1, 2, 4, ... vertices ahead) then a
  // binary search between the last good and the first bad one -- O(L log L) per segment instead of O(L^2) on long
  // straight runs; every kept segment passes the same test as before (traversable, no costlier than the path)
  size_t anchor = 0;
  while (anchor + 1 < n)
  {
    size_t good = anchor + 1, step = 1, bad = n;
    while (good + step < n)
    {
      if (!ok(anchor, good + step))
      {
        bad = good + step;
        break;
      }
      good += step;
      step *= 2;
    }
    if (bad == n && good + 1 < n)
      bad = n;  // every galloped vertex passed up to the end region: search (good, n)
    size_t lo = good, hi = bad;  // lo passes, hi fails (or is n)
    while (hi - lo > 1)
    {
      const size_t mid = lo + (hi - lo) / 2;
      if (ok(anchor, mid))
        lo = mid;
      else
        hi = mid;
    }
    out.push_back(pts[lo]);
    anchor = lo;
  }
  return out;
}

}  // namespace nav
}  // namespace osmag
