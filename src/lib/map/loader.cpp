// Building an osmag::Map from OSM XML: a line-by-line port of src/osmag_llm/map/loader.py and resolve.py.
// The order of every loop, test and tie-break is the Python one; comments name the Python function.
#include "osmag_llm/map/loader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "osmag_llm/map/levels.h"
#include "osmag_llm/map/stable_id.h"
#include "pycompat.h"
#include "warnings.h"
#include "xml_io.h"

namespace osmag
{
namespace detail
{

namespace
{
// semantic_keys.py
const char* const kType = "osmAG:type";
const char* const kAreaType = "osmAG:areaType";
const char* const kAreaUsage = "osmAG:area_usage";
const char* const kParent = "osmAG:parent";
const char* const kFrom = "osmAG:from";
const char* const kTo = "osmAG:to";
const char* const kPassageType = "osmAG:passage_type";
const char* const kLevel = "level";
const char* const kHeight = "height";
const char* const kName = "name";
const char* const kRootName = "root";
const char* const kFurniturePrefix = "osmAG:furniture_";
const char* const kObjectName = "semantic_osmAG:object_name";
const char* const kObservedObject = "semantic_osmAG:observed_object";
const char* const kDescription = "semantic_osmAG:description";
const char* const kYaw = "semantic_osmAG:yaw";
const char* const kZ = "semantic_osmAG:z";
const char* const kStableId = "semantic_osmAG:id";

// resolve.py
constexpr double kOnBoundaryTol = 0.15;  // m: passage end point counts as on an area's wall
// One clear error for maps with projected coordinates (loader.py PROJECTED_XY, the same text).
const char* const kProjectedXY =
    "has projected x/y (UTM metres) instead of lat/lon: a file of the osmAG authors' tools in a projected "
    "frame, which this model does not read; convert every node's x/y to WGS84 lat/lon attributes with the "
    "map's UTM zone (e.g. pyproj EPSG:326<zone> -> EPSG:4326) and load the converted file";
constexpr double kContainTol = 0.05;     // m: child vertex counts as inside its parent
const double kSideProbes[3] = { 0.05, 0.2, 0.5 };  // m: probe distances either side of a passage's midpoint

std::string tagOr(const Tags& tags, const char* key, const std::string& dflt = std::string())
{
  auto it = tags.find(key);
  return it == tags.end() ? dflt : it->second;
}

bool hasTag(const Tags& tags, const char* key)
{
  return tags.find(key) != tags.end();
}

Tags tagsOf(const XmlElement& el)
{
  Tags out;
  for (const XmlElement& t : el.children)
  {
    if (t.name != "tag")
      continue;
    const std::string* k = t.get("k");
    if (!k)
      continue;
    const std::string* v = t.get("v");
    out[*k] = v ? *v : std::string();
  }
  return out;
}

struct ResolvedRef
{
  int area = -1;
  RefHow how = RefHow::None;
};

}  // namespace

class MapBuilder
{
public:
  MapBuilder(const std::string& path) : path_(path) { m_.path_ = path; }

  Map build(const XmlElement& root);

private:
  void warn(const char* code, const std::string& msg, const std::string& element, int line)
  {
    m_.warnings_.push_back(MapWarning{ code, msg, element, line });
  }
  [[noreturn]] void fail(const std::string& msg, int line, const std::string& element)
  {
    throw MapError(msg, path_, line, element);
  }

  double coord(const XmlElement& el, const char* attr, double lo, double hi);
  bool floatTag(const Tags& tags, const char* key, const std::string& element, int line, double* out);
  void addArea(const std::string& wid, const std::string& name, const std::string& elabel,
               const std::vector<std::string>& refs, Tags tags, int line);
  void addPassage(const std::string& wid, const std::string& name, const std::string& elabel,
                  const std::vector<std::string>& refs, Tags tags, int line);

  // resolve.py
  ResolvedRef resolveRef(const std::string& value, const std::vector<std::string>& levels, int exclude) const;
  std::string describeFailure(const std::string& value) const;
  void resolveParents();
  void breakCycles();
  int inferParent(size_t child) const;
  std::vector<int> wallCandidates(const Passage& p) const;
  std::vector<int> sideAreas(const Passage& p) const;
  void resolvePassages();
  // loader.py
  void inheritAreaLevels();
  void passageLevels();
  void duplicateNames();
  void areaIds();
  std::unordered_map<std::string, std::string> explicitIds(
      const std::vector<std::tuple<std::string, const Tags*, std::string, int>>& elems);
  void semanticNodes();
  void finish();

