// routeGraphFromMap: osmag::Map -> RouteGraph (library osmag_planner_map, needs osmag_map).
#include "osmag_llm/planner/map_adapter.h"

#include "osmag_llm/map/model.h"

namespace osmag
{
namespace nav
{

RouteGraph routeGraphFromMap(const osmag::Map& map)
{
  RouteGraph g;
  g.areas.reserve(map.areas().size());
  for (const osmag::Area& a : map.areas())
  {
    RouteArea r;
    r.id = a.id;
    r.sid = a.sid;
    r.name = a.name;
    r.area_type = a.area_type;
    r.usage = a.usage;
    r.levels = a.levels;
    r.polygon.reserve(a.polygon.size());
    for (const osmag::Point& p : a.polygon)
      r.polygon.push_back(Vec2(p.x, p.y));
    g.areas.push_back(r);
  }
  for (const osmag::Passage& p : map.passages())
  {
    if (p.from < 0 || p.to < 0 || p.from == p.to)
      continue;
    RouteDoor d;
    d.id = p.id;
    d.name = p.name;
    d.area_a = p.from;
    d.area_b = p.to;
    d.a = Vec2(p.a.x, p.a.y);
    d.b = Vec2(p.b.x, p.b.y);
    d.levels = p.levels;
    g.doors.push_back(d);
  }
  for (const osmag::SemanticNode& s : map.semanticNodes())
  {
    SemanticTarget t;
    t.sid = s.sid;
    t.kind = osmag::toString(s.kind);
    t.label = s.label;
    t.position = Vec2(s.x, s.y);
    t.has_yaw = s.has_yaw;
    t.yaw = s.yaw;
    t.level = s.level;
    t.area = s.room;
    g.targets.push_back(t);
  }
  g.finalize();
  return g;
}

}  // namespace nav
}  // namespace osmag
