// osmAG:parent / osmAG:from / osmAG:to resolution (the MapBuilder's resolve.py members): by id, by name (the
// level singles out one of several same-named areas), else inferred (parents by containment, passage ends from
// the areas beside the passage), and parent cycles broken.  A line-by-line port of src/osmag_llm/map/resolve.py;
// the order of every loop, test and tie-break is the Python one; comments name the Python function.
#include "loader_internal.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "osmag_llm/map/levels.h"
#include "warnings.h"

namespace osmag
{
namespace detail
{

namespace
{
// resolve.py
constexpr double kOnBoundaryTol = 0.15;  // m: passage end point counts as on an area's wall
constexpr double kContainTol = 0.05;     // m: child vertex counts as inside its parent
const double kSideProbes[3] = { 0.05, 0.2, 0.5 };  // m: probe distances either side of a passage's midpoint
}  // namespace

// ---------------------------------------------------------------------------------------------- resolve.py
ResolvedRef MapBuilder::resolveRef(const std::string& value, const std::vector<std::string>& levels,
                                   int exclude) const
{
  ResolvedRef r;
  if (value.empty())
    return r;  // (None, NONE)
  const int by_id = m_.areaIndex(value);
  if (by_id >= 0 && by_id != exclude)
  {
    r.area = by_id;
    r.how = RefHow::ById;
    return r;
  }
  std::vector<int> named;
  auto by = by_name_.find(value);
  if (by != by_name_.end())
    for (int i : by->second)
      if (i != exclude)
        named.push_back(i);
  if (named.size() == 1)
  {
    r.area = named[0];
    r.how = RefHow::ByName;
    return r;
  }
  if (named.size() > 1 && !levels.empty())
  {
    std::vector<int> same;
    for (int i : named)
    {
      const std::vector<std::string>& raw = raw_levels_[static_cast<size_t>(i)];
      if (levelsOverlap(raw.empty() ? m_.areas_[static_cast<size_t>(i)].levels : raw, levels))
        same.push_back(i);
    }
    if (same.size() == 1)
    {
      r.area = same[0];
      r.how = RefHow::ByName;
      return r;
    }
  }
  r.how = RefHow::Unresolved;
  return r;
}

std::string MapBuilder::describeFailure(const std::string& value) const
{
  // describe_failure: why `value` did not resolve
  auto by = by_name_.find(value);
  const size_t n = by == by_name_.end() ? 0 : by->second.size();
  if (n > 1)
    return "matches " + std::to_string(n) + " areas named '" + value + "' and the level does not single one out";
  return "matches no area";
}

void MapBuilder::resolveParents()
{
  for (size_t i = 0; i < m_.areas_.size(); ++i)
  {
    Area& a = m_.areas_[i];
    if (a.parent_ref.empty())
      continue;
    ResolvedRef r = resolveRef(a.parent_ref, raw_levels_[i], static_cast<int>(i));
    if (r.area < 0)
    {
      const int pid = inferParent(i);
      if (pid >= 0)
      {
        r.area = pid;
        r.how = RefHow::Inferred;
        warn(warn::kRefInferred, "osmAG:parent '" + a.parent_ref + "' " + describeFailure(a.parent_ref) +
                                     "; inferred parent " +
                                     m_.areas_[static_cast<size_t>(pid)].label() + " by containment",
             a.label(), a.line);
      }
      else
      {
        warn(warn::kRefUnresolved,
             "osmAG:parent '" + a.parent_ref + "' " + describeFailure(a.parent_ref) +
                 " and no containing area was found",
             a.label(),
             a.line);
      }
    }
    a.parent = r.area;
    a.parent_how = r.how;
    m_.ref_stats_.add(r.how);
  }
  breakCycles();
}

void MapBuilder::breakCycles()
{
  // _break_cycles: an area on a parent cycle loses its parent (the member first in file order); an area whose
  // chain only runs into a cycle keeps its own.  Linear: each area is walked once (0 new, 1 on chain, 2 done).
  const size_t n = m_.areas_.size();
  std::vector<char> state(n, 0);
  std::vector<int> dropped, chain;
  for (size_t i = 0; i < n; ++i)
  {
    if (state[i])
      continue;
    chain.clear();
    int cur = static_cast<int>(i);
    while (cur >= 0 && !state[static_cast<size_t>(cur)])
    {
      state[static_cast<size_t>(cur)] = 1;
      chain.push_back(cur);
      cur = m_.areas_[static_cast<size_t>(cur)].parent;
    }
    if (cur >= 0 && state[static_cast<size_t>(cur)] == 1)
    {
      auto it = std::find(chain.begin(), chain.end(), cur);
      dropped.push_back(*std::min_element(it, chain.end()));  // indices are file order
    }
    for (int x : chain)
      state[static_cast<size_t>(x)] = 2;
  }
  std::sort(dropped.begin(), dropped.end());
  for (int d : dropped)
  {
    Area& a = m_.areas_[static_cast<size_t>(d)];
    warn(warn::kRefUnresolved, "parent chain forms a cycle; parent dropped", a.label(), a.line);
    a.parent = -1;
    a.parent_how = RefHow::Unresolved;
  }
}

int MapBuilder::inferParent(size_t ci) const
{
  const Area& child = m_.areas_[ci];
  const std::vector<std::string>& lv = raw_levels_[ci];
  const Point probe = interiorPoint(child.polygon);
  // key: (rank, area_m2, id)
  bool found = false;
  std::tuple<int, double, std::string> best;
  int best_i = -1;
  for (size_t i = 0; i < m_.areas_.size(); ++i)
  {
    const Area& a = m_.areas_[i];
    if (i == ci || a.area_m2 <= child.area_m2 * 1.0001)
      continue;
    if (!lv.empty() && !a.level_raw.empty() && !levelsOverlap(raw_levels_[i], lv))
      continue;
    if (!pointInPolygon(probe, a.polygon, a.bbox))
      continue;
    size_t inside = 0;
    for (const Point& p : child.polygon)
      if (pointInOrOn(p, a.polygon, kContainTol))
        ++inside;
    if (static_cast<double>(inside) < 0.9 * static_cast<double>(child.polygon.size()))
      continue;
    // rooms prefer a structure parent (floor); structures only take structures
    if (child.isStructure() && !a.isStructure())
      continue;
    const int rank = child.isStructure() ? 0 : (a.isStructure() ? 0 : 1);
    auto key = std::make_tuple(rank, a.area_m2, a.id);
    if (!found || key < best)
    {
      found = true;
      best = key;
      best_i = static_cast<int>(i);
    }
  }
  return best_i;
}

std::vector<int> MapBuilder::wallCandidates(const Passage& p) const
{
  std::vector<std::pair<std::tuple<int, int, double, std::string>, int>> out;
  const std::vector<std::string> plv = splitLevels(p.level_raw);
  const std::set<std::string> ends(p.node_ids.begin(), p.node_ids.end());
  for (size_t i = 0; i < m_.areas_.size(); ++i)
  {
    const Area& a = m_.areas_[i];
    if (!p.level_raw.empty() && !a.levels.empty() &&
        !levelsOverlap(a.level_raw.empty() ? a.levels : raw_levels_[i], plv))
      continue;
    // boundary distance >= distance to the bounding box: skip areas whose box is too far from an end point
    if (a.bbox.distance(p.a) > kOnBoundaryTol || a.bbox.distance(p.b) > kOnBoundaryTol)
      continue;
    const double da = boundaryDistance(p.a, a.polygon);
    const double db = boundaryDistance(p.b, a.polygon);
    if (std::max(da, db) > kOnBoundaryTol)
      continue;
    int shares = 0;
    for (const std::string& nid : ends)
      if (std::find(a.node_ids.begin(), a.node_ids.end(), nid) != a.node_ids.end())
        ++shares;
    out.emplace_back(std::make_tuple(-shares, a.isStructure() ? 1 : 0, a.area_m2, a.id), static_cast<int>(i));
  }
  std::sort(out.begin(), out.end());
  std::vector<int> ids;
  ids.reserve(out.size());
  for (const auto& kv : out)
    ids.push_back(kv.second);
  return ids;
}

std::vector<int> MapBuilder::sideAreas(const Passage& p) const
{
  // _side_areas: the smallest area on each side of the passage (probes at the midpoint +- the normal).
  std::vector<int> out;
  const double dx = p.b.x - p.a.x, dy = p.b.y - p.a.y;
  const double L = std::pow(dx * dx + dy * dy, 0.5);
  if (L <= 0.0)
    return out;
  const double nx = -dy / L, ny = dx / L;
  const Point mid = p.midpoint();
  const std::vector<std::string> lv = splitLevels(p.level_raw);
  const double sgns[2] = { 1.0, -1.0 };
  for (double sgn : sgns)
  {
    for (double d : kSideProbes)
    {
      const Point q(mid.x + sgn * d * nx, mid.y + sgn * d * ny);
      const int hit = areaOnLevels(q, lv);
      if (hit >= 0)
      {
        if (std::find(out.begin(), out.end(), hit) == out.end())
          out.push_back(hit);
        break;
      }
    }
  }
  return out;
}

void MapBuilder::resetSpeller()
{
  std::set<std::string> have;
  for (const Area& a : m_.areas_)
    have.insert(a.levels.begin(), a.levels.end());
  area_levels_.assign(have.begin(), have.end());
  spelled_.clear();
}

std::string MapBuilder::spell(const std::string& level) const
{
  if (std::binary_search(area_levels_.begin(), area_levels_.end(), level))
    return level;
  auto it = spelled_.find(level);
  if (it != spelled_.end())
    return it->second;
  std::string out = level;
  for (const std::string& lv : area_levels_)
    if (sameLevel(lv, level))
    {
      out = lv;
      break;
    }
  spelled_.emplace(level, out);
  return out;
}

int MapBuilder::areaOnLevels(const Point& p, const std::vector<std::string>& levels) const
{
  if (levels.empty())
    return m_.areaAt(p);
  for (const std::string& level : levels)
  {
    const int hit = m_.areaAt(p, spell(level));
    if (hit >= 0)
      return hit;
  }
  return -1;
}

void MapBuilder::resolvePassages()
{
  resetSpeller();
  for (Passage& p : m_.passages_)
  {
    const std::vector<std::string> lv = splitLevels(p.level_raw);
    ResolvedRef f = resolveRef(p.from_ref, lv, -1);
    ResolvedRef t = resolveRef(p.to_ref, lv, f.area);
    if (f.area < 0 || t.area < 0)
    {
      std::vector<int> cands = sideAreas(p);
      for (int c : wallCandidates(p))
        if (std::find(cands.begin(), cands.end(), c) == cands.end())
          cands.push_back(c);
      if (f.area < 0)
        for (int c : cands)
          if (c != t.area)
          {
            f.area = c;
            f.how = RefHow::Inferred;
            break;
          }
      if (t.area < 0)
        for (int c : cands)
          if (c != f.area)
          {
            t.area = c;
            t.how = RefHow::Inferred;
            break;
          }
      struct Side
      {
        const char* side;
        const std::string* ref;
        ResolvedRef* r;
      };
      const Side sides[2] = { { "from", &p.from_ref, &f }, { "to", &p.to_ref, &t } };
      for (const Side& s : sides)
      {
        const std::string what = !s.ref->empty()
                                     ? "osmAG:" + std::string(s.side) + " '" + *s.ref + "' " + describeFailure(*s.ref)
                                     : "no osmAG:" + std::string(s.side);
        if (s.r->how == RefHow::Inferred)
        {
          warn(warn::kRefInferred, what + "; inferred " + m_.areas_[static_cast<size_t>(s.r->area)].label() +
                                       " from the areas either side of the passage",
               p.label(), p.line);
        }
        else if (s.r->area < 0)
        {
          s.r->how = RefHow::Unresolved;
          warn(warn::kRefUnresolved, what + " and no area beside the passage is left to infer it", p.label(), p.line);
        }
      }
    }
    p.from = f.area;
    p.from_how = f.how;
    p.to = t.area;
    p.to_how = t.how;
    m_.ref_stats_.add(f.how);
    m_.ref_stats_.add(t.how);
  }
}

}  // namespace detail
}  // namespace osmag
