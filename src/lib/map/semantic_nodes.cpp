// Semantic nodes (semantic_osmAG:object_name objects and semantic_osmAG:observed_object viewpoints): their stable
// ids, their room (osmAG:parent, else containment) and their values.  A line-by-line port of _split_observed and
// _semantic_nodes in src/osmag_llm/map/loader.py (the parent is resolved as in resolve.py).
#include "loader_internal.h"

#include <algorithm>
#include <unordered_set>

#include "osmag_llm/map/levels.h"
#include "osmag_llm/map/stable_id.h"
#include "pycompat.h"
#include "warnings.h"

namespace osmag
{
namespace detail
{

namespace
{
std::vector<std::string> splitObserved(const std::string& text)
{
  std::string t(text);
  for (char& c : t)
    if (c == ';' || c == '\n')
      c = ',';
  std::vector<std::string> items;
  size_t start = 0;
  while (start <= t.size())
  {
    size_t end = t.find(',', start);
    if (end == std::string::npos)
      end = t.size();
    const std::string part = py::strip(py::stripChars(py::strip(t.substr(start, end - start)), "."));
    if (!part.empty() && std::find(items.begin(), items.end(), part) == items.end())
      items.push_back(part);
    start = end + 1;
  }
  return items;
}
}  // namespace

void MapBuilder::semanticNodes()
{
  resetSpeller();  // "1.0" lies on level "1" (containment)
  struct Found
  {
    size_t node;
    SemanticKind kind;
    std::string label;
  };
  std::vector<Found> found;
  for (size_t i = 0; i < m_.nodes_.size(); ++i)
  {
    const Node& n = m_.nodes_[i];
    auto o = n.tags.find(kObjectName);
    if (o != n.tags.end())
    {
      found.push_back(Found{ i, SemanticKind::Object, py::strip(o->second) });
      continue;
    }
    auto v = n.tags.find(kObservedObject);
    if (v != n.tags.end())
      found.push_back(Found{ i, SemanticKind::Viewpoint, py::strip(v->second) });
  }
  std::vector<StableIdRequest> req;
  for (const Found& f : found)
  {
    const Node& n = m_.nodes_[f.node];
    req.push_back(StableIdRequest{
        n.id, nodeKey(toString(f.kind), f.label, py::strip(tagOr(n.tags, kLevel)), n.lat, n.lon),
        f.kind == SemanticKind::Object ? "o" : "v" });
  }
  const std::vector<std::string> ids = assignStableIds(req);
  std::vector<std::tuple<std::string, const Tags*, std::string, int>> elems;
  for (const Found& f : found)
  {
    const Node& n = m_.nodes_[f.node];
    elems.emplace_back(n.id, &n.tags, "node " + n.id, n.line);
  }
  const auto expl = explicitIds(elems);
  std::unordered_set<std::string> used;
  for (const Area& a : m_.areas_)
    used.insert(a.sid);
  for (size_t k = 0; k < found.size(); ++k)
  {
    const Found& f = found[k];
    const Node& n = m_.nodes_[f.node];
    const std::string elabel = "node " + n.id + " '" + py::prefixCodepoints(f.label, 40) + "'";
    if (f.label.empty())
      warn(warn::kBadValue,
           std::string(f.kind == SemanticKind::Object ? kObjectName : kObservedObject) +
               " is empty: the node names nothing",
           elabel, n.line);
    auto ex = expl.find(n.id);
    std::string sid = ex != expl.end() ? ex->second : ids[k];
    if (used.count(sid))
    {
      warn(warn::kDuplicateStableId, "stable id '" + sid + "' clashes; derived id used", elabel, n.line);
      sid = ids[k];
      if (used.count(sid))  // the derived id is taken too (by an explicit id): keep the node under a unique id
        sid += "~" + n.id;
    }
    used.insert(sid);
    const std::vector<std::string> levels = splitLevels(tagOr(n.tags, kLevel));
    const std::string parent_raw = tagOr(n.tags, kParent);
    ResolvedRef r = resolveRef(py::strip(parent_raw), levels, -1);
    const Point p = n.point();
    if (r.area >= 0)
    {
      const Area& room = m_.areas_[static_cast<size_t>(r.area)];
      if (!room.contains(p))
        warn(warn::kSemanticOutsideRoom, "lies outside its osmAG:parent " + room.label(), elabel, n.line);
    }
    else
    {
      const int cand = areaOnLevels(p, levels);
      if (cand >= 0)
      {
        if (!parent_raw.empty())
          warn(warn::kRefInferred, "osmAG:parent '" + parent_raw + "' " + describeFailure(parent_raw) + "; room " +
                                       m_.areas_[static_cast<size_t>(cand)].label() + " inferred by containment",
               elabel, n.line);
        r.area = cand;
        r.how = !parent_raw.empty() ? RefHow::Inferred : RefHow::Contained;
      }
      else
      {
        r.how = RefHow::Unresolved;
        warn(warn::kSemanticNoRoom,
             "lies in no area" + (levels.empty() ? std::string() : " on level " + joinLevels(levels)),
             elabel, n.line);
      }
    }
    if (!parent_raw.empty())
      m_.ref_stats_.add(r.how);
    SemanticNode s;
    s.id = n.id;
    s.sid = sid;
    s.kind = f.kind;
    s.label = f.label;
    s.observed = f.kind == SemanticKind::Object ? std::vector<std::string>{ f.label } : splitObserved(f.label);
    s.x = n.x;
    s.y = n.y;
    s.lat = n.lat;
    s.lon = n.lon;
    s.level = !levels.empty() ? levels[0]
                              : (r.area >= 0 ? m_.areas_[static_cast<size_t>(r.area)].levels[0] : kDefaultLevel);
    s.room = r.area;
    s.room_how = r.how;
    s.tags = n.tags;
    s.line = n.line;
    s.has_z = floatTag(n.tags, kZ, elabel, n.line, &s.z);
    s.has_yaw = floatTag(n.tags, kYaw, elabel, n.line, &s.yaw);
    // Python keys semantic_nodes by sid: a second node with the same sid replaces the first in place.
    auto it = m_.semantic_index_.find(sid);
    if (it != m_.semantic_index_.end())
    {
      m_.semantic_[static_cast<size_t>(it->second)] = std::move(s);
    }
    else
    {
      m_.semantic_index_.emplace(sid, static_cast<int>(m_.semantic_.size()));
      m_.semantic_.push_back(std::move(s));
    }
  }
}

}  // namespace detail
}  // namespace osmag
