// osmag_navigator (docs/navigation.md): the node class, split over osmag_navigator.cpp (parameters, main),
// navigator_grid.cpp (map, level, grid, sensor intake) and navigator_goals.cpp (poses, services, the move_base
// action and level changes). The goal loop itself is ROS-free: osmag_llm/planner/goal_loop.h.
#ifndef OSMAG_LLM_NODES_NAVIGATOR_H
#define OSMAG_LLM_NODES_NAVIGATOR_H

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/GetPlan.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_msgs/String.h>
#include <std_srvs/Empty.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/LinearMath/Transform.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "osmag_llm/ApproachPose.h"
#include "osmag_llm/ChangeLevelAction.h"
#include "osmag_llm/PathLengths.h"
#include "osmag_llm/map/errors.h"
#include "osmag_llm/map/loader.h"
#include "osmag_llm/map/model.h"
#include "osmag_llm/map/observations.h"
#include "osmag_llm/planner/approach_pose.h"
#include "osmag_llm/planner/goal_loop.h"
#include "osmag_llm/planner/hierarchical_planner.h"
#include "osmag_llm/planner/level_hops.h"
#include "osmag_llm/planner/map_adapter.h"
#include "osmag_llm/planner/obstacle_overlay.h"
#include "osmag_llm/planner/path_lengths.h"
#include "osmag_llm/planner/pure_pursuit.h"
#include "osmag_llm/ros/grid_msg.h"
#include "osmag_llm/ros/level_param.h"
#include "osmag_llm/ros/map_helpers.h"

