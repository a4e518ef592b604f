// Forwarding header: the roscpp parameter helpers of the render nodes moved to osmag_llm/ros/render_params.h
// (roscpp headers do not belong among the ROS-free ones; docs/architecture.md, "Rules of the code").
#pragma once
#include "osmag_llm/ros/render_params.h"
