// The hierarchical planner's route heuristic: what it estimates and why chained fields, in route_heuristic.h.
#include "route_heuristic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace osmag
{
namespace nav
{

namespace
{
const float kInf = std::numeric_limits<float>::infinity();
}  // namespace

RouteHeuristic::RouteHeuristic(const DoorFields* f, const std::vector<int32_t>& labels, size_t areas,
                               double per_door, double scale, bool chain, const std::vector<uint8_t>& convex,
                               size_t dijkstra_cells)
  : f_(f), labels_(labels), per_door_(per_door), scale_(scale > 0.0 ? scale : 1.0), chain_(chain), convex_(convex),
    dijkstra_cells_(dijkstra_cells), exits_(areas),
    key_(areas, std::numeric_limits<double>::infinity()), ready_(areas, 1), area_(areas, nullptr), combined_(areas),
    done_(areas), seeds_(areas), loose_(areas)
{
}

void RouteHeuristic::setGoal(int area, const DoorFields::Area* ar, double goal_cx, double goal_cy,
                             const std::vector<float>& estimate)
{
  const size_t a = static_cast<size_t>(area);
  key_[a] = -1.0;
  ready_[a] = 1;
  goal_area_ = area;
  goal_cx_ = goal_cx;
  goal_cy_ = goal_cy;
  if (!ar || ar->cells() == 0)
    return;
  if (estimate.size() == ar->cells())
    add(area, ar, estimate.data(), -per_door_);
  else
  {
    area_[a] = ar;
    combined_[a].assign(ar->cells(), 0.0f);
  }
  done_[a].assign(ar->cells(), 0);
}

void RouteHeuristic::addArea(int area, std::vector<Exit> exits, double best_rest)
{
  const size_t a = static_cast<size_t>(area);
  exits_[a] = std::move(exits);
  key_[a] = best_rest;
  ready_[a] = 0;
}

void RouteHeuristic::add(int area, const DoorFields::Area* ar, const float* field, double rest) const
{
  std::vector<float>& c = combined_[static_cast<size_t>(area)];
  if (!area_[static_cast<size_t>(area)])
  {
    area_[static_cast<size_t>(area)] = ar;
    c.assign(ar->cells(), kInf);
  }
  const float r = static_cast<float>(rest);
  const float sc = static_cast<float>(scale_);
  for (size_t i = 0; i < c.size(); ++i)
    c[i] = std::min(c[i], std::max(0.0f, sc * (field[i] + r)));
}

int RouteHeuristic::sameCell(const DoorFields::Area& ar, const DoorFields::Area& other, int li)
{
  const int wi = other.win[static_cast<size_t>(li)];
  const int cx = other.window.x0 + wi % other.window.width(), cy = other.window.y0 + wi / other.window.width();
  if (!ar.window.contains(cx, cy))
    return -1;
  return ar.local[static_cast<size_t>((cy - ar.window.y0) * ar.window.width() + (cx - ar.window.x0))];
}

void RouteHeuristic::prepare(int area) const
{
  const size_t a = static_cast<size_t>(area);
  ready_[a] = 1;
  const DoorFields::Area* ar = f_->cached(area);
  if (!ar || ar->cells() == 0)
    return;
  for (const Exit& e : exits_[a])
    add(area, ar, &ar->fields[static_cast<size_t>(e.slot) * ar->cells()], e.rest - per_door_ * (1 + e.doors));
  if (!area_[a])
    return;
  done_[a].assign(ar->cells(), 0);
  if (!chain_)
    return;
  // the chained bound's seeds: the exit doors' cells, at the next area's estimate there (areas nearer the goal
  // only, so the recursion ends at the goal's area)
  const double per_door = per_door_ / f_->coarseResolution();
  for (const Exit& e : exits_[a])
  {
    const size_t o = static_cast<size_t>(e.other);
    if (!(key_[o] < key_[a]))
    {
      loose_[a].push_back(&e);
      continue;
    }
    if (!ready_[o])
      prepare(e.other);
    const DoorFields::Area* oar = area_[o];
    size_t added = 0;
    if (oar)
      for (int li : ar->seeds[static_cast<size_t>(e.slot)])
      {
        const int lo = sameCell(*oar, *ar, li);
        if (lo < 0)
          continue;
        const float v = value(e.other, lo);
        if (!std::isfinite(v))
          continue;
        const int wi = ar->win[static_cast<size_t>(li)];
        seeds_[a].push_back(Seed{li, static_cast<float>(ar->window.x0 + wi % ar->window.width() + 0.5),
                                 static_cast<float>(ar->window.y0 + wi / ar->window.width() + 0.5),
                                 static_cast<float>(v / scale_ / f_->coarseResolution() - per_door)});
        ++added;
      }
    if (!added)
      loose_[a].push_back(&e);
  }
  if (!seeds_[a].empty() && !(a < convex_.size() && convex_[a]) && ar->cells() <= dijkstra_cells_)
    chainByDijkstra(area, *ar);
}

void RouteHeuristic::chainByDijkstra(int area, const DoorFields::Area& ar) const
{
  const size_t a = static_cast<size_t>(area);
  const double cres = f_->coarseResolution();
  std::vector<std::pair<int, float>> from;
  from.reserve(seeds_[a].size());
  for (const Seed& s : seeds_[a])
    from.push_back(std::make_pair(s.li, static_cast<float>(s.value * cres)));
  const std::vector<float> d = f_->fieldFromSeeds(area, from);
  if (d.size() != ar.cells())
    return;
  std::vector<float>& c = combined_[a];
  const float sc = static_cast<float>(scale_);
  for (size_t i = 0; i < c.size(); ++i)
  {
    float best = d[i];
    for (const Exit* e : loose_[a])
      best = std::min(best, static_cast<float>(ar.fields[static_cast<size_t>(e->slot) * ar.cells() + i] + e->rest -
                                               per_door_ * (1 + e->doors)));
    if (std::isfinite(best))
      c[i] = std::max(c[i], std::max(0.0f, sc * best));
  }
  done_[a].assign(ar.cells(), 1);
}

float RouteHeuristic::value(int area, int li) const
{
  const size_t a = static_cast<size_t>(area);
  if (!ready_[a])
    prepare(area);
  std::vector<float>& c = combined_[a];
  if (c.empty())
    return kInf;
  std::vector<uint8_t>& done = done_[a];
  if (done[static_cast<size_t>(li)])
    return c[static_cast<size_t>(li)];
  return chained(area, li);
}

float RouteHeuristic::chained(int area, int li) const
{
  const size_t a = static_cast<size_t>(area);
  std::vector<float>& c = combined_[a];
  done_[a][static_cast<size_t>(li)] = 1;
  if (!chain_)
    return c[static_cast<size_t>(li)];
  const DoorFields::Area* ar = area_[a];
  const int wi = ar->win[static_cast<size_t>(li)];
  const double x = ar->window.x0 + wi % ar->window.width() + 0.5, y = ar->window.y0 + wi / ar->window.width() + 0.5;
  const double k = std::sqrt(2.0) - 1.0;
  double best = std::numeric_limits<double>::infinity();
  if (area == goal_area_)
  {
    const double dx = std::abs(x - goal_cx_), dy = std::abs(y - goal_cy_);
    best = std::max(dx, dy) + k * std::min(dx, dy);
  }
  for (const Seed& s : seeds_[a])
  {
    const double dx = std::abs(x - s.cx), dy = std::abs(y - s.cy);
    best = std::min(best, s.value + std::max(dx, dy) + k * std::min(dx, dy));
  }
  best *= f_->coarseResolution();
  for (const Exit* e : loose_[a])  // exits not chained: the path may leave through them
    best = std::min(best, ar->fields[static_cast<size_t>(e->slot) * ar->cells() + static_cast<size_t>(li)] +
                              e->rest - per_door_ * (1 + e->doors));
  if (std::isfinite(best))
  {
    const float chained = static_cast<float>(std::max(0.0, scale_ * best));
    if (!(c[static_cast<size_t>(li)] >= chained))
      c[static_cast<size_t>(li)] = chained;
  }
  return c[static_cast<size_t>(li)];
}

double RouteHeuristic::estimate(int index, int x, int y) const
{
  const int32_t l = labels_[static_cast<size_t>(index)];
  if (l < 0)
    return 0.0;
  if (!ready_[static_cast<size_t>(l)])
    prepare(l);
  const DoorFields::Area* ar = area_[static_cast<size_t>(l)];
  if (!ar)
    return 0.0;
  const int li = f_->localOf(*ar, x, y);
  if (li < 0)
    return 0.0;
  const int k = f_->factorK();
  const double u = (x + 0.5) / k - 0.5, v = (y + 0.5) / k - 0.5;
  const int cx = static_cast<int>(std::floor(u)), cy = static_cast<int>(std::floor(v));
  const double fu = u - cx, fv = v - cy;
  const CellWindow& w = ar->window;
  if (cx >= w.x0 && cy >= w.y0 && cx + 1 <= w.x1 && cy + 1 <= w.y1)
  {
    const size_t base = static_cast<size_t>((cy - w.y0) * w.width() + (cx - w.x0));
    const int q0 = ar->local[base], q1 = ar->local[base + 1];
    const int q2 = ar->local[base + static_cast<size_t>(w.width())];
    const int q3 = ar->local[base + static_cast<size_t>(w.width()) + 1];
    if (q0 >= 0 && q1 >= 0 && q2 >= 0 && q3 >= 0)
    {
      // the area is prepared (above): a corner's estimate is the memo, else made now
      const std::vector<float>& c = combined_[static_cast<size_t>(l)];
      const std::vector<uint8_t>& done = done_[static_cast<size_t>(l)];
      const bool memo = !c.empty() && done.size() == c.size();  // else value() says why there is none
      const auto at = [&](int q) {
        return !memo ? value(l, q) : done[static_cast<size_t>(q)] ? c[static_cast<size_t>(q)] : chained(l, q);
      };
      const double b =
          (1 - fu) * (1 - fv) * at(q0) + fu * (1 - fv) * at(q1) + (1 - fu) * fv * at(q2) + fu * fv * at(q3);
      if (std::isfinite(b))
        return b;
    }
  }
  const double val = value(l, li);  // the cell's own coarse cell where the four corners give no estimate
  return std::isfinite(val) ? val : 0.0;
}

}  // namespace nav
}  // namespace osmag
