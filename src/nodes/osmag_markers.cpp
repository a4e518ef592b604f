// rviz markers of one level of an osmAG map (include/osmag_llm/ros/map_markers.h).
#include "osmag_llm/ros/map_markers.h"

#include <cmath>

#include "osmag_llm/map/geometry.h"
#include "osmag_llm/map/levels.h"

namespace osmag
{

namespace
{
std_msgs::ColorRGBA rgba(float r, float g, float b, float a = 1.0f)
{
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

geometry_msgs::Point pt(double x, double y, double z = 0.0)
{
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

visualization_msgs::Marker base(const MarkerOptions& o, const ros::Time& stamp, const std::string& ns, int id,
                                int type)
{
  visualization_msgs::Marker m;
  m.header.frame_id = o.frame_id;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.frame_locked = true;
  return m;
}

bool isStairsOrElevator(const Area& a)
{
  return a.usage == "stairs" || a.usage == "elevator" || a.usage == "stair" || a.usage == "lift";
}
}  // namespace

visualization_msgs::MarkerArray levelMarkers(const Map& map, const std::string& level,
                                             const std::set<std::string>& closed, const MarkerOptions& o,
                                             const ros::Time& stamp)
{
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header.frame_id = o.frame_id;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);

  int id = 0;
  for (int ai : map.areasOnLevel(level))
  {
    const Area& a = map.areas()[static_cast<std::size_t>(ai)];
    if (a.polygon.size() < 2)
      continue;
    std::string ns = "areas/room";
    std_msgs::ColorRGBA c = rgba(0.15f, 0.35f, 0.85f);
    double z = 0.02;
    if (a.isStructure())
    {
      ns = "areas/structure";
      c = rgba(0.45f, 0.45f, 0.45f);
      z = 0.01;
    }
    else if (a.area_type == "outside")
    {
      ns = "areas/outside";
      c = rgba(0.45f, 0.55f, 0.2f);
    }
    else if (isStairsOrElevator(a))
    {
      ns = "areas/stairs_elevator";
      c = rgba(0.8f, 0.7f, 0.35f);
    }
    visualization_msgs::Marker m = base(o, stamp, ns, id++, visualization_msgs::Marker::LINE_STRIP);
    m.scale.x = o.line_width;
    m.color = c;
    for (const Point& p : a.polygon)
      m.points.push_back(pt(p.x, p.y, z));
    m.points.push_back(pt(a.polygon.front().x, a.polygon.front().y, z));
    out.markers.push_back(m);
    if (o.labels && !a.isStructure())
    {
      const Point ip = interiorPoint(a.polygon);
      visualization_msgs::Marker t = base(o, stamp, "area_names", id++, visualization_msgs::Marker::TEXT_VIEW_FACING);
      t.pose.position = pt(ip.x, ip.y, 0.5);
      t.scale.z = o.text_size;
      t.color = rgba(0.08f, 0.08f, 0.25f);
      t.text = a.name.empty() ? a.id : a.name;
      out.markers.push_back(t);
    }
  }

  visualization_msgs::Marker open = base(o, stamp, "passages/open", id++, visualization_msgs::Marker::LINE_LIST);
  visualization_msgs::Marker shut = base(o, stamp, "passages/closed", id++, visualization_msgs::Marker::LINE_LIST);
  open.scale.x = shut.scale.x = 2.0 * o.line_width;
  open.color = rgba(1.0f, 1.0f, 1.0f);  // colour scheme: osmag_llm/monitoring/colors.py
  shut.color = rgba(0.9f, 0.1f, 0.1f);
  for (int pi : map.passagesOnLevel(level))
  {
    const Passage& p = map.passages()[static_cast<std::size_t>(pi)];
    visualization_msgs::Marker& m = closed.count(p.id) ? shut : open;
    m.points.push_back(pt(p.a.x, p.a.y, 0.04));
    m.points.push_back(pt(p.b.x, p.b.y, 0.04));
  }
  if (!open.points.empty())
    out.markers.push_back(open);
  if (!shut.points.empty())
    out.markers.push_back(shut);

  for (const SemanticNode& s : map.semanticNodes())
  {
    if (!sameLevel(s.level, level))
      continue;
    const bool object = s.kind == SemanticKind::Object;
    const double z = object ? (s.has_z ? s.z : 0.5) : (s.has_z ? s.z : 1.2);
    visualization_msgs::Marker m;
    if (object)
    {
      m = base(o, stamp, "objects", id++, visualization_msgs::Marker::SPHERE);
      m.pose.position = pt(s.x, s.y, z);
      m.scale.x = m.scale.y = m.scale.z = 0.2;
      m.color = rgba(0.6f, 0.35f, 0.15f);
    }
    else
    {
      m = base(o, stamp, "viewpoints", id++, visualization_msgs::Marker::ARROW);
      m.pose.position = pt(s.x, s.y, z);
      const double yaw = s.has_yaw ? s.yaw : 0.0;
      m.pose.orientation.z = std::sin(0.5 * yaw);
      m.pose.orientation.w = std::cos(0.5 * yaw);
      m.scale.x = 0.5;
      m.scale.y = m.scale.z = 0.1;
      m.color = s.has_yaw ? rgba(0.0f, 0.55f, 0.55f) : rgba(0.0f, 0.55f, 0.55f, 0.5f);
    }
    out.markers.push_back(m);
    if (o.labels)
    {
      visualization_msgs::Marker t = base(o, stamp, object ? "object_labels" : "viewpoint_labels", id++,
                                          visualization_msgs::Marker::TEXT_VIEW_FACING);
      t.pose.position = pt(s.x, s.y, z + 0.25);
      t.scale.z = 0.6 * o.text_size;
      t.color = object ? rgba(0.5f, 0.05f, 0.35f) : rgba(0.05f, 0.4f, 0.5f);
      t.text = s.sid + " " + s.label;
      out.markers.push_back(t);
    }
  }
  return out;
}

}  // namespace osmag
