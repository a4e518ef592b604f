// Parameter helpers shared by osmag_map_server and the OsmagLayer costmap plugin (header only, roscpp).
#ifndef OSMAG_LLM_ROS_RENDER_PARAMS_H
#define OSMAG_LLM_ROS_RENDER_PARAMS_H

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "osmag_llm/rasterizer.h"
#include "osmag_llm/ros/level_param.h"  // readLevel
#include "osmag_llm/render/render_map.h"
#include "osmag_llm/render/transform2d.h"

namespace osmag
{
namespace ros_params
{

inline bool xmlToDouble(const XmlRpc::XmlRpcValue& v, double* out)
{
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    *out = static_cast<double>(const_cast<XmlRpc::XmlRpcValue&>(v));
  else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    *out = static_cast<int>(const_cast<XmlRpc::XmlRpcValue&>(v));
  else
    return false;
  return true;
}

/// Reads `name` as the map -> osmag transform: a dict {x, y, yaw, scale} (each optional, defaults 0, 0, 0, 1) or a
/// list [x, y, yaw] / [x, y, yaw, scale].  Returns false when the parameter is absent; throws std::runtime_error
/// for a malformed one.
inline bool readMapToOsmag(const ros::NodeHandle& nh, const std::string& name, Transform2D* out)
{
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(name, v))
    return false;
  Transform2D t;
  const std::string where = nh.resolveName(name);
  if (v.getType() == XmlRpc::XmlRpcValue::TypeStruct)
  {
    const char* keys[] = {"x", "y", "yaw", "scale"};
    double* dst[] = {&t.x, &t.y, &t.yaw, &t.scale};
    for (int k = 0; k < 4; ++k)
      if (v.hasMember(keys[k]) && !xmlToDouble(v[keys[k]], dst[k]))
        throw std::runtime_error(where + "/" + keys[k] + " is not a number");
    for (auto it = v.begin(); it != v.end(); ++it)
      if (it->first != "x" && it->first != "y" && it->first != "yaw" && it->first != "scale")
        throw std::runtime_error(where + ": unknown key '" + it->first + "' (keys: x, y, yaw, scale)");
  }
  else if (v.getType() == XmlRpc::XmlRpcValue::TypeArray && (v.size() == 3 || v.size() == 4))
  {
    double* dst[] = {&t.x, &t.y, &t.yaw, &t.scale};
    for (int k = 0; k < v.size(); ++k)
      if (!xmlToDouble(v[k], dst[k]))
        throw std::runtime_error(where + "[" + std::to_string(k) + "] is not a number");
  }
  else
    throw std::runtime_error(where + " must be {x, y, yaw, scale} or [x, y, yaw(, scale)]");
  if (!(t.scale > 0.0))
    throw std::runtime_error(where + "/scale must be > 0");
  *out = t;
  return true;
}

/// A list of strings given as a YAML list or one comma/semicolon separated string ("" / absent: empty).
inline std::vector<std::string> readStringList(const ros::NodeHandle& nh, const std::string& name)
{
  std::vector<std::string> out;
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(name, v))
    return out;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString)
    return splitList(static_cast<std::string>(v));
  if (v.getType() == XmlRpc::XmlRpcValue::TypeArray)
  {
    for (int k = 0; k < v.size(); ++k)
    {
      if (v[k].getType() == XmlRpc::XmlRpcValue::TypeString)
        out.push_back(static_cast<std::string>(v[k]));
      else if (v[k].getType() == XmlRpc::XmlRpcValue::TypeInt)
        out.push_back(std::to_string(static_cast<int>(v[k])));
      else
        throw std::runtime_error(nh.resolveName(name) + "[" + std::to_string(k) + "] is not a string");
    }
    return out;
  }
  if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    return {std::to_string(static_cast<int>(v))};
  throw std::runtime_error(nh.resolveName(name) + " must be a list of strings or a comma separated string");
}

/// The render options every renderer of the project reads under `nh`: wall_thickness, passage_margin,
/// max_passage_depth, outside (unknown|lethal|free), furniture (lethal|ignore), max_cells.
inline RenderOptions readRenderOptions(const ros::NodeHandle& nh)
{
  RenderOptions o;
  nh.param("wall_thickness", o.wall_thickness, o.wall_thickness);
  nh.param("passage_margin", o.passage_margin, o.passage_margin);
  nh.param("max_passage_depth", o.max_passage_depth, o.max_passage_depth);
  std::string outside = toString(o.outside), furniture = "lethal";
  nh.param("outside", outside, outside);
  if (!parseOutsidePolicy(outside, &o.outside))
    throw std::runtime_error(nh.resolveName("outside") + " must be unknown, lethal or free, got '" + outside + "'");
  nh.param("furniture", furniture, furniture);
  if (furniture != "lethal" && furniture != "ignore")
    throw std::runtime_error(nh.resolveName("furniture") + " must be lethal or ignore, got '" + furniture + "'");
  o.furniture_lethal = furniture == "lethal";
  int max_cells = static_cast<int>(std::min<std::size_t>(o.max_cells, 2000000000u));
  nh.param("max_cells", max_cells, max_cells);
  o.max_cells = static_cast<std::size_t>(std::max(1, max_cells));
  if (!(o.wall_thickness >= 0.0) || !(o.passage_margin >= 0.0) || !(o.max_passage_depth >= 0.0))
    throw std::runtime_error(nh.resolveName("wall_thickness") + ", passage_margin and max_passage_depth must be >= 0");
  return o;
}

}  // namespace ros_params
}  // namespace osmag

#endif  // OSMAG_LLM_ROS_RENDER_PARAMS_H
