// osmag_navigator: navigation on the osmAG grid behind the move_base action (docs/navigation.md).
//
//   * plans on the occupancy grid of the current level (osmag/map from osmag_map_server, or rendered here from
//     ~osmag_file with ~render_self), hierarchically over the osmAG passage graph when ~osmag_file is given;
//   * follows the path with pure pursuit on cmd_vel;
//   * integrates depth clouds / laser scans into an OctoMap overlay (height band, ray clearing) projected as lethal
//     cells, and replans when the current path crosses a newly blocked cell; aborts with the reason when no path
//     remains for ~blocked_timeout;
//   * serves move_base_msgs/MoveBaseAction `move_base`, nav_msgs/GetPlan ~make_plan, osmag_llm/ApproachPose
//     osmag/approach_pose and std_srvs/Empty ~clear_obstacles; publishes ~plan and ~obstacles.
// tf2 only: the robot is base_link looked up in the grid frame (osmag) through map -> odom -> base_link.

#include "navigator.h"

namespace osmag_navigator
{

Navigator::Navigator(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), tf_listener_(tf_)
{
  readParams();
  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>(cmd_vel_topic_, 1);
  plan_pub_ = pnh_.advertise<nav_msgs::Path>("plan", 1, true);
  obstacles_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("obstacles", 1, true);
  if (render_self_)
    map_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);

  if (!osmag_file_.empty())
    loadMapFile();
  if (!osmag_file_.empty() && !observations_file_.empty())
    version_sub_ = nh_.subscribe(map_version_topic_, 1, &Navigator::onMapVersion, this);
  if (!fixed_level_.empty())
    level_ = fixed_level_;
  else
    level_sub_ = nh_.subscribe(level_topic_, 1, &Navigator::onLevel, this);
  if (render_self_)
  {
    if (!fixed_level_.empty())
      renderLevel(fixed_level_);
  }
  else
  {
    map_sub_ = nh_.subscribe(map_topic_, 1, &Navigator::onMap, this);
  }
  for (size_t i = 0; i < cloud_topics_.size(); ++i)
  {
    const boost::function<void(const sensor_msgs::PointCloud2::ConstPtr&)> cb =
        [this, i](const sensor_msgs::PointCloud2::ConstPtr& m) { onCloud(m, i); };
    cloud_subs_.push_back(nh_.subscribe<sensor_msgs::PointCloud2>(cloud_topics_[i], 1, cb));
  }
  for (size_t i = 0; i < scan_topics_.size(); ++i)
  {
    const size_t idx = cloud_topics_.size() + i;
    const boost::function<void(const sensor_msgs::LaserScan::ConstPtr&)> cb =
        [this, idx](const sensor_msgs::LaserScan::ConstPtr& m) { onScan(m, idx); };
    scan_subs_.push_back(nh_.subscribe<sensor_msgs::LaserScan>(scan_topics_[i], 1, cb));
  }
  last_sensor_.assign(cloud_topics_.size() + scan_topics_.size(), ros::Time(0));

  make_plan_srv_ = pnh_.advertiseService("make_plan", &Navigator::onMakePlan, this);
  clear_srv_ = pnh_.advertiseService("clear_obstacles", &Navigator::onClearObstacles, this);
  if (!approach_service_.empty())
    approach_srv_ = nh_.advertiseService(approach_service_, &Navigator::onApproachPose, this);
  if (!path_lengths_service_.empty())
    path_lengths_srv_ = nh_.advertiseService(path_lengths_service_, &Navigator::onPathLengths, this);
  if (action_server_)
  {
    as_.reset(new actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>(
        nh_, action_name_, [this](const move_base_msgs::MoveBaseGoalConstPtr& g) { execute(g); }, false));
    as_->start();
    // as move_base: a PoseStamped on move_base_simple/goal (rviz's 2D Nav Goal) becomes a goal of the action
    if (!simple_goal_topic_.empty())
    {
      goal_pub_ = nh_.advertise<move_base_msgs::MoveBaseActionGoal>(action_name_ + "/goal", 1);
      simple_goal_sub_ = nh_.subscribe(simple_goal_topic_, 1, &Navigator::onSimpleGoal, this);
    }
  }
  obstacle_timer_ = nh_.createTimer(ros::Duration(1.0 / std::max(0.1, obstacles_rate_)),
                                    &Navigator::onObstacleTimer, this);
  ROS_INFO("osmag_navigator: %s, grid from %s, %s planning, %zu cloud / %zu scan topics", 
           action_server_ ? ("action '" + action_name_ + "'").c_str() : "no action server",
           render_self_ ? ("rendering " + osmag_file_).c_str() : map_topic_.c_str(),
           (hopt_.enabled && graph_) ? "hierarchical" : "full A*", cloud_topics_.size(), scan_topics_.size());
}

