// rviz markers of one level of an osmAG map (osmag_map_server publishes them latched on osmag/markers).
//
// Namespaces (rviz can toggle each): areas/room, areas/structure, areas/outside, areas/stairs_elevator (outlines, line
// strips coloured by type), area_names (text), passages/open, passages/closed (line lists), objects, object_labels,
// viewpoints (arrows along the viewpoint's yaw), viewpoint_labels.  The first marker is a DELETEALL, so switching
// level leaves nothing of the previous one behind.
#ifndef OSMAG_LLM_ROS_MAP_MARKERS_H
#define OSMAG_LLM_ROS_MAP_MARKERS_H

#include <set>
#include <string>

#include <visualization_msgs/MarkerArray.h>

#include "osmag_llm/map/model.h"

namespace osmag
{

struct MarkerOptions
{
  std::string frame_id = "osmag";
  double line_width = 0.05;   ///< m
  double text_size = 0.35;    ///< m
  bool labels = true;         ///< area names and semantic node labels
};

/// Markers of `level`; `closed` holds the ids of the closed passages.
visualization_msgs::MarkerArray levelMarkers(const Map& map, const std::string& level,
                                             const std::set<std::string>& closed, const MarkerOptions& options,
                                             const ros::Time& stamp);

}  // namespace osmag

#endif  // OSMAG_LLM_ROS_MAP_MARKERS_H
