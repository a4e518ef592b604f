// The `level` parameter as every ROS-side part reads it (osmag_map_server, OsmagLayer, OsmagGlobalPlanner,
// osmag_navigator): a string or a number (YAML `level: 1` and roslaunch `value="1"` give an int). Header only, roscpp.
#ifndef OSMAG_LLM_ROS_LEVEL_PARAM_H
#define OSMAG_LLM_ROS_LEVEL_PARAM_H

#include <cstdio>
#include <stdexcept>
#include <string>

#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace osmag
{
namespace ros_params
{

/// The level parameter `name` under `nh` as a string; "" when absent; throws naming it when not a string / number.
inline std::string readLevel(const ros::NodeHandle& nh, const std::string& name)
{
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(name, v))
    return "";
  switch (v.getType())
  {
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(v);
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble:
    {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(v));
      return buf;
    }
    default:
      throw std::runtime_error(nh.resolveName(name) + " must be a string or a number");
  }
}

}  // namespace ros_params
}  // namespace osmag

#endif  // OSMAG_LLM_ROS_LEVEL_PARAM_H