// ------------------------------------------------------------------------------------------ parameters
void Navigator::readParams()
{
  global_frame_ = param<std::string>(pnh_, "global_frame", "osmag");
  base_frame_ = param<std::string>(pnh_, "robot_base_frame", "base_link");
  map_topic_ = param<std::string>(pnh_, "map_topic", "osmag/map");
  level_topic_ = param<std::string>(pnh_, "level_topic", "osmag/current_level");
  try
  {
    fixed_level_ = osmag::ros_params::readLevel(pnh_, "level");
  }
  catch (const std::exception& e)
  {
    ROS_WARN("osmag_navigator: %s: following %s instead", e.what(), level_topic_.c_str());
  }
  osmag_file_ = param<std::string>(pnh_, "osmag_file", "");
  observations_file_ = osmag::ros_helpers::resolveObservationsPath(param<std::string>(pnh_, "observations_file", ""));
  map_version_topic_ = param<std::string>(pnh_, "map_version_topic", "osmag/map_version");
  render_self_ = param<bool>(pnh_, "render_self", false);
  resolution_ = param<double>(pnh_, "resolution", 0.05);
  wall_thickness_ = param<double>(pnh_, "wall_thickness", 0.10);
  outside_ = param<std::string>(pnh_, "outside", "unknown");
  closed_passages_ = param<std::string>(pnh_, "closed_passages", "");
  cmd_vel_topic_ = param<std::string>(pnh_, "cmd_vel_topic", "cmd_vel");
  action_server_ = param<bool>(pnh_, "action_server", true);
  action_name_ = param<std::string>(pnh_, "action_name", "move_base");
  approach_service_ = param<std::string>(pnh_, "approach_service", "osmag/approach_pose");
  path_lengths_service_ = param<std::string>(pnh_, "path_lengths_service", "osmag/path_lengths");
  path_lengths_max_goals_ = param<int>(pnh_, "path_lengths_max_goals", 256);
  if (path_lengths_max_goals_ < 1)
    throw std::invalid_argument("~path_lengths_max_goals must be >= 1, got " +
                                std::to_string(path_lengths_max_goals_));
  simple_goal_topic_ = param<std::string>(pnh_, "simple_goal_topic", "move_base_simple/goal");

  cost_.robot_radius = param<double>(pnh_, "robot_radius", 0.30);
  cost_.inflation_margin = param<double>(pnh_, "inflation_margin", 0.25);
  cost_.cost_scale = param<double>(pnh_, "cost_scale", 3.0);
  cost_.lethal_threshold = param<int>(pnh_, "lethal_threshold", 65);
  cost_.unknown_penalty = param<double>(pnh_, "unknown_penalty", 2.0);
  const std::string unknown = param<std::string>(pnh_, "unknown", "lethal");
  if (!nav::parseUnknownPolicy(unknown, &cost_.unknown))
    ROS_WARN("osmag_navigator: ~unknown '%s' is not lethal|free|penalty: using lethal", unknown.c_str());
  const std::string bad = cost_.validate(resolution_ > 0.0 ? resolution_ : 0.05);
  if (!bad.empty())
    throw std::invalid_argument("~" + bad);

  popt_.snap_radius = param<double>(pnh_, "snap_radius", 0.5);
  popt_.shortcut = param<bool>(pnh_, "shortcut", true);
  popt_.shortcut_max_length = param<double>(pnh_, "shortcut_max_length", 0.0);
  hopt_.enabled = param<bool>(pnh_, "hierarchical", true);
  hopt_.route_slack = param<double>(pnh_, "route_slack", 0.15);
  hopt_.heuristic_weight = param<double>(pnh_, "heuristic_weight", 1.03);

  nav::PursuitParams pp;
  pp.lookahead = param<double>(pnh_, "lookahead", 0.6);
  pp.max_vel = param<double>(pnh_, "max_vel_x", 0.5);
  pp.min_vel = param<double>(pnh_, "min_vel_x", 0.05);
  pp.max_rot_vel = param<double>(pnh_, "max_rot_vel", 1.0);
  pp.min_rot_vel = param<double>(pnh_, "min_rot_vel", 0.15);
  pp.rotate_in_place_angle = param<double>(pnh_, "rotate_in_place_angle", 0.8);
  pp.slow_down_distance = param<double>(pnh_, "slow_down_distance", 0.8);
  pp.xy_goal_tolerance = param<double>(pnh_, "xy_goal_tolerance", 0.15);
  pp.yaw_goal_tolerance = param<double>(pnh_, "yaw_goal_tolerance", 0.2);
  loop_.pursuit().setParams(pp);
  controller_frequency_ = param<double>(pnh_, "controller_frequency", 10.0);
  nav::GoalLoopParams gp;
  gp.replan_period = param<double>(pnh_, "replan_period", 0.0);
  gp.blocked_timeout = param<double>(pnh_, "blocked_timeout", 5.0);
  loop_.setParams(gp);
  tf_timeout_ = param<double>(pnh_, "tf_timeout", 1.0);
  map_timeout_ = param<double>(pnh_, "map_timeout", 5.0);

  pnh_.param("cloud_topics", cloud_topics_, std::vector<std::string>());
  pnh_.param("scan_topics", scan_topics_, std::vector<std::string>());
  nav::OverlayParams op;
  op.resolution = param<double>(pnh_, "obstacle_resolution", resolution_);
  op.min_height = param<double>(pnh_, "obstacle_min_height", 0.05);
  op.max_height = param<double>(pnh_, "obstacle_max_height", 1.8);
  op.obstacle_range = param<double>(pnh_, "obstacle_range", 3.5);
  op.raytrace_range = param<double>(pnh_, "raytrace_range", 4.0);
  overlay_.reset(new nav::ObstacleOverlay(op));
  sensor_rate_ = param<double>(pnh_, "sensor_rate", 5.0);
  max_points_ = param<int>(pnh_, "max_points_per_scan", 20000);
  clear_on_max_range_ = param<bool>(pnh_, "clear_on_max_range", true);
  obstacles_rate_ = param<double>(pnh_, "obstacles_publish_rate", 1.0);

  approach_.min_distance = param<double>(pnh_, "approach_min_distance", 0.6);
  approach_.max_distance = param<double>(pnh_, "approach_max_distance", 1.5);
  approach_.preferred_distance = param<double>(pnh_, "approach_preferred_distance", 1.0);
  approach_.target_clearance = param<double>(pnh_, "approach_target_clearance", 0.35);

  // multi-level goals (frame "<frame>@<level>"): ride level connectors through the ChangeLevel action
  change_level_action_ = param<std::string>(pnh_, "change_level_action", "change_level");
  std::vector<std::string> usages;
  pnh_.param("level_change_areas", usages, std::vector<std::string>{"elevator"});
  mopt_.connector_usages = nav::normalizedUsages(usages);
  if (mopt_.connector_usages.empty())
    throw std::invalid_argument("~level_change_areas is empty: name the osmAG:area_usage values (elevator)");
  mopt_.level_change_cost = param<double>(pnh_, "level_change_cost", 10.0);
  level_change_timeout_ = param<double>(pnh_, "level_change_timeout", 300.0);
  level_switch_timeout_ = param<double>(pnh_, "level_switch_timeout", 15.0);
  if (!(level_change_timeout_ > 0.0) || !(level_switch_timeout_ > 0.0))
    throw std::invalid_argument("~level_change_timeout and ~level_switch_timeout must be > 0 s");
}

}  // namespace osmag_navigator

using osmag_navigator::Navigator;

int main(int argc, char** argv)
{
  ros::init(argc, argv, "osmag_navigator");
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<Navigator> navigator;
  try
  {
    navigator.reset(new Navigator(nh, pnh));
  }
  catch (const std::invalid_argument& e)
  {
    ROS_FATAL("osmag_navigator: %s", e.what());
    return 2;
  }
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ros::waitForShutdown();
  return 0;
}
