// osmag_llm/OsmagGlobalPlanner: the osmag planner core as a nav_core::BaseGlobalPlanner (docs/navigation.md).
// See src/plugins/osmag_global_planner.cpp. Besides the nav_core interface it can be bound to a bare Costmap2D (as
// navfn and global_planner can), for the benchmark (bench/bench_planner_navfn.cpp).
#ifndef OSMAG_LLM_ROS_OSMAG_GLOBAL_PLANNER_H
#define OSMAG_LLM_ROS_OSMAG_GLOBAL_PLANNER_H

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <costmap_2d/costmap_2d.h>
#include <costmap_2d/costmap_2d_ros.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_core/base_global_planner.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "osmag_llm/planner/costmap_mirror.h"
#include "osmag_llm/planner/hierarchical_planner.h"

namespace osmag_llm
{

class OsmagGlobalPlanner : public nav_core::BaseGlobalPlanner
{
public:
  OsmagGlobalPlanner() = default;
  void initialize(std::string name, costmap_2d::Costmap2DROS* costmap_ros) override;
  /// A bare costmap in `frame` (no tf: poses must be in that frame).
  void initialize(const std::string& name, costmap_2d::Costmap2D* costmap, const std::string& frame);
  bool makePlan(const geometry_msgs::PoseStamped& start, const geometry_msgs::PoseStamped& goal,
                std::vector<geometry_msgs::PoseStamped>& plan) override;
  /// The planner's result of the last makePlan (mode, expanded cells, areas computed, ms).
  const osmag::nav::HierarchicalResult& lastResult() const { return last_; }

private:
  void setUp(const std::string& name, bool with_tf);
  void onLevel(const std_msgs::String::ConstPtr& msg);
  bool toFrame(const geometry_msgs::PoseStamped& in, const std::string& frame, geometry_msgs::PoseStamped* out,
               std::string* err);
  void bind(const std::string& frame);
  /// Mirrors the costmap under its lock (CostmapMirror::sync).
  osmag::nav::CostmapMirror::Update sync(costmap_2d::Costmap2D* cm);

  costmap_2d::Costmap2D* costmap_ = nullptr;
  std::string frame_;
  std::unique_ptr<tf2_ros::Buffer> tf_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<osmag::nav::CostmapMirror> mirror_;
  osmag::nav::CostGrid grid_;
  osmag::nav::RouteGraph graph_osmag_, graph_;
  osmag::nav::HierarchicalPlanner planner_;
  osmag::nav::HierarchicalResult last_;
  osmag::nav::PlanOptions opt_;
  osmag::nav::HierarchicalOptions hopt_;
  std::string osmag_file_, osmag_frame_, level_;
  double plan_spacing_ = 0.0, tf_timeout_ = 0.5, coarse_resolution_ = 0.2;
  bool initialized_ = false, bound_ = false, level_changed_ = false;
  ros::Publisher plan_pub_;
  ros::Subscriber level_sub_;
  std::mutex mu_;
};

}  // namespace osmag_llm

#endif  // OSMAG_LLM_ROS_OSMAG_GLOBAL_PLANNER_H
