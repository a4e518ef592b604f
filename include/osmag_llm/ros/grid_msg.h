// A grid as a nav_msgs/OccupancyGrid header, the one way the ROS-side parts fill it (osmag_map_server's osmag/map,
// osmag_navigator's ~map and ~obstacles): frame, stamp, resolution, size and an unrotated origin on the floor.
// Header only, roscpp messages.
#ifndef OSMAG_LLM_ROS_GRID_MSG_H
#define OSMAG_LLM_ROS_GRID_MSG_H

#include <cstdint>
#include <string>

#include <nav_msgs/OccupancyGrid.h>
#include <ros/time.h>

namespace osmag
{
namespace ros_helpers
{

/// Header and info of `m` for a width x height grid at `resolution` with its lower-left corner at (origin_x,
/// origin_y) in `frame` (data is left to the caller); map_load_time = stamp.
inline void setGridHeader(nav_msgs::OccupancyGrid* m, const std::string& frame, const ros::Time& stamp,
                          double resolution, int width, int height, double origin_x, double origin_y)
{
  m->header.frame_id = frame;
  m->header.stamp = stamp;
  m->info.map_load_time = stamp;
  m->info.resolution = static_cast<float>(resolution);
  m->info.width = static_cast<uint32_t>(width);
  m->info.height = static_cast<uint32_t>(height);
  m->info.origin.position.x = origin_x;
  m->info.origin.position.y = origin_y;
  m->info.origin.position.z = 0.0;
  m->info.origin.orientation.x = m->info.origin.orientation.y = m->info.origin.orientation.z = 0.0;
  m->info.origin.orientation.w = 1.0;
}

}  // namespace ros_helpers
}  // namespace osmag

#endif  // OSMAG_LLM_ROS_GRID_MSG_H
