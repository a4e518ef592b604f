// Building an osmag::Map from OSM XML: a line-by-line port of src/osmag_llm/map/loader.py (build_map and its
// helpers) and the entry points loadMap / loadMapFromString.  The MapBuilder is declared in loader_internal.h;
// reference resolution (resolve.py) is in resolve.cpp, the semantic nodes (_semantic_nodes) in semantic_nodes.cpp.
// The order of every loop, test and tie-break is the Python one; comments name the Python function.
#include "osmag_llm/map/loader.h"

#include "loader_internal.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <tuple>
#include <unordered_map>

#include "osmag_llm/map/levels.h"
#include "osmag_llm/map/stable_id.h"
#include "id_index.h"
#include "pycompat.h"
#include "warnings.h"
#include "xml_io.h"

namespace osmag
{
namespace detail
{

namespace
{
// One clear error for maps with projected coordinates (loader.py PROJECTED_XY, the same text).
const char* const kProjectedXY =
    "has projected x/y (UTM metres) instead of lat/lon: a file of the osmAG authors' tools in a projected "
    "frame, which this model does not read; convert every node's x/y to WGS84 lat/lon attributes with the "
    "map's UTM zone (e.g. pyproj EPSG:326<zone> -> EPSG:4326) and load the converted file";

}  // namespace

// ---------------------------------------------------------------------------------------------- helpers
double MapBuilder::coord(const XmlDoc& doc, const XmlElem& el, const char* attr, double lo, double hi)
{
  const StrRef* raw_ref = doc.get(el, attr);
  double v;
  if (raw_ref && py::parseFloat(raw_ref->data, raw_ref->size, &v) && std::isfinite(v) && v >= lo && v <= hi)
    return v;  // the common case: no element label built
  const StrRef* id = doc.get(el, "id");
  const std::string elabel = "node " + (id ? id->str() : std::string("?"));
  if (!raw_ref)
  {
    if (!doc.get(el, "lat") && !doc.get(el, "lon") && doc.get(el, "x") && doc.get(el, "y"))
      fail(kProjectedXY, el.line, elabel);
    fail(std::string("missing ") + attr, el.line, elabel);
  }
  const std::string raw = raw_ref->str();
  if (!py::parseFloat(raw, &v))
    fail(std::string(attr) + " '" + raw + "' is not a number", el.line, elabel);
  fail(std::string(attr) + " " + raw + " is out of range [" + py::formatG(lo) + ", " + py::formatG(hi) + "]",
       el.line, elabel);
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
Map MapBuilder::build(const XmlDoc& doc)
{
  const XmlElem& root = doc.root();
  std::vector<const XmlElem*> node_els, way_els;
  for (const XmlElem& c : doc.children(root))
  {
    if (c.name.is("node"))
      node_els.push_back(&c);
    else if (c.name.is("way"))
      way_els.push_back(&c);
  }
  if (node_els.empty())
    fail("no <node> elements: not an osmAG map", root.line, "<osm>");

  // ---- nodes and origin
  m_.nodes_.reserve(node_els.size());
  m_.node_index_.reserve(node_els.size());
  const auto nodeId = [this](int k) -> const std::string& { return m_.nodes_[static_cast<size_t>(k)].id; };
  std::vector<StrRef> keys;
  keys.reserve(node_els.size());
  for (const XmlElem* el : node_els)
    if (const StrRef* nid = doc.get(*el, "id"))
      keys.push_back(*nid);
  IdIndex node_ids(keys);  // the same as m_.node_index_, for the ways' lookups below
  bool have_origin = false;
  double olat = 0.0, olon = 0.0;
  for (const XmlElem* el : node_els)
  {
    const StrRef* nid = doc.get(*el, "id");
    if (!nid || nid->empty())
      fail("node without id", el->line, "node");
    if (node_ids.insert(*nid, static_cast<int>(m_.nodes_.size())) >= 0)
      fail("duplicate node id", el->line, "node " + nid->str());
    Node n;
    n.id = nid->str();
    n.lat = coord(doc, *el, "lat", -90.0, 90.0);
    n.lon = coord(doc, *el, "lon", -180.0, 180.0);
    n.tags = tagsOf(doc, *el);
    n.line = el->line;
    if (!have_origin && tagOr(n.tags, kName) == kRootName && hasTag(n.tags, kName))
    {
      have_origin = true;
      olat = n.lat;
      olon = n.lon;
    }
    m_.node_index_.insert(n.id, static_cast<int>(m_.nodes_.size()), nodeId);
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
  keys.clear();
  for (const XmlElem* el : way_els)
    if (const StrRef* wid = doc.get(*el, "id"))
      keys.push_back(*wid);
  IdIndex way_ids(keys);
  m_.areas_.reserve(way_els.size());  // ways are mostly areas and passages; unused capacity is never touched
  m_.passages_.reserve(way_els.size());
  m_.area_index_.reserve(way_els.size());
  m_.passage_index_.reserve(way_els.size());
  std::vector<int> ref_idx;  // a way's nodes, as indices into m_.nodes_ (one per id: equal indices are equal ids)
  for (const XmlElem* el : way_els)
  {
    const StrRef* wid_p = doc.get(*el, "id");
    if (!wid_p || wid_p->empty())
      fail("way without id", el->line, "way");
    const std::string wid = wid_p->str();
    if (way_ids.insert(*wid_p, 0) >= 0)
      fail("duplicate way id", el->line, "way " + wid);
    Tags tags = tagsOf(doc, *el);
    ref_idx.clear();
    for (const XmlElem& nd : doc.children(*el))
    {
      if (!nd.name.is("nd"))
        continue;
      const StrRef* ref = doc.get(nd, "ref");
      const int k = ref ? node_ids.find(*ref) : -1;
      if (k < 0)
        fail("references node " + (ref ? ref->str() : std::string("None")) + " which does not exist", nd.line,
             "way " + wid);
      ref_idx.push_back(k);
      referenced[static_cast<size_t>(k)] = true;
    }
    const std::string name = tagOr(tags, kName);
    const std::string elabel = name.empty() ? "way " + wid : "way " + wid + " '" + name + "'";
    const std::string wtype = tagOr(tags, kType);
    if (wtype == "area")
    {
      addArea(wid, name, elabel, ref_idx, std::move(tags), el->line);
    }
    else if (wtype == "passage")
    {
      addPassage(wid, name, elabel, ref_idx, std::move(tags), el->line);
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
        f.node_ids.reserve(ref_idx.size());
        for (int r : ref_idx)
          f.node_ids.push_back(nodeAt(r).id);
        for (int r : ref_idx)
          f.polygon.push_back(nodeAt(r).point());
        f.closed = ref_idx.size() > 2 && ref_idx.front() == ref_idx.back();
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
  by_name_.reserve(m_.areas_.size());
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
                         const std::vector<int>& idx, Tags tags, int line)
{
  // on node indices: one per id, so equal indices are equal ids
  std::vector<int> ring(idx);
  if (ring.size() >= 2 && ring.front() == ring.back())
    ring.pop_back();
  else if (!ring.empty())
    warn(warn::kUnclosedRing, "area ring is not closed; closed it", elabel, line);
  std::vector<int> distinct;
  distinct.reserve(ring.size());
  for (int r : ring)
    if (distinct.empty() || distinct.back() != r)
      distinct.push_back(r);
  if (distinct.size() > 1 && distinct.front() == distinct.back())
    distinct.pop_back();
  Polygon pts;
  pts.reserve(distinct.size());
  for (int r : distinct)
    pts.push_back(nodeAt(r).point());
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
  a.node_ids.reserve(distinct.size());
  for (int r : distinct)
    a.node_ids.push_back(nodeAt(r).id);
  a.polygon = std::move(pts);
  a.bbox = BBox::of(a.polygon);
  a.line = line;
  a.parent_ref = py::strip(tagOr(tags, kParent));
  a.description = tagOr(tags, kDescription);
  a.has_height = floatTag(tags, kHeight, elabel, line, &a.height);
  a.area_m2 = polygonArea(a.polygon);
  a.tags = std::move(tags);
  raw_levels_.push_back(a.levels);
  area_nodes_.push_back(std::move(distinct));
  m_.area_index_.insert(a.id, static_cast<int>(m_.areas_.size()),
                        [this](int k) -> const std::string& { return m_.areas_[static_cast<size_t>(k)].id; });
  m_.areas_.push_back(std::move(a));
}

void MapBuilder::addPassage(const std::string& wid, const std::string& name, const std::string& elabel,
                            const std::vector<int>& idx, Tags tags, int line)
{
  std::vector<int> sorted(idx);  // the distinct nodes (equal indices are equal ids)
  std::sort(sorted.begin(), sorted.end());
  const size_t n_uniq = static_cast<size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  if (idx.size() < 2 || (idx.front() == idx.back() && n_uniq < 2))
    fail("passage has " + std::to_string(n_uniq) + " distinct nodes, needs 2", line, elabel);
  if (idx.size() > 2)
    warn(warn::kPassageExtraNodes, "passage has " + std::to_string(idx.size()) + " nodes; its end points are used",
         elabel, line);
  Passage p;
  p.id = wid;
  p.name = name;
  p.level_raw = py::strip(tagOr(tags, kLevel));
  p.levels = splitLevels(tagOr(tags, kLevel));
  p.passage_type = tagOr(tags, kPassageType);
  p.node_ids = { nodeAt(idx.front()).id, nodeAt(idx.back()).id };
  p.a = nodeAt(idx.front()).point();
  p.b = nodeAt(idx.back()).point();
  p.line = line;
  p.from_ref = py::strip(tagOr(tags, kFrom));
  p.to_ref = py::strip(tagOr(tags, kTo));
  p.tags = std::move(tags);
  m_.passage_index_.insert(p.id, static_cast<int>(m_.passages_.size()),
                           [this](int k) -> const std::string& { return m_.passages_[static_cast<size_t>(k)].id; });
  m_.passages_.push_back(std::move(p));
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
  // a tagged passage's levels as the areas spell them ("1.0" on a map of level "1" is "1": the passage is on that
  // level for every consumer); resolvePassages set the speller up, and the areas' levels are final
  for (Passage& p : m_.passages_)
  {
    if (!p.levels.empty())
    {
      std::vector<std::string> spelled;
      for (const std::string& lv : p.levels)
      {
        std::string s = spell(lv);
        if (!hasLevel(spelled, s))
          spelled.push_back(std::move(s));
      }
      p.levels = std::move(spelled);
      continue;
    }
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
  for (size_t i = 0; i < m_.areas_.size(); ++i)
  {
    const Area& a = m_.areas_[i];
    double lat = 0.0, lon = 0.0;
    for (int k : area_nodes_[i])  // a.node_ids as indices
      lat += nodeAt(k).lat;
    for (int k : area_nodes_[i])
      lon += nodeAt(k).lon;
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
  const detail::XmlDoc doc = detail::parseXml(data, path);
  detail::MapBuilder b(path);
  return b.build(doc);
}

Map loadMap(const std::string& path, const LoadOptions& options)
{
  const std::string data = detail::readFileLimited(path, options.max_bytes);
  const detail::XmlDoc doc = detail::parseXml(data, path);  // points into data
  detail::MapBuilder b(path);
  return b.build(doc);
}

}  // namespace osmag
