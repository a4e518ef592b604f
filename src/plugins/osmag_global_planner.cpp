// osmag_llm/OsmagGlobalPlanner: the osmag A* as a nav_core::BaseGlobalPlanner for move_base (docs/navigation.md).
// Plans on the global costmap's own costs (its inflation layer gives the clearance): 8-connected A*, octile
// heuristic, start and goal snapped to the nearest free cell within snap_radius, optional line-of-sight shortcut.
// Built only when nav_core and costmap_2d are found.
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include <costmap_2d/costmap_2d.h>
#include <costmap_2d/costmap_2d_ros.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_core/base_global_planner.h>
#include <nav_msgs/Path.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include "osmag_llm/planner/astar.h"
#include "osmag_llm/planner/cost_grid.h"

namespace osmag_llm
{

class OsmagGlobalPlanner : public nav_core::BaseGlobalPlanner
{
public:
  OsmagGlobalPlanner() = default;

  void initialize(std::string name, costmap_2d::Costmap2DROS* costmap_ros) override
  {
    if (initialized_)
      return;
    costmap_ros_ = costmap_ros;
    ros::NodeHandle pnh("~/" + name);
    pnh.param("allow_unknown", allow_unknown_, false);
    pnh.param("unknown_penalty", unknown_penalty_, 1.0);
    pnh.param("cost_scale", cost_scale_, 3.0);
    pnh.param("shortcut", opt_.shortcut, true);
    pnh.param("snap_radius", opt_.snap_radius, 0.5);
    pnh.param("heuristic_weight", opt_.heuristic_weight, 1.0);
    plan_pub_ = pnh.advertise<nav_msgs::Path>("plan", 1);
    initialized_ = true;
    ROS_INFO("OsmagGlobalPlanner %s: A* on the costmap '%s' (allow_unknown %s, shortcut %s)", name.c_str(),
             costmap_ros_->getGlobalFrameID().c_str(), allow_unknown_ ? "true" : "false",
             opt_.shortcut ? "true" : "false");
  }

  bool makePlan(const geometry_msgs::PoseStamped& start, const geometry_msgs::PoseStamped& goal,
                std::vector<geometry_msgs::PoseStamped>& plan) override
  {
    plan.clear();
    if (!initialized_)
    {
      ROS_ERROR("OsmagGlobalPlanner: not initialized");
      return false;
    }
    const std::string frame = costmap_ros_->getGlobalFrameID();
    if (start.header.frame_id != frame || goal.header.frame_id != frame)
    {
      ROS_ERROR("OsmagGlobalPlanner: start (%s) and goal (%s) must be in the costmap frame %s",
                start.header.frame_id.c_str(), goal.header.frame_id.c_str(), frame.c_str());
      return false;
    }
    std::lock_guard<std::mutex> guard(mu_);
    costmap_2d::Costmap2D* cm = costmap_ros_->getCostmap();
    osmag::nav::GridGeometry g;
    {
      boost::unique_lock<costmap_2d::Costmap2D::mutex_t> lock(*(cm->getMutex()));
      g.width = static_cast<int>(cm->getSizeInCellsX());
      g.height = static_cast<int>(cm->getSizeInCellsY());
      g.resolution = cm->getResolution();
      g.origin_x = cm->getOriginX();
      g.origin_y = cm->getOriginY();
      grid_.resetFromCostmap(g, cm->getCharMap(), cost_scale_, allow_unknown_, unknown_penalty_);
    }
    astar_.setGrid(&grid_);
    const osmag::nav::PlanResult r =
        astar_.plan(osmag::nav::Vec2(start.pose.position.x, start.pose.position.y),
                    osmag::nav::Vec2(goal.pose.position.x, goal.pose.position.y), opt_);
    if (!r.ok())
    {
      ROS_WARN("OsmagGlobalPlanner: %s", r.message.c_str());
      return false;
    }
    const ros::Time now = ros::Time::now();
    for (size_t i = 0; i < r.points.size(); ++i)
    {
      geometry_msgs::PoseStamped p;
      p.header.frame_id = frame;
      p.header.stamp = now;
      p.pose.position.x = r.points[i].x;
      p.pose.position.y = r.points[i].y;
      if (i + 1 < r.points.size())
      {
        const double yaw = std::atan2(r.points[i + 1].y - r.points[i].y, r.points[i + 1].x - r.points[i].x);
        p.pose.orientation.z = std::sin(0.5 * yaw);
        p.pose.orientation.w = std::cos(0.5 * yaw);
      }
      else
      {
        p.pose.orientation = goal.pose.orientation;
      }
      plan.push_back(p);
    }
    nav_msgs::Path path;
    path.header.frame_id = frame;
    path.header.stamp = now;
    path.poses = plan;
    plan_pub_.publish(path);
    ROS_DEBUG("OsmagGlobalPlanner: %.2f m, %zu cells expanded, %.1f ms", r.length, r.expanded, r.ms);
    return true;
  }

private:
  costmap_2d::Costmap2DROS* costmap_ros_ = nullptr;
  osmag::nav::CostGrid grid_;
  osmag::nav::AStar astar_;
  osmag::nav::PlanOptions opt_;
  bool allow_unknown_ = false;
  double unknown_penalty_ = 1.0;
  double cost_scale_ = 3.0;
  bool initialized_ = false;
  ros::Publisher plan_pub_;
  std::mutex mu_;
};

}  // namespace osmag_llm

PLUGINLIB_EXPORT_CLASS(osmag_llm::OsmagGlobalPlanner, nav_core::BaseGlobalPlanner)
