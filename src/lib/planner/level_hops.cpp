#include "osmag_llm/planner/level_hops.h"

#include <algorithm>
#include <cctype>

namespace osmag
{
namespace nav
{

bool splitGoalFrame(const std::string& frame_id, std::string* frame, std::string* level, std::string* err)
{
  const size_t at = frame_id.rfind('@');
  if (at == std::string::npos)
  {
    *frame = frame_id;
    level->clear();
    return true;
  }
  *frame = frame_id.substr(0, at);
  *level = frame_id.substr(at + 1);
  if (frame->empty() || level->empty())
  {
    *err = "goal frame_id '" + frame_id + "': use <frame>@<level> (e.g. osmag@2) or a plain frame";
    return false;
  }
  return true;
}

std::vector<std::string> normalizedUsages(const std::vector<std::string>& usages)
{
  std::vector<std::string> out;
  for (std::string u : usages)
  {
    std::transform(u.begin(), u.end(), u.begin(), [](unsigned char c) { return std::tolower(c); });
    u.erase(0, u.find_first_not_of(" \t"));
    u.erase(u.find_last_not_of(" \t") + 1);
    if (!u.empty() && std::find(out.begin(), out.end(), u) == out.end())
      out.push_back(u);
  }
  return out;
}

Vec2 insidePoint(const std::vector<Vec2>& poly)
{
  const Vec2 c = polygonCentroid(poly);
  if (poly.size() < 3 || pointInPolygon(c, poly))
    return c;
  for (size_t i = 1; i + 1 < poly.size(); ++i)
  {
    const Vec2 t((poly[0].x + poly[i].x + poly[i + 1].x) / 3.0, (poly[0].y + poly[i].y + poly[i + 1].y) / 3.0);
    if (pointInPolygon(t, poly))
      return t;
  }
  return c;
}

LevelHopPlan planLevelHops(const RouteGraph& graph, const Vec2& start, const std::string& start_level,
                           const Vec2& goal, const std::string& goal_level, const MultiLevelOptions& mopt)
{
  LevelHopPlan out;
  if (sameLevel(start_level, goal_level))
  {
    out.ok = true;
    return out;
  }
  std::string allowed;
  for (const std::string& u : mopt.connector_usages)
    allowed += (allowed.empty() ? "" : ", ") + u;
  if (allowed.empty())
    allowed = "any stairs / elevator";
  if (!mopt.can_change_level)
  {
    out.message = "the goal is on level " + goal_level + ", the robot on level " + start_level +
                  " and it cannot change level";
    return out;
  }
  if (graph.areaAt(start, start_level) < 0)
  {
    out.message = "the robot is in no area of level " + start_level;
    return out;
  }
  if (graph.areaAt(goal, goal_level) < 0)
  {
    out.message = "the goal is in no area of level " + goal_level;
    return out;
  }
  MultiLevelPlanner mlp(&graph, MultiLevelPlanner::PlannerProvider());
  std::vector<std::string> levels;
  std::vector<int> via;
  if (!mlp.levelRoute(start, start_level, goal, goal_level, mopt, &levels, &via) || via.empty())
  {
    out.message = "no route from level " + start_level + " to level " + goal_level + " through the allowed level "
                  "connectors (" + allowed + ")";
    return out;
  }
  for (size_t i = 0; i < via.size(); ++i)
  {
    const RouteArea& a = graph.areas[static_cast<size_t>(via[i])];
    LevelHop h;
    h.area = via[i];
    h.area_id = a.id;
    h.area_label = a.label();
    h.from_level = levels[i];
    h.to_level = levels[i + 1];
    h.entry = insidePoint(a.polygon);
    out.hops.push_back(h);
  }
  out.ok = true;
  return out;
}

}  // namespace nav
}  // namespace osmag