  const Node& nodeOf(const std::string& id) const
  {
    return m_.nodes_[static_cast<size_t>(m_.node_index_.at(id))];
  }

  std::string path_;
  Map m_;
  std::vector<std::vector<std::string>> raw_levels_;  // per area: split_levels(level_raw)
  std::unordered_map<std::string, std::vector<int>> by_name_;  // area name -> indices, file order (resolve by name)
};

// ---------------------------------------------------------------------------------------------- helpers
double MapBuilder::coord(const XmlElement& el, const char* attr, double lo, double hi)
{
  const std::string* raw = el.get(attr);
  const std::string* id = el.get("id");
  const std::string elabel = "node " + (id ? *id : std::string("?"));
  if (!raw)
  {
    if (!el.get("lat") && !el.get("lon") && el.get("x") && el.get("y"))
      fail(kProjectedXY, el.line, elabel);
    fail(std::string("missing ") + attr, el.line, elabel);
  }
  double v;
  if (!py::parseFloat(*raw, &v))
    fail(std::string(attr) + " '" + *raw + "' is not a number", el.line, elabel);
  if (!std::isfinite(v) || v < lo || v > hi)
    fail(std::string(attr) + " " + *raw + " is out of range [" + py::formatG(lo) + ", " + py::formatG(hi) + "]",
         el.line, elabel);
  return v;
}

bool MapBuilder::floatTag(const Tags& tags, const char* key, const std::string& element, int line, double* out)
{
  auto it = tags.find(key);
  if (it == tags.end())
    return false;
  double v;
  if (py::parseFloat(it->second, &v) && std::isfinite(v))
  {
    *out = v;
    return true;
  }
  warn(warn::kBadValue, std::string(key) + "='" + it->second + "' is not a number; ignored", element, line);
  return false;
}

// ---------------------------------------------------------------------------------------------- build_map
Map MapBuilder::build(const XmlElement& root)
{
  std::vector<const XmlElement*> node_els, way_els;
  for (const XmlElement& c : root.children)
  {
    if (c.name == "node")
      node_els.push_back(&c);
    else if (c.name == "way")
      way_els.push_back(&c);
  }
  if (node_els.empty())
    fail("no <node> elements: not an osmAG map", root.line, "<osm>");

  // ---- nodes and origin
  m_.nodes_.reserve(node_els.size());
  bool have_origin = false;
  double olat = 0.0, olon = 0.0;
  for (const XmlElement* el : node_els)
  {
    const std::string* nid = el->get("id");
    if (!nid || nid->empty())
      fail("node without id", el->line, "node");
    if (m_.node_index_.count(*nid))
      fail("duplicate node id", el->line, "node " + *nid);
    Node n;
    n.id = *nid;
    n.lat = coord(*el, "lat", -90.0, 90.0);
    n.lon = coord(*el, "lon", -180.0, 180.0);
    n.tags = tagsOf(*el);
    n.line = el->line;
    if (!have_origin && tagOr(n.tags, kName) == kRootName && hasTag(n.tags, kName))
    {
      have_origin = true;
      olat = n.lat;
      olon = n.lon;
    }
    m_.node_index_.emplace(n.id, static_cast<int>(m_.nodes_.size()));
    m_.nodes_.push_back(std::move(n));
  }
  m_.origin_source_ = OriginSource::Root;
  if (!have_origin)
  {
    olat = m_.nodes_.front().lat;
    olon = m_.nodes_.front().lon;
    m_.origin_source_ = OriginSource::FirstNode;
    warn(warn::kNoRoot, "no node tagged name=root; the first node (" + m_.nodes_.front().id + ") is the origin",
         "<osm>", root.line);
  }
  m_.frame_ = GeoFrame(olat, olon);
  for (Node& n : m_.nodes_)
  {
    const Point p = m_.frame_.forward(n.lat, n.lon);
    n.x = p.x;
    n.y = p.y;
  }

  // ---- ways
  std::vector<bool> referenced(m_.nodes_.size(), false);
  std::unordered_set<std::string> way_ids;
  for (const XmlElement* el : way_els)
  {
    const std::string* wid_p = el->get("id");
    if (!wid_p || wid_p->empty())
      fail("way without id", el->line, "way");
    const std::string wid = *wid_p;
    if (!way_ids.insert(wid).second)
      fail("duplicate way id", el->line, "way " + wid);
    Tags tags = tagsOf(*el);
    std::vector<std::string> refs;
    for (const XmlElement& nd : el->children)
    {
      if (nd.name != "nd")
        continue;
      const std::string* ref = nd.get("ref");
      auto it = ref ? m_.node_index_.find(*ref) : m_.node_index_.end();
      if (it == m_.node_index_.end())
        fail("references node " + (ref ? *ref : std::string("None")) + " which does not exist", nd.line,
             "way " + wid);
      refs.push_back(*ref);
      referenced[static_cast<size_t>(it->second)] = true;
    }
    const std::string name = tagOr(tags, kName);
    const std::string elabel = name.empty() ? "way " + wid : "way " + wid + " '" + name + "'";
    const std::string wtype = tagOr(tags, kType);
    if (wtype == "area")
    {
      addArea(wid, name, elabel, refs, std::move(tags), el->line);
    }
    else if (wtype == "passage")
    {
      addPassage(wid, name, elabel, refs, std::move(tags), el->line);
    }
    else
    {
      bool furniture = false;
      for (const auto& kv : tags)
        if (kv.first.compare(0, std::strlen(kFurniturePrefix), kFurniturePrefix) == 0)
        {
          furniture = true;
          break;
        }
      if (furniture)
      {
        Furniture f;
        f.id = wid;
        f.name = tagOr(tags, "osmAG:furniture_name", name);
        f.furniture_type = tagOr(tags, "osmAG:furniture_type");
        f.node_ids = refs;
        for (const std::string& r : refs)
          f.polygon.push_back(nodeOf(r).point());
        f.closed = refs.size() > 2 && refs.front() == refs.back();
        if (f.closed)
          f.polygon.pop_back();
        f.parent_ref = tagOr(tags, kParent);
        f.tags = std::move(tags);
        f.line = el->line;
        m_.furniture_.push_back(std::move(f));
      }
    }
  }

  for (size_t i = 0; i < m_.nodes_.size(); ++i)
  {
    const Node& n = m_.nodes_[i];
    if (!referenced[i] && n.tags.empty())
      warn(warn::kUnreferencedNode, "untagged node used by no way", "node " + n.id, n.line);
  }

  // ---- references, levels
  for (size_t i = 0; i < m_.areas_.size(); ++i)
    by_name_[m_.areas_[i].name].push_back(static_cast<int>(i));
  resolveParents();
  inheritAreaLevels();
  resolvePassages();
  passageLevels();
  duplicateNames();
  areaIds();
  semanticNodes();
  for (MapWarning& w : geometryWarnings(m_.areas_, m_.passages_))
    m_.warnings_.push_back(std::move(w));
  finish();
  return std::move(m_);
}

void MapBuilder::addArea(const std::string& wid, const std::string& name, const std::string& elabel,
                         const std::vector<std::string>& refs, Tags tags, int line)
{
  std::vector<std::string> ring(refs);
  if (ring.size() >= 2 && ring.front() == ring.back())
    ring.pop_back();
  else if (!ring.empty())
    warn(warn::kUnclosedRing, "area ring is not closed; closed it", elabel, line);
  std::vector<std::string> distinct;
  for (const std::string& r : ring)
    if (distinct.empty() || distinct.back() != r)
      distinct.push_back(r);
  if (distinct.size() > 1 && distinct.front() == distinct.back())
    distinct.pop_back();
  Polygon pts;
  pts.reserve(distinct.size());
  for (const std::string& r : distinct)
    pts.push_back(nodeOf(r).point());
  std::vector<std::pair<double, double>> uniq;
  uniq.reserve(pts.size());
  for (const Point& p : pts)
    uniq.emplace_back(p.x, p.y);
  std::sort(uniq.begin(), uniq.end());
  uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
  if (uniq.size() < 3)
    fail("area has " + std::to_string(uniq.size()) + " distinct points, needs at least 3", line, elabel);
  Area a;
  a.id = wid;
  a.name = name;
  a.level_raw = py::strip(tagOr(tags, kLevel));
  a.levels = splitLevels(tagOr(tags, kLevel));
  a.area_type = tagOr(tags, kAreaType);
  a.usage = tagOr(tags, kAreaUsage);
  a.node_ids = std::move(distinct);
  a.polygon = std::move(pts);
  a.bbox = BBox::of(a.polygon);
  a.line = line;
  a.parent_ref = py::strip(tagOr(tags, kParent));
  a.description = tagOr(tags, kDescription);
  a.has_height = floatTag(tags, kHeight, elabel, line, &a.height);
  a.area_m2 = polygonArea(a.polygon);
  a.tags = std::move(tags);
  raw_levels_.push_back(a.levels);
  m_.area_index_.emplace(a.id, static_cast<int>(m_.areas_.size()));
  m_.areas_.push_back(std::move(a));
}

void MapBuilder::addPassage(const std::string& wid, const std::string& name, const std::string& elabel,
                            const std::vector<std::string>& refs, Tags tags, int line)
{
  const std::set<std::string> uniq(refs.begin(), refs.end());
  if (refs.size() < 2 || (refs.front() == refs.back() && uniq.size() < 2))
    fail("passage has " + std::to_string(uniq.size()) + " distinct nodes, needs 2", line, elabel);
  if (refs.size() > 2)
    warn(warn::kPassageExtraNodes, "passage has " + std::to_string(refs.size()) + " nodes; its end points are used",
         elabel, line);
  Passage p;
  p.id = wid;
  p.name = name;
  p.level_raw = py::strip(tagOr(tags, kLevel));
  p.levels = splitLevels(tagOr(tags, kLevel));
  p.passage_type = tagOr(tags, kPassageType);
  p.node_ids = { refs.front(), refs.back() };
  p.a = nodeOf(refs.front()).point();
  p.b = nodeOf(refs.back()).point();
  p.line = line;
  p.from_ref = py::strip(tagOr(tags, kFrom));
  p.to_ref = py::strip(tagOr(tags, kTo));
  p.tags = std::move(tags);
  m_.passage_index_.emplace(p.id, static_cast<int>(m_.passages_.size()));
  m_.passages_.push_back(std::move(p));
}

// ---------------------------------------------------------------------------------------------- resolve.py
ResolvedRef MapBuilder::resolveRef(const std::string& value, const std::vector<std::string>& levels,
                                   int exclude) const
{
  ResolvedRef r;
  if (value.empty())
    return r;  // (None, NONE)
  auto it = m_.area_index_.find(value);
  if (it != m_.area_index_.end() && it->second != exclude)
  {
    r.area = it->second;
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
      int hit = -1;
      if (lv.empty())
      {
        hit = m_.areaAt(q);
      }
      else
      {
        for (const std::string& level : lv)
        {
          hit = m_.areaAt(q, level);
          if (hit >= 0)
            break;
        }
      }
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

void MapBuilder::resolvePassages()
{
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

// ---------------------------------------------------------------------------------------------- loader.py
void MapBuilder::inheritAreaLevels()
{
  const size_t n = m_.areas_.size();
  std::vector<bool> done(n, false);
  std::vector<std::vector<std::string>> eff(n);
  // _inherit_area_levels: the nearest ancestor's levels, else "0"; iterative, no depth limit (chains are acyclic)
  std::vector<size_t> chain;
  for (size_t i = 0; i < n; ++i)
  {
    chain.clear();
    int cur = static_cast<int>(i);
    while (cur >= 0 && !done[static_cast<size_t>(cur)] && m_.areas_[static_cast<size_t>(cur)].levels.empty())
    {
      chain.push_back(static_cast<size_t>(cur));
      cur = m_.areas_[static_cast<size_t>(cur)].parent;
    }
    std::vector<std::string> lv{ kDefaultLevel };
    if (cur >= 0)
    {
      const size_t c = static_cast<size_t>(cur);
      if (!done[c])
      {
        eff[c] = m_.areas_[c].levels;
        done[c] = true;
      }
      lv = eff[c];
    }
    for (size_t x : chain)
    {
      eff[x] = lv;
      done[x] = true;
    }
  }
  for (size_t i = 0; i < n; ++i)
    m_.areas_[i].levels = eff[i];
}

void MapBuilder::passageLevels()
{
  for (Passage& p : m_.passages_)
  {
    if (!p.levels.empty())
      continue;
    static const std::vector<std::string> kNone;
    const std::vector<std::string>& fa = p.from >= 0 ? m_.areas_[static_cast<size_t>(p.from)].levels : kNone;
    const std::vector<std::string>& ta = p.to >= 0 ? m_.areas_[static_cast<size_t>(p.to)].levels : kNone;
    std::vector<std::string> both;
    for (const std::string& lv : fa)
      if (hasLevel(ta, lv))
        both.push_back(lv);
    if (!both.empty())
      p.levels = both;
    else if (!fa.empty())
      p.levels = fa;
    else if (!ta.empty())
      p.levels = ta;
    else
      p.levels = { kDefaultLevel };
  }
}

void MapBuilder::duplicateNames()
{
  std::map<std::pair<std::string, std::string>, size_t> seen;
  for (size_t i = 0; i < m_.areas_.size(); ++i)
  {
    const Area& a = m_.areas_[i];
    if (a.name.empty())
      continue;
    for (const std::string& lv : a.levels)
    {
      const auto key = std::make_pair(a.name, lv);
      auto it = seen.find(key);
      if (it != seen.end() && m_.areas_[it->second].id != a.id)
      {
        warn(warn::kDuplicateName,
             "area name '" + a.name + "' on level " + lv + " is also used by way " + m_.areas_[it->second].id,
             a.label(), a.line);
        break;
      }
      seen[key] = i;
    }
  }
}

std::unordered_map<std::string, std::string> MapBuilder::explicitIds(
    const std::vector<std::tuple<std::string, const Tags*, std::string, int>>& elems)
{
  std::unordered_map<std::string, std::string> out, used;
  for (const auto& e : elems)
  {
    const std::string v = py::strip(tagOr(*std::get<1>(e), kStableId));
    if (v.empty())
      continue;
    auto it = used.find(v);
    if (it != used.end())
    {
      warn(warn::kDuplicateStableId,
           std::string(kStableId) + " '" + v + "' is also used by " + it->second + "; derived id used",
           std::get<2>(e), std::get<3>(e));
      continue;
    }
    used.emplace(v, std::get<2>(e));
    out[std::get<0>(e)] = v;
  }
  return out;
}

void MapBuilder::areaIds()
{
  std::vector<StableIdRequest> req;
  req.reserve(m_.areas_.size());
  for (const Area& a : m_.areas_)
  {
    double lat = 0.0, lon = 0.0;
    for (const std::string& nid : a.node_ids)
      lat += nodeOf(nid).lat;
    for (const std::string& nid : a.node_ids)
      lon += nodeOf(nid).lon;
    const double n = static_cast<double>(a.node_ids.size());
    req.push_back(StableIdRequest{ a.id, areaKey(a.name, a.level_raw, lat / n, lon / n), "r" });
  }
  const std::vector<std::string> ids = assignStableIds(req);
  std::vector<std::tuple<std::string, const Tags*, std::string, int>> elems;
  for (const Area& a : m_.areas_)
    elems.emplace_back(a.id, &a.tags, a.label(), a.line);
  const auto expl = explicitIds(elems);
  for (size_t i = 0; i < m_.areas_.size(); ++i)
  {
    auto it = expl.find(m_.areas_[i].id);
    m_.areas_[i].sid = it != expl.end() ? it->second : ids[i];
  }
}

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
    req.push_back(StableIdRequest{ n.id, nodeKey(toString(f.kind), f.label, py::strip(tagOr(n.tags, kLevel)), n.lat, n.lon),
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
      int cand = -1;
      if (levels.empty())
      {
        cand = m_.areaAt(p);
      }
      else
      {
        for (const std::string& lv : levels)
        {
          cand = m_.areaAt(p, lv);
          if (cand >= 0)
            break;
        }
      }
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
        warn(warn::kSemanticNoRoom, "lies in no area" + (levels.empty() ? std::string() : " on level " + joinLevels(levels)),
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

void MapBuilder::finish()
{
  const size_t n = m_.areas_.size();
  m_.children_.assign(n, std::vector<int>());
  for (size_t i = 0; i < n; ++i)
  {
    Area& a = m_.areas_[i];
    a.parent_id = a.parent >= 0 ? m_.areas_[static_cast<size_t>(a.parent)].id : std::string();
    if (a.parent >= 0)
      m_.children_[static_cast<size_t>(a.parent)].push_back(static_cast<int>(i));
  }
  for (Passage& p : m_.passages_)
  {
    p.from_id = p.from >= 0 ? m_.areas_[static_cast<size_t>(p.from)].id : std::string();
    p.to_id = p.to >= 0 ? m_.areas_[static_cast<size_t>(p.to)].id : std::string();
  }
  for (SemanticNode& s : m_.semantic_)
    s.room_id = s.room >= 0 ? m_.areas_[static_cast<size_t>(s.room)].id : std::string();
  m_.graph_ = PassageGraph(m_.areas_, m_.passages_);
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------- public API
Map loadMapFromString(const std::string& data, const std::string& path)
{
  const detail::XmlElement root = detail::parseXml(data, path);
  detail::MapBuilder b(path);
  return b.build(root);
}

Map loadMap(const std::string& path, const LoadOptions& options)
{
  const std::string data = detail::readFileLimited(path, options.max_bytes);
  const detail::XmlElement root = detail::parseXml(data, path);
  detail::MapBuilder b(path);
  return b.build(root);
}

}  // namespace osmag
