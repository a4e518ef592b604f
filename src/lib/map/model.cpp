#include "osmag_llm/map/model.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "osmag_llm/map/levels.h"

namespace osmag
{

const char* toString(RefHow how)
{
  switch (how)
  {
    case RefHow::ById:
      return "id";
    case RefHow::ByName:
      return "name";
    case RefHow::Inferred:
      return "inferred";
    case RefHow::Unresolved:
      return "unresolved";
    case RefHow::Contained:
      return "contained";
    case RefHow::None:
    default:
      return "none";
  }
}

const char* toString(SemanticKind kind)
{
  return kind == SemanticKind::Viewpoint ? "viewpoint" : "object";
}

const char* toString(OriginSource src)
{
  return src == OriginSource::FirstNode ? "first_node" : "root";
}

void RefStats::add(RefHow how)
{
  switch (how)
  {
    case RefHow::ById:
      ++by_id;
      break;
    case RefHow::ByName:
      ++by_name;
      break;
    case RefHow::Inferred:
      ++inferred;
      break;
    case RefHow::Unresolved:
      ++unresolved;
      break;
    default:
      break;
  }
}

// ---------------------------------------------------------------------------------------------- elements
std::string Area::level() const
{
  return joinLevels(levels);
}

bool Area::onLevel(const std::string& lv) const
{
  return hasLevel(levels, lv);
}

bool Area::contains(const Point& p) const
{
  return pointInPolygon(p, polygon, bbox);
}

std::string Area::label() const
{
  return name.empty() ? "way " + id : "way " + id + " '" + name + "'";
}

std::string Passage::level() const
{
  return joinLevels(levels);
}

bool Passage::onLevel(const std::string& lv) const
{
  return hasLevel(levels, lv);
}

double Passage::width() const
{
  return std::pow((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y), 0.5);
}

std::string Passage::label() const
{
  return name.empty() ? "way " + id : "way " + id + " '" + name + "'";
}

// ---------------------------------------------------------------------------------------------- Map
namespace
{
template <class M>
int lookup(const M& index, const std::string& key)
{
  auto it = index.find(key);
  return it == index.end() ? -1 : it->second;
}
}  // namespace

std::map<std::string, int> Map::warningCodes() const
{
  std::map<std::string, int> out;
  for (const MapWarning& w : warnings_)
    ++out[w.code];
  return out;
}

void Map::relocateLines(const std::function<std::pair<int, bool>(int)>& where, const std::string& second_file)
{
  auto line = [&](int& l) { l = l > 0 ? where(l).first : 0; };
  for (Node& n : nodes_)
    line(n.line);
  for (Area& a : areas_)
    line(a.line);
  for (Passage& p : passages_)
    line(p.line);
  for (Furniture& f : furniture_)
    line(f.line);
  for (SemanticNode& s : semantic_)
    line(s.line);
  for (MapWarning& w : warnings_)
  {
    if (w.line <= 0)
      continue;
    const std::pair<int, bool> o = where(w.line);
    if (o.second)
    {
      w.element = second_file + (o.first > 0 ? ":" + std::to_string(o.first) : std::string()) + ": " + w.element;
      w.line = 0;
    }
    else
      w.line = o.first;
  }
}

const Node* Map::node(const std::string& id) const
{
  const int i = node_index_.find(id,
                                [this](int k) -> const std::string& { return nodes_[static_cast<size_t>(k)].id; });
  return i < 0 ? nullptr : &nodes_[static_cast<size_t>(i)];
}

const Area* Map::area(const std::string& id) const
{
  const int i = areaIndex(id);
  return i < 0 ? nullptr : &areas_[static_cast<size_t>(i)];
}

int Map::areaIndex(const std::string& id) const
{
  return area_index_.find(id, [this](int k) -> const std::string& { return areas_[static_cast<size_t>(k)].id; });
}

const Passage* Map::passage(const std::string& id) const
{
  const int i = passageIndex(id);
  return i < 0 ? nullptr : &passages_[static_cast<size_t>(i)];
}

int Map::passageIndex(const std::string& id) const
{
  return passage_index_.find(id,
                             [this](int k) -> const std::string& { return passages_[static_cast<size_t>(k)].id; });
}

const SemanticNode* Map::semanticBySid(const std::string& sid) const
{
  const int i = lookup(semantic_index_, sid);
  return i < 0 ? nullptr : &semantic_[static_cast<size_t>(i)];
}

const Area* Map::areaBySid(const std::string& sid) const
{
  for (const Area& a : areas_)
    if (a.sid == sid)
      return &a;
  return nullptr;
}

std::vector<std::string> Map::levels() const
{
  std::vector<std::string> lv;
  for (const Area& a : areas_)
    lv.insert(lv.end(), a.levels.begin(), a.levels.end());
  for (const Passage& p : passages_)
    lv.insert(lv.end(), p.levels.begin(), p.levels.end());
  return sortedLevels(lv);
}

std::vector<int> Map::areasOnLevel(const std::string& level) const
{
  std::vector<int> out;
  for (size_t i = 0; i < areas_.size(); ++i)
    if (areas_[i].onLevel(level))
      out.push_back(static_cast<int>(i));
  return out;
}

std::vector<int> Map::passagesOnLevel(const std::string& level) const
{
  std::vector<int> out;
  for (size_t i = 0; i < passages_.size(); ++i)
    if (passages_[i].onLevel(level))
      out.push_back(static_cast<int>(i));
  return out;
}

std::vector<int> Map::topAreas() const
{
  std::vector<int> out;
  for (size_t i = 0; i < areas_.size(); ++i)
    if (areas_[i].parent < 0)
      out.push_back(static_cast<int>(i));
  return out;
}

std::vector<int> Map::ancestors(int area) const
{
  std::vector<int> out;
  std::set<int> seen;
  int cur = areas_.at(static_cast<size_t>(area)).parent;
  while (cur >= 0 && seen.insert(cur).second)
  {
    out.push_back(cur);
    cur = areas_[static_cast<size_t>(cur)].parent;
  }
  return out;
}

std::vector<int> Map::leafAreas() const
{
  std::vector<int> out;
  for (size_t i = 0; i < areas_.size(); ++i)
    if (children_[i].empty())
      out.push_back(static_cast<int>(i));
  return out;
}

std::vector<int> Map::findAreas(const std::string& name_or_id, const std::string& level) const
{
  std::vector<int> out;
  for (size_t i = 0; i < areas_.size(); ++i)
  {
    const Area& a = areas_[i];
    if (a.id != name_or_id && a.sid != name_or_id && a.name != name_or_id)
      continue;
    if (!level.empty() && !a.onLevel(level))
      continue;
    out.push_back(static_cast<int>(i));
  }
  return out;
}

int Map::areaAt(const Point& p, const std::string& level, bool rooms_first) const
{
  int best = -1;
  for (size_t i = 0; i < areas_.size(); ++i)
  {
    const Area& a = areas_[i];
    if (!level.empty() && !a.onLevel(level))
      continue;
    if (!a.contains(p))
      continue;
    if (best < 0)
    {
      best = static_cast<int>(i);
      continue;
    }
    // Python: sort by (is_structure if rooms_first, area_m2, id), take the first
    const Area& b = areas_[static_cast<size_t>(best)];
    const bool sa = rooms_first && a.isStructure(), sb = rooms_first && b.isStructure();
    if (sa != sb ? sa < sb : (a.area_m2 != b.area_m2 ? a.area_m2 < b.area_m2 : a.id < b.id))
      best = static_cast<int>(i);
  }
  return best;
}

std::vector<int> Map::semanticIn(int area) const
{
  std::vector<int> out;
  for (size_t i = 0; i < semantic_.size(); ++i)
    if (semantic_[i].room == area)
      out.push_back(static_cast<int>(i));
  return out;
}

BBox Map::bbox() const
{
  BBox b;
  for (const Area& a : areas_)
    for (const Point& p : a.polygon)
      b.add(p);
  if (b.empty())
    for (const Node& n : nodes_)
      b.add(n.point());
  return b;
}

// ---------------------------------------------------------------------------------------------- PassageGraph
PassageGraph::PassageGraph(const std::vector<Area>& areas, const std::vector<Passage>& passages)
  : neighbours_(areas.size())
  , doors_(areas.size())
  , is_door_(passages.size(), false)
  , door_point_(passages.size())
  , door_areas_(passages.size(), std::make_pair(-1, -1))
{
  for (size_t i = 0; i < passages.size(); ++i)
  {
    const Passage& p = passages[i];
    door_point_[i] = p.midpoint();
    if (p.from < 0 || p.to < 0 || p.from == p.to)
      continue;
    const int pi = static_cast<int>(i);
    is_door_[i] = true;
    door_areas_[i] = std::make_pair(p.from, p.to);
    edges_.push_back(GraphEdge{ p.from, p.to, pi });
    neighbours_[static_cast<size_t>(p.from)].push_back(AreaLink{ pi, p.to });
    neighbours_[static_cast<size_t>(p.to)].push_back(AreaLink{ pi, p.from });
    doors_[static_cast<size_t>(p.from)].push_back(pi);
    doors_[static_cast<size_t>(p.to)].push_back(pi);
  }
}

std::vector<DoorLink> PassageGraph::doorLinks(int door) const
{
  std::vector<DoorLink> out;
  if (!isDoor(door))
    return out;
  const std::pair<int, int>& ar = door_areas_[static_cast<size_t>(door)];
  const int areas[2] = { std::min(ar.first, ar.second), std::max(ar.first, ar.second) };  // area index order
  const Point& pa = door_point_[static_cast<size_t>(door)];
  for (int a : areas)
    for (int other : doors_[static_cast<size_t>(a)])
    {
      if (other == door)
        continue;
      const Point& pb = door_point_[static_cast<size_t>(other)];
      out.push_back(DoorLink{ other, a, std::hypot(pa.x - pb.x, pa.y - pb.y) });
    }
  return out;
}

double PassageGraph::inAreaDistance(int area, int a, int b) const
{
  if (a < 0 || b < 0 || static_cast<size_t>(a) >= is_door_.size() || static_cast<size_t>(b) >= is_door_.size())
    return -1.0;
  auto opens = [&](int d) {
    const std::pair<int, int>& ar = door_areas_[static_cast<size_t>(d)];
    return is_door_[static_cast<size_t>(d)] && (ar.first == area || ar.second == area);
  };
  if (!opens(a) || !opens(b))
    return -1.0;
  const Point& pa = door_point_[static_cast<size_t>(a)];
  const Point& pb = door_point_[static_cast<size_t>(b)];
  return std::hypot(pa.x - pb.x, pa.y - pb.y);
}

}  // namespace osmag
