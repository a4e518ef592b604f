// Door costs and door distance fields per area, computed the first time a plan needs the area (the algorithm and
// why it is lazy: the comment block of door_fields.h; docs/navigation.md, "Hierarchical"). Per area: the coarse
// grid of its cells (k x k fine cells, their least step factor, so coarse costs are about, and mostly under, the
// fine ones), one Dijkstra per door over it (the door's field), and the door-to-door matrix read off the fields.
// invalidate() drops the areas a changed window touches.
#include "osmag_llm/planner/door_fields.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

namespace osmag
{
namespace nav
{

namespace
{
using Clock = std::chrono::steady_clock;
const float kInf = std::numeric_limits<float>::infinity();
}  // namespace

int DoorFields::Area::slot(int door) const
{
  for (size_t i = 0; i < doors.size(); ++i)
    if (doors[i] == door)
      return static_cast<int>(i);
  return -1;
}

void DoorFields::bind(const RouteGraph* graph, const std::string& level, const CostGrid* grid,
                      const AreaLabels* labels, double coarse_resolution)
{
  graph_ = graph;
  level_ = level;
  grid_ = grid;
  labels_ = labels;
  clear();
  k_ = 1;
  coarse_ = GridGeometry();
  if (!grid_ || !grid_->valid())
    return;
  const GridGeometry& g = grid_->geometry();
  if (coarse_resolution > g.resolution)
    k_ = std::max(1, static_cast<int>(std::lround(coarse_resolution / g.resolution)));
  coarse_.width = (g.width + k_ - 1) / k_;
  coarse_.height = (g.height + k_ - 1) / k_;
  coarse_.resolution = g.resolution * k_;
  coarse_.origin_x = g.origin_x;
  coarse_.origin_y = g.origin_y;
}

void DoorFields::clear()
{
  areas_.clear();
  if (graph_)
    areas_.resize(graph_->areas.size());
  computed_ = 0;
  compute_ms_ = 0.0;
}

size_t DoorFields::invalidate(const CellWindow& w)
{
  size_t n = 0;
  if (w.empty())
    return n;
  for (std::unique_ptr<Area>& a : areas_)
  {
    if (!a)
      continue;
    const CellWindow& f = a->fine;
    if (f.x1 < w.x0 || w.x1 < f.x0 || f.y1 < w.y0 || w.y1 < f.y0)
      continue;
    a.reset();
    ++n;
  }
  return n;
}

const DoorFields::Area* DoorFields::cached(int a) const
{
  if (a < 0 || static_cast<size_t>(a) >= areas_.size())
    return nullptr;
  return areas_[static_cast<size_t>(a)].get();
}

const DoorFields::Area* DoorFields::area(int a)
{
  if (!graph_ || !grid_ || !labels_ || a < 0 || static_cast<size_t>(a) >= areas_.size())
    return nullptr;
  std::unique_ptr<Area>& slot = areas_[static_cast<size_t>(a)];
  if (!slot)
  {
    const auto t0 = Clock::now();
    slot.reset(new Area());
    compute(a, slot.get());
    ++computed_;
    compute_ms_ += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  }
  return slot.get();
}

double DoorFields::doorCost(int a, int d1, int d2)
{
  if (d1 == d2)
    return 0.0;
  const Area* ar = area(a);
  if (!ar)
    return std::numeric_limits<double>::infinity();
  const int i = ar->slot(d1), j = ar->slot(d2);
  if (i < 0 || j < 0)
    return std::numeric_limits<double>::infinity();
  return ar->cost[static_cast<size_t>(i) * ar->doors.size() + static_cast<size_t>(j)];
}

int DoorFields::localOf(const Area& ar, int fx, int fy) const
{
  const int cx = fx / k_, cy = fy / k_;
  if (!ar.window.contains(cx, cy))
    return -1;
  return ar.local[static_cast<size_t>((cy - ar.window.y0) * ar.window.width() + (cx - ar.window.x0))];
}

size_t DoorFields::bytes() const
{
  size_t b = 0;
  for (const std::unique_ptr<Area>& a : areas_)
    if (a)
      b += a->local.size() * 4 + a->win.size() * 4 + a->factor.size() * 4 + a->fields.size() * 4 +
           a->cost.size() * 8;
  return b;
}

void DoorFields::compute(int a, Area* out) const
{
  const RouteGraph& G = *graph_;
  const RouteArea& A = G.areas[static_cast<size_t>(a)];
  const GridGeometry& g = grid_->geometry();
  out->doors = G.doorsOf(a, level_);
  const Cell lo = g.worldToCell(Vec2(A.min_x, A.min_y)), hi = g.worldToCell(Vec2(A.max_x, A.max_y));
  out->fine = CellWindow(lo.x, lo.y, hi.x, hi.y).grown(k_ + 1).clipped(g);
  const CellWindow& fw = out->fine;
  if (fw.empty())
    return;
  out->window = CellWindow(fw.x0 / k_, fw.y0 / k_, fw.x1 / k_, fw.y1 / k_);
  const CellWindow& cw = out->window;
  const int ww = cw.width();
  const size_t wn = static_cast<size_t>(ww) * static_cast<size_t>(cw.height());
  std::vector<float> minf(wn, kInf);
  auto widx = [&](int fx, int fy) {
    return static_cast<size_t>((fy / k_ - cw.y0) * ww + (fx / k_ - cw.x0));
  };
  for (int y = fw.y0; y <= fw.y1; ++y)
    for (int x = fw.x0; x <= fw.x1; ++x)
    {
      const int i = g.index(x, y);
      if (labels_->at(i) != a || grid_->blocked(i))
        continue;
      const size_t wi = widx(x, y);
      minf[wi] = std::min(minf[wi], static_cast<float>(grid_->factor(i)));
    }
  // door cells: sampled along each segment (every half cell), traversable, whatever their label
  const size_t nd = out->doors.size();
  std::vector<std::vector<size_t>> seeds_w(nd);
  for (size_t k = 0; k < nd; ++k)
  {
    const RouteDoor& door = G.doors[static_cast<size_t>(out->doors[k])];
    const int steps = std::max(1, static_cast<int>(std::ceil(door.width() / (0.5 * g.resolution))));
    for (int s = 0; s <= steps; ++s)
    {
      const double t = static_cast<double>(s) / steps;
      const Cell c = g.worldToCell(Vec2(door.a.x + t * (door.b.x - door.a.x), door.a.y + t * (door.b.y - door.a.y)));
      if (!fw.contains(c.x, c.y) || grid_->blocked(g.index(c)))
        continue;
      const size_t wi = widx(c.x, c.y);
      minf[wi] = std::min(minf[wi], static_cast<float>(grid_->factor(g.index(c))));
      if (std::find(seeds_w[k].begin(), seeds_w[k].end(), wi) == seeds_w[k].end())
        seeds_w[k].push_back(wi);
    }
  }
  out->local.assign(wn, -1);
  for (size_t wi = 0; wi < wn; ++wi)
    if (minf[wi] < kInf)
    {
      out->local[wi] = static_cast<int32_t>(out->factor.size());
      out->factor.push_back(minf[wi]);
      out->win.push_back(static_cast<int32_t>(wi));
    }
  const size_t n = out->factor.size();
  out->fields.assign(nd * n, kInf);
  std::vector<std::vector<int>> seeds(nd);
  for (size_t k = 0; k < nd; ++k)
    for (size_t wi : seeds_w[k])
      seeds[k].push_back(out->local[wi]);
  for (size_t k = 0; k < nd; ++k)
    if (!seeds[k].empty())
      dijkstra(*out, seeds[k], &out->fields[k * n]);
  out->seeds = seeds;
  out->cost.assign(nd * nd, std::numeric_limits<double>::infinity());
  for (size_t k = 0; k < nd; ++k)
  {
    out->cost[k * nd + k] = 0.0;
    for (size_t j = 0; j < nd; ++j)
    {
      if (j == k)
        continue;
      float best = kInf;
      for (int li : seeds[j])
        best = std::min(best, out->fields[k * n + static_cast<size_t>(li)]);
      out->cost[k * nd + j] = best;
    }
  }
  for (size_t k = 0; k < nd; ++k)
    for (size_t j = k + 1; j < nd; ++j)
      out->cost[k * nd + j] = out->cost[j * nd + k] = std::min(out->cost[k * nd + j], out->cost[j * nd + k]);
}

void DoorFields::dijkstra(const Area& ar, const std::vector<int>& seeds, float* dist) const
{
  for (int s : seeds)
    dist[s] = 0.0f;
  dijkstraFrom(ar, seeds, dist);
}

void DoorFields::dijkstraFrom(const Area& ar, const std::vector<int>& seeds, float* dist) const
{
  // Dial's buckets: every step costs at least w = cres x the area's least factor, so a bucket of width w holds only
  // labels that are final once it is reached (a label set from it lands in a later bucket); the buckets are a ring
  // as long as the dearest step. Seeds, whatever their spread of start costs, join in cost order.
  const int ww = ar.window.width(), wh = ar.window.height();
  const double cres = coarse_.resolution;
  float fmin = std::numeric_limits<float>::infinity(), fmax = 0.0f;
  for (float f : ar.factor)
  {
    fmin = std::min(fmin, f);
    fmax = std::max(fmax, f);
  }
  if (seeds.empty() || !(fmin > 0.0f) || !std::isfinite(fmax))
    return;
  const float steps[8] = {static_cast<float>(cres), static_cast<float>(cres), static_cast<float>(cres),
                          static_cast<float>(cres), static_cast<float>(cres * std::sqrt(2.0)),
                          static_cast<float>(cres * std::sqrt(2.0)), static_cast<float>(cres * std::sqrt(2.0)),
                          static_cast<float>(cres * std::sqrt(2.0))};
  static const int dxs[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int dys[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const double w = cres * fmin;
  const size_t ring = static_cast<size_t>(std::ceil(cres * std::sqrt(2.0) * fmax / w)) + 2;
  auto bucketOf = [w](float d) { return static_cast<long long>(std::floor(d / w)); };
  std::vector<int> order(seeds);
  std::sort(order.begin(), order.end(), [dist](int a, int b) { return dist[a] < dist[b]; });
  std::vector<std::vector<int>> buckets(ring);
  std::vector<uint8_t> settled(ar.cells(), 0);
  size_t next_seed = 0, queued = 0;
  long long cur = bucketOf(dist[order[0]]);
  while (queued > 0 || next_seed < order.size())
  {
    if (queued == 0)
      cur = std::max(cur, bucketOf(dist[order[next_seed]]));
    for (; next_seed < order.size() && bucketOf(dist[order[next_seed]]) <= cur; ++next_seed)
    {
      buckets[static_cast<size_t>(cur % static_cast<long long>(ring))].push_back(order[next_seed]);
      ++queued;
    }
    std::vector<int>& b = buckets[static_cast<size_t>(cur % static_cast<long long>(ring))];
    for (size_t k = 0; k < b.size(); ++k)  // by index: a rounding step may append to this very bucket
    {
      const int u = b[k];
      --queued;
      if (settled[static_cast<size_t>(u)])
        continue;  // an older entry: the cell was lowered and settled in an earlier bucket
      settled[static_cast<size_t>(u)] = 1;
      const float du = dist[u];
      const int wi = ar.win[static_cast<size_t>(u)];
      const int x = wi % ww, y = wi / ww;
      for (int q = 0; q < 8; ++q)
      {
        const int nx = x + dxs[q], ny = y + dys[q];
        if (nx < 0 || ny < 0 || nx >= ww || ny >= wh)
          continue;
        const int nl = ar.local[static_cast<size_t>(ny * ww + nx)];
        if (nl < 0)
          continue;
        const float nd = du + steps[q] * ar.factor[static_cast<size_t>(nl)];
        if (nd < dist[nl])
        {
          dist[nl] = nd;
          const long long nb = std::max(cur, bucketOf(nd));
          buckets[static_cast<size_t>(nb % static_cast<long long>(ring))].push_back(nl);
          ++queued;
        }
      }
    }
    b.clear();
    ++cur;
  }
}

double DoorFields::atDoor(const Area& ar, const std::vector<float>& field, int slot)
{
  double best = std::numeric_limits<double>::infinity();
  if (slot < 0 || static_cast<size_t>(slot) >= ar.seeds.size() || field.size() != ar.cells())
    return best;
  for (int li : ar.seeds[static_cast<size_t>(slot)])
    best = std::min(best, static_cast<double>(field[static_cast<size_t>(li)]));
  return best;
}

int DoorFields::localNear(const Area& ar, const Vec2& p) const
{
  const GridGeometry& g = grid_->geometry();
  const int cx = static_cast<int>(std::floor((p.x - g.origin_x) / coarse_.resolution));
  const int cy = static_cast<int>(std::floor((p.y - g.origin_y) / coarse_.resolution));
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (int r = 0; r <= 2 && best < 0; ++r)
    for (int y = cy - r; y <= cy + r; ++y)
      for (int x = cx - r; x <= cx + r; ++x)
      {
        if (!ar.window.contains(x, y))
          continue;
        const int l = ar.local[static_cast<size_t>((y - ar.window.y0) * ar.window.width() + (x - ar.window.x0))];
        if (l < 0)
          continue;
        const double d = std::hypot(x - cx, y - cy);
        if (d < bd)
        {
          bd = d;
          best = l;
        }
      }
  return best;
}

std::vector<float> DoorFields::fieldFrom(int a, const Vec2& p)
{
  std::vector<float> out;
  const Area* ar = area(a);
  if (!ar || ar->cells() == 0)
    return out;
  const int best = localNear(*ar, p);
  if (best < 0)
    return out;
  out.assign(ar->cells(), kInf);
  dijkstra(*ar, std::vector<int>(1, best), out.data());
  return out;
}

std::vector<float> DoorFields::fieldFromSeeds(int a, const std::vector<std::pair<int, float>>& seeds) const
{
  std::vector<float> out;
  const Area* ar = cached(a);
  if (!ar || ar->cells() == 0)
    return out;
  out.assign(ar->cells(), kInf);
  std::vector<int> from;
  from.reserve(seeds.size());
  for (const std::pair<int, float>& s : seeds)
  {
    if (s.first < 0 || static_cast<size_t>(s.first) >= ar->cells() || !(s.second < out[static_cast<size_t>(s.first)]))
      continue;
    out[static_cast<size_t>(s.first)] = s.second;
    from.push_back(s.first);
  }
  dijkstraFrom(*ar, from, out.data());
  return out;
}

}  // namespace nav
}  // namespace osmag
