// Forwarding header: the rviz markers of a map level moved to osmag_llm/ros/map_markers.h
// (roscpp headers do not belong among the ROS-free ones; docs/architecture.md, "Rules of the code").
#pragma once
#include "osmag_llm/ros/map_markers.h"