namespace osmag_navigator
{
namespace nav = osmag::nav;

inline double yawOf(const geometry_msgs::Quaternion& q)
{
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

inline geometry_msgs::Quaternion quatOf(double yaw)
{
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

inline std::string fmt(const char* f, double a, double b)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, a, b);
  return buf;
}

template <class T>
inline T param(ros::NodeHandle& pnh, const std::string& name, const T& def)
{
  T v;
  pnh.param(name, v, def);
  return v;
}

class Navigator
{
public:
  Navigator(ros::NodeHandle nh, ros::NodeHandle pnh);

private:
  // ------------------------------------------------------------------------------------------ parameters
  void readParams();
  // ------------------------------------------------------------------------------------------ map and level
  void loadMapFile();
  void onLevel(const std_msgs::String::ConstPtr& msg);
  void onMapVersion(const std_msgs::String::ConstPtr& msg);  // osmag/map_version: reload map + observations
  /// The map file merged with ~observations_file (when it exists) and its passage graph; false with `*error` set.
  bool readMap(std::shared_ptr<osmag::Map>* map, std::unique_ptr<nav::RouteGraph>* graph, std::string* error) const;
  std::string inputStamp() const;  // mtime and size of the map file and the observations file
  void renderLevel(const std::string& level);
  void renderLevelLocked(const std::string& level);
  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void setGridLocked(const nav::NavGrid& grid);
  void bindPlanners();
  std::string osmag_frame_name() const { return global_frame_; }
  static nav_msgs::OccupancyGrid toMsg(const nav::NavGrid& g);
  // ------------------------------------------------------------------------------------------ sensors
  /// The frame of the grid (global_frame until a grid arrived).
  std::string gridFrame();
  bool sensorTransform(const std::string& frame, const ros::Time& stamp, tf2::Transform* out);
  bool rateOk(size_t idx, const ros::Time& stamp);
  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg, size_t idx);
  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg, size_t idx);
  void integrate(const nav::Point3& origin, const std::vector<nav::Point3>& pts,
                 const std::vector<nav::Point3>& clear);
  void reprojectOverlayLocked();
  void clearObstaclesLocked();  // the overlay and its projection in the costs (~clear_obstacles, a level change)
  /// A cell of the current path ahead of the robot is blocked.
  bool pathBlockedLocked() const;
  void onObstacleTimer(const ros::TimerEvent&);
  bool onClearObstacles(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  // ------------------------------------------------------------------------------------------ poses
  bool robotPose(nav::Pose2* out, std::string* err, double wait_s = 0.0);  // wait_s: for tf first
  bool toGrid(const geometry_msgs::PoseStamped& in, nav::Pose2* out, std::string* err);
  nav_msgs::Path toPath(const std::vector<nav::Vec2>& pts, double goal_yaw) const;
  // ------------------------------------------------------------------------------------------ services
  bool onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res);
  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);
  bool onPathLengths(osmag_llm::PathLengths::Request& req, osmag_llm::PathLengths::Response& res);
  bool onApproachPose(osmag_llm::ApproachPose::Request& req, osmag_llm::ApproachPose::Response& res);
  // ------------------------------------------------------------------------------------------ the action
  void stop();
  /// The goal ended (reached, aborted, preempted): stop, forget its path, clear ~plan (an empty path, issue 16).
  void endGoal();
  void abort(const std::string& why);
  /// The goal in the grid frame, and its level connectors when its frame names another level ("osmag@2").
  bool acceptGoal(const geometry_msgs::PoseStamped& in, nav::Pose2* goal, std::string* err);
  static bool fail(std::string* err, const std::string& why);
  /// Rides `hop` through the ChangeLevel action and waits until the current level and its grid are in.
  bool rideHop(const nav::LevelHop& hop, std::string* err);
  void execute(const move_base_msgs::MoveBaseGoalConstPtr& goal_msg);

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher cmd_pub_, plan_pub_, obstacles_pub_, map_pub_;
  ros::Subscriber map_sub_, level_sub_;
  std::vector<ros::Subscriber> cloud_subs_, scan_subs_;
  ros::ServiceServer make_plan_srv_, clear_srv_, approach_srv_, path_lengths_srv_;
  ros::Subscriber simple_goal_sub_;
  ros::Publisher goal_pub_;
  ros::Timer obstacle_timer_;
  std::unique_ptr<actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>> as_;

  // parameters
  std::string global_frame_, base_frame_, map_topic_, level_topic_, fixed_level_, osmag_file_, cmd_vel_topic_,
      action_name_, approach_service_, outside_, closed_passages_, path_lengths_service_, simple_goal_topic_;
  bool render_self_ = false, action_server_ = true, clear_on_max_range_ = true;
  double resolution_ = 0.05, wall_thickness_ = 0.1, controller_frequency_ = 10.0,
         tf_timeout_ = 1.0, map_timeout_ = 5.0, sensor_rate_ = 5.0, obstacles_rate_ = 1.0;
  int max_points_ = 20000;
  int path_lengths_max_goals_ = 256;  // a bigger osmag/path_lengths request is refused (planning holds the loop)
  std::vector<std::string> cloud_topics_, scan_topics_;
  nav::CostParams cost_;
  nav::PlanOptions popt_;
  nav::HierarchicalOptions hopt_;
  nav::ApproachParams approach_;
  nav::MultiLevelOptions mopt_;
  std::string change_level_action_;
  double level_change_timeout_ = 300.0, level_switch_timeout_ = 15.0;
  std::unique_ptr<actionlib::SimpleActionClient<osmag_llm::ChangeLevelAction>> level_client_;
  std::atomic<int> grid_seq_{0};
  std::atomic<double> sensors_since_s_{0.0};  // sensor data stamped before the last level change: dropped

  // state (mu_)
  std::mutex mu_;
  std::shared_ptr<osmag::Map> map_;
  std::unique_ptr<nav::RouteGraph> graph_;
  std::string observations_file_, map_version_topic_, map_version_;  // the lifelong map (~observations_file)
  std::string loaded_stamp_;  // inputStamp() of the files map_ was read from: a version of the same files is no reload
  ros::Subscriber version_sub_;
  std::string level_, grid_frame_;
  std::atomic<bool> grid_ok_{false};
  nav::CostGrid costs_;
  nav::HierarchicalPlanner planner_;
  nav::ApproachPlanner approach_planner_;
  std::unique_ptr<nav::ObstacleOverlay> overlay_;
  nav::CellWindow overlay_window_;
  nav::GoalLoop loop_;  // the goal loop: replan policy, blocked timeout, pursuit, level-change legs
  bool obstacles_dirty_ = false, approach_dirty_ = false;
  std::vector<ros::Time> last_sensor_;
};

}  // namespace osmag_navigator

#endif  // OSMAG_LLM_NODES_NAVIGATOR_H
