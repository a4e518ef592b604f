// osmag::fromMap: osmag::Map -> RenderInput for one level (include/osmag_llm/render/render_map.h).
#include "osmag_llm/render/render_map.h"

#include <algorithm>
#include <cctype>

#include "osmag_llm/map/geometry.h"
#include "osmag_llm/map/levels.h"

namespace osmag
{

namespace
{
RenderAreaKind kindOf(const Area& a)
{
  if (a.area_type == "structure")
    return RenderAreaKind::Structure;
  if (a.area_type == "outside")
    return RenderAreaKind::Outside;
  return RenderAreaKind::Room;
}

/// The area a furniture way belongs to: its osmAG:parent (same level first), else the smallest area containing its
/// first point; -1 when none.
int furnitureArea(const Map& map, const Furniture& f, const std::string& level)
{
  if (!f.parent_ref.empty())
  {
    std::vector<int> hits = map.findAreas(f.parent_ref, level);
    if (hits.empty())
      hits = map.findAreas(f.parent_ref);
    if (!hits.empty())
      return hits.front();
  }
  if (!f.polygon.empty())
    return map.areaAt(f.polygon.front(), level);
  return -1;
}
}  // namespace

RenderInput fromMap(const Map& map, const std::string& level, const MapRenderOptions& options)
{
  RenderInput in;
  in.level = level;
  const std::vector<Area>& areas = map.areas();
  for (const Area& a : areas)
  {
    if (!a.onLevel(level) || a.polygon.size() < 3)
      continue;
    RenderArea ra;
    ra.id = a.id;
    ra.name = a.name;
    ra.kind = kindOf(a);
    ra.polygon = a.polygon;
    in.areas.push_back(std::move(ra));
  }
  for (const Passage& p : map.passages())
  {
    if (!p.onLevel(level))
      continue;
    RenderPassage rp;
    rp.id = p.id;
    rp.name = p.name;
    rp.a = p.a;
    rp.b = p.b;
    if (options.closed_from_tags)
    {
      auto it = p.tags.find("osmAG:passage_status");
      if (it != p.tags.end())
      {
        std::string v = it->second;
        std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return std::tolower(c); });
        rp.closed = v == "closed";
      }
    }
    for (const std::string& ref : options.closed_passages)
      if (!ref.empty() && (ref == p.id || ref == p.name))
        rp.closed = true;
    in.passages.push_back(std::move(rp));
  }
  for (const Furniture& f : map.furniture())
  {
    if (f.polygon.empty())
      continue;
    const int area = furnitureArea(map, f, level);
    if (area < 0 || !areas[static_cast<size_t>(area)].onLevel(level))
      continue;
    RenderFurniture rf;
    rf.id = f.id;
    rf.name = f.name;
    rf.polygon = f.polygon;
    rf.closed_ring = f.closed;
    in.furniture.push_back(std::move(rf));
  }
  return in;
}

Extent mapExtent(const Map& map)
{
  Extent e;
  for (const Area& a : map.areas())
    for (const Point& p : a.polygon)
      e.add(p);
  return e;
}

std::vector<std::string> unknownPassages(const Map& map, const std::vector<std::string>& refs)
{
  std::vector<std::string> out;
  for (const std::string& ref : refs)
  {
    bool found = false;
    for (const Passage& p : map.passages())
      if (ref == p.id || ref == p.name)
      {
        found = true;
        break;
      }
    if (!found)
      out.push_back(ref);
  }
  return out;
}

std::vector<std::string> splitList(const std::string& text)
{
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&out, &cur]() {
    std::size_t b = 0, e = cur.size();
    while (b < e && std::isspace(static_cast<unsigned char>(cur[b])))
      ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(cur[e - 1])))
      --e;
    if (e > b)
      out.push_back(cur.substr(b, e - b));
    cur.clear();
  };
  for (char c : text)
  {
    if (c == ',' || c == ';')
      flush();
    else
      cur.push_back(c);
  }
  flush();
  return out;
}

}  // namespace osmag
