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
#include "osmag_llm/planner/approach_pose.h"
#include "osmag_llm/planner/goal_loop.h"
#include "osmag_llm/planner/hierarchical_planner.h"
#include "osmag_llm/planner/level_hops.h"
#include "osmag_llm/planner/map_adapter.h"
#include "osmag_llm/planner/obstacle_overlay.h"
#include "osmag_llm/planner/path_lengths.h"
#include "osmag_llm/planner/pure_pursuit.h"
#ifdef OSMAG_HAVE_RASTERIZER
#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/render_map.h"
#endif

namespace nav = osmag::nav;

namespace
{
double yawOf(const geometry_msgs::Quaternion& q)
{
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Quaternion quatOf(double yaw)
{
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

std::string fmt(const char* f, double a, double b)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, a, b);
  return buf;
}

template <class T>
T param(ros::NodeHandle& pnh, const std::string& name, const T& def)
{
  T v;
  pnh.param(name, v, def);
  return v;
}

/// A string parameter that may have been given as a number (roslaunch turns level="1" into an int).
std::string stringParam(ros::NodeHandle& pnh, const std::string& name, const std::string& def)
{
  XmlRpc::XmlRpcValue v;
  if (!pnh.getParam(name, v))
    return def;
  switch (v.getType())
  {
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(v);
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble:
    {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(v));
      return buf;
    }
    default:
      ROS_WARN("osmag_navigator: ~%s should be a string: using '%s'", name.c_str(), def.c_str());
      return def;
  }
}
}  // namespace

class Navigator
{
public:
  Navigator(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), tf_listener_(tf_)
  {
    readParams();
    cmd_pub_ = nh_.advertise<geometry_msgs::Twist>(cmd_vel_topic_, 1);
    plan_pub_ = pnh_.advertise<nav_msgs::Path>("plan", 1, true);
    obstacles_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("obstacles", 1, true);
    if (render_self_)
      map_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);

    if (!osmag_file_.empty())
      loadMapFile();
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

private:
  // ------------------------------------------------------------------------------------------ parameters
  void readParams()
  {
    global_frame_ = param<std::string>(pnh_, "global_frame", "osmag");
    base_frame_ = param<std::string>(pnh_, "robot_base_frame", "base_link");
    map_topic_ = param<std::string>(pnh_, "map_topic", "osmag/map");
    level_topic_ = param<std::string>(pnh_, "level_topic", "osmag/current_level");
    fixed_level_ = stringParam(pnh_, "level", "");
    osmag_file_ = param<std::string>(pnh_, "osmag_file", "");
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

  // ------------------------------------------------------------------------------------------ map and level
  void loadMapFile()
  {
    try
    {
      map_.reset(new osmag::Map(osmag::loadMap(osmag_file_)));
      graph_.reset(new nav::RouteGraph(nav::routeGraphFromMap(*map_)));
      ROS_INFO("osmag_navigator: %s: %zu areas, %zu doors, %zu semantic nodes", osmag_file_.c_str(),
               graph_->areas.size(), graph_->doors.size(), graph_->targets.size());
    }
    catch (const std::exception& e)
    {
      ROS_ERROR("osmag_navigator: cannot load ~osmag_file: %s (planning without the passage graph)", e.what());
      map_.reset();
      graph_.reset();
    }
  }

  void onLevel(const std_msgs::String::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (nav::sameLevel(msg->data, level_) && grid_ok_)
      return;
    ROS_INFO("osmag_navigator: level %s", msg->data.c_str());
    const bool changed = !nav::sameLevel(msg->data, level_);
    level_ = msg->data;
    if (changed)
      overlay_->clear();
    if (render_self_)
      renderLevelLocked(level_);
    else if (grid_ok_)
      bindPlanners();
  }

  void renderLevel(const std::string& level)
  {
    std::lock_guard<std::mutex> lock(mu_);
    renderLevelLocked(level);
  }

  void renderLevelLocked(const std::string& level)
  {
#ifdef OSMAG_HAVE_RASTERIZER
    if (!map_)
    {
      ROS_ERROR("osmag_navigator: ~render_self needs a loadable ~osmag_file");
      return;
    }
    try
    {
      osmag::RenderOptions ro;
      ro.wall_thickness = wall_thickness_;
      if (!osmag::parseOutsidePolicy(outside_, &ro.outside))
        ROS_WARN("osmag_navigator: ~outside '%s' is not unknown|lethal|free", outside_.c_str());
      osmag::MapRenderOptions mo;
      mo.closed_passages = osmag::splitList(closed_passages_);
      const ros::WallTime t0 = ros::WallTime::now();
      nav::NavGrid grid = nav::renderLevel(*map_, level, resolution_, 0.5, ro, mo);
      grid.frame_id = global_frame_;
      ROS_INFO("osmag_navigator: rendered level %s: %dx%d cells in %.1f ms", level.c_str(), grid.geometry.width,
               grid.geometry.height, (ros::WallTime::now() - t0).toSec() * 1e3);
      setGridLocked(grid);
      map_pub_.publish(toMsg(grid));
    }
    catch (const std::exception& e)
    {
      ROS_ERROR("osmag_navigator: cannot render level %s: %s", level.c_str(), e.what());
    }
#else
    (void)level;
    ROS_ERROR("osmag_navigator: built without the rasterizer: ~render_self is not available");
#endif
  }

  void onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg)
  {
    nav::NavGrid grid;
    grid.geometry.width = static_cast<int>(msg->info.width);
    grid.geometry.height = static_cast<int>(msg->info.height);
    grid.geometry.resolution = msg->info.resolution;
    grid.geometry.origin_x = msg->info.origin.position.x;
    grid.geometry.origin_y = msg->info.origin.position.y;
    grid.data = msg->data;
    grid.frame_id = msg->header.frame_id.empty() ? global_frame_ : msg->header.frame_id;
    if (std::abs(yawOf(msg->info.origin.orientation)) > 1e-6)
      ROS_WARN_ONCE("osmag_navigator: %s has a rotated origin: ignored", map_topic_.c_str());
    if (grid.frame_id != global_frame_)
      ROS_WARN_ONCE("osmag_navigator: %s is in frame '%s', ~global_frame is '%s': planning in '%s'",
                    map_topic_.c_str(), grid.frame_id.c_str(), global_frame_.c_str(), grid.frame_id.c_str());
    std::lock_guard<std::mutex> lock(mu_);
    setGridLocked(grid);
  }

  void setGridLocked(const nav::NavGrid& grid)
  {
    const ros::WallTime t0 = ros::WallTime::now();
    grid_frame_ = grid.frame_id;
    const bool same_geometry = grid_ok_ && costs_.geometry().sameAs(grid.geometry);
    try
    {
      costs_.reset(grid, cost_);
    }
    catch (const std::invalid_argument& e)
    {
      grid_ok_ = false;
      ROS_ERROR("osmag_navigator: grid %dx%d @ %g m not usable: %s", grid.geometry.width, grid.geometry.height,
                grid.geometry.resolution, e.what());
      return;
    }
    grid_ok_ = costs_.valid();
    if (!same_geometry)
      overlay_window_ = nav::CellWindow();
    reprojectOverlayLocked();
    bindPlanners();
    loop_.requestReplan();
    ++grid_seq_;
    ROS_INFO("osmag_navigator: grid %dx%d @ %.3f m in '%s' (level '%s'): costs + planner set-up %.1f ms",
             grid.geometry.width, grid.geometry.height, grid.geometry.resolution, grid_frame_.c_str(), level_.c_str(),
             (ros::WallTime::now() - t0).toSec() * 1e3);
  }

  void bindPlanners()
  {
    // the passage graph is in the osmag frame: use it only for a grid in that frame, on a known level
    if (graph_ && hopt_.enabled && !level_.empty() && grid_frame_ == osmag_frame_name())
      planner_.setLevel(graph_.get(), level_, &costs_);
    else
      planner_.setGrid(&costs_);
    approach_planner_.bind(&costs_, planner_.hasGraph() ? &planner_.labels() : nullptr, graph_.get());
    approach_dirty_ = false;
  }

  std::string osmag_frame_name() const { return global_frame_; }

  static nav_msgs::OccupancyGrid toMsg(const nav::NavGrid& g)
  {
    nav_msgs::OccupancyGrid m;
    m.header.frame_id = g.frame_id;
    m.header.stamp = ros::Time::now();
    m.info.resolution = static_cast<float>(g.geometry.resolution);
    m.info.width = static_cast<uint32_t>(g.geometry.width);
    m.info.height = static_cast<uint32_t>(g.geometry.height);
    m.info.origin.position.x = g.geometry.origin_x;
    m.info.origin.position.y = g.geometry.origin_y;
    m.info.origin.orientation.w = 1.0;
    m.data = g.data;
    return m;
  }

  // ------------------------------------------------------------------------------------------ sensors
  /// The frame of the grid (global_frame until a grid arrived).
  std::string gridFrame()
  {
    std::lock_guard<std::mutex> lock(mu_);
    return grid_frame_.empty() ? global_frame_ : grid_frame_;
  }

  bool sensorTransform(const std::string& frame, const ros::Time& stamp, tf2::Transform* out)
  {
    geometry_msgs::TransformStamped ts;
    const std::string target = gridFrame();
    try
    {
      ts = tf_.lookupTransform(target, frame, stamp, ros::Duration(0.1));
    }
    catch (const tf2::TransformException&)
    {
      try
      {
        ts = tf_.lookupTransform(target, frame, ros::Time(0));
      }
      catch (const tf2::TransformException& e)
      {
        ROS_WARN_THROTTLE(5.0, "osmag_navigator: no transform for sensor frame '%s': %s", frame.c_str(), e.what());
        return false;
      }
    }
    tf2::fromMsg(ts.transform, *out);
    return true;
  }

  bool rateOk(size_t idx, const ros::Time& stamp)
  {
    if (sensor_rate_ <= 0.0)
      return true;
    const ros::Time now = stamp.isZero() ? ros::Time::now() : stamp;
    if (!last_sensor_[idx].isZero() && (now - last_sensor_[idx]).toSec() < 1.0 / sensor_rate_ &&
        now >= last_sensor_[idx])
      return false;
    last_sensor_[idx] = now;
    return true;
  }

  void onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg, size_t idx)
  {
    if (!grid_ok_ || !rateOk(idx, msg->header.stamp))
      return;
    tf2::Transform T;
    if (!sensorTransform(msg->header.frame_id, msg->header.stamp, &T))
      return;
    const size_t n = static_cast<size_t>(msg->width) * msg->height;
    const size_t stride = max_points_ > 0 ? std::max<size_t>(1, (n + max_points_ - 1) / max_points_) : 1;
    std::vector<nav::Point3> pts;
    pts.reserve(n / stride + 1);
    try
    {
      sensor_msgs::PointCloud2ConstIterator<float> x(*msg, "x"), y(*msg, "y"), z(*msg, "z");
      for (size_t i = 0; i < n; ++i, ++x, ++y, ++z)
      {
        if (i % stride)
          continue;
        if (!std::isfinite(*x) || !std::isfinite(*y) || !std::isfinite(*z))
          continue;
        const tf2::Vector3 p = T * tf2::Vector3(*x, *y, *z);
        pts.push_back(nav::Point3(p.x(), p.y(), p.z()));
      }
    }
    catch (const std::exception& e)
    {
      ROS_WARN_THROTTLE(5.0, "osmag_navigator: cloud on '%s' without x/y/z float fields: %s",
                        cloud_topics_[idx].c_str(), e.what());
      return;
    }
    const tf2::Vector3 o = T.getOrigin();
    integrate(nav::Point3(o.x(), o.y(), o.z()), pts, std::vector<nav::Point3>());
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg, size_t idx)
  {
    if (!grid_ok_ || !rateOk(idx, msg->header.stamp))
      return;
    tf2::Transform T;
    if (!sensorTransform(msg->header.frame_id, msg->header.stamp, &T))
      return;
    std::vector<nav::Point3> pts, clear;
    for (size_t i = 0; i < msg->ranges.size(); ++i)
    {
      const double r = msg->ranges[i];
      const double a = msg->angle_min + i * msg->angle_increment;
      if (std::isnan(r) || r < msg->range_min)
        continue;
      const bool no_return = !std::isfinite(r) || r >= msg->range_max;
      if (no_return && !clear_on_max_range_)
        continue;
      const double rr = no_return ? msg->range_max : r;
      const tf2::Vector3 p = T * tf2::Vector3(rr * std::cos(a), rr * std::sin(a), 0.0);
      (no_return ? clear : pts).push_back(nav::Point3(p.x(), p.y(), p.z()));
    }
    const tf2::Vector3 o = T.getOrigin();
    integrate(nav::Point3(o.x(), o.y(), o.z()), pts, clear);
  }

  void integrate(const nav::Point3& origin, const std::vector<nav::Point3>& pts,
                 const std::vector<nav::Point3>& clear)
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!grid_ok_)
      return;
    const nav::Box2 box = overlay_->insertScan(origin, pts, clear);
    const nav::CellWindow w = box.cells(costs_.geometry(), 1);
    if (w.empty())
      return;
    std::vector<uint8_t> patch;
    overlay_->project(costs_.geometry(), w, &patch);
    const nav::CellWindow changed = costs_.setOverlay(w, patch);
    if (changed.empty())
      return;
    overlay_window_.add(w.clipped(costs_.geometry()));
    obstacles_dirty_ = true;
    approach_dirty_ = true;
    if (pathBlockedLocked())
    {
      if (!loop_.replanRequested())
        ROS_INFO("osmag_navigator: an obstacle blocks the current path: replanning");
      loop_.requestReplan();
    }
  }

  void reprojectOverlayLocked()
  {
    const nav::Box2 box = overlay_->occupiedBox();
    if (box.empty())
      return;
    const nav::CellWindow w = box.cells(costs_.geometry(), 1);
    std::vector<uint8_t> patch;
    overlay_->project(costs_.geometry(), w, &patch);
    costs_.setOverlay(w, patch);
    overlay_window_.add(w.clipped(costs_.geometry()));
    obstacles_dirty_ = true;
  }

  /// A cell of the current path ahead of the robot is blocked.
  bool pathBlockedLocked() const
  {
    const nav::PurePursuit& pursuit = loop_.pursuit();
    if (!pursuit.hasPath())
      return false;
    const nav::GridGeometry& g = costs_.geometry();
    const std::vector<nav::Vec2>& pts = pursuit.densePath();
    for (size_t i = pursuit.progress(); i < pts.size(); ++i)
    {
      const nav::Cell c = g.worldToCell(pts[i]);
      if (g.contains(c) && costs_.blocked(g.index(c)))
        return true;
    }
    return false;
  }

  void onObstacleTimer(const ros::TimerEvent&)
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!obstacles_dirty_ || !grid_ok_ || obstacles_pub_.getNumSubscribers() == 0)
      return;
    obstacles_dirty_ = false;
    nav_msgs::OccupancyGrid m;
    const nav::GridGeometry& g = costs_.geometry();
    m.header.frame_id = grid_frame_;
    m.header.stamp = ros::Time::now();
    m.info.resolution = static_cast<float>(g.resolution);
    m.info.width = static_cast<uint32_t>(g.width);
    m.info.height = static_cast<uint32_t>(g.height);
    m.info.origin.position.x = g.origin_x;
    m.info.origin.position.y = g.origin_y;
    m.info.origin.orientation.w = 1.0;
    m.data.assign(g.size(), 0);
    for (size_t i = 0; i < g.size(); ++i)
      if (costs_.overlay(static_cast<int>(i)))
        m.data[i] = 100;
    obstacles_pub_.publish(m);
  }

  bool onClearObstacles(std_srvs::Empty::Request&, std_srvs::Empty::Response&)
  {
    std::lock_guard<std::mutex> lock(mu_);
    overlay_->clear();
    if (grid_ok_)
      costs_.clearOverlay();
    overlay_window_ = nav::CellWindow();
    obstacles_dirty_ = true;
    approach_dirty_ = true;
    loop_.requestReplan();
    ROS_INFO("osmag_navigator: obstacles cleared");
    return true;
  }

  // ------------------------------------------------------------------------------------------ poses
  bool robotPose(nav::Pose2* out, std::string* err)
  {
    const std::string target = gridFrame();
    try
    {
      const geometry_msgs::TransformStamped t = tf_.lookupTransform(target, base_frame_, ros::Time(0));
      out->x = t.transform.translation.x;
      out->y = t.transform.translation.y;
      out->yaw = yawOf(t.transform.rotation);
      return true;
    }
    catch (const tf2::TransformException& e)
    {
      *err = "no transform " + target + " <- " + base_frame_ + ": " + e.what();
      return false;
    }
  }

  bool toGrid(const geometry_msgs::PoseStamped& in, nav::Pose2* out, std::string* err)
  {
    const std::string target = gridFrame();
    geometry_msgs::PoseStamped p = in;
    if (p.header.frame_id.empty())
      p.header.frame_id = target;
    try
    {
      geometry_msgs::PoseStamped q;
      p.header.stamp = ros::Time(0);
      tf_.transform(p, q, target, ros::Duration(tf_timeout_));
      out->x = q.pose.position.x;
      out->y = q.pose.position.y;
      out->yaw = yawOf(q.pose.orientation);
      return true;
    }
    catch (const tf2::TransformException& e)
    {
      *err = "cannot transform the goal from '" + p.header.frame_id + "' to '" + target + "': " + e.what();
      return false;
    }
  }

  nav_msgs::Path toPath(const std::vector<nav::Vec2>& pts, double goal_yaw) const
  {
    nav_msgs::Path path;
    path.header.frame_id = grid_frame_.empty() ? global_frame_ : grid_frame_;
    path.header.stamp = ros::Time::now();
    for (size_t i = 0; i < pts.size(); ++i)
    {
      geometry_msgs::PoseStamped ps;
      ps.header = path.header;
      ps.pose.position.x = pts[i].x;
      ps.pose.position.y = pts[i].y;
      double yaw = goal_yaw;
      if (i + 1 < pts.size())
        yaw = std::atan2(pts[i + 1].y - pts[i].y, pts[i + 1].x - pts[i].x);
      ps.pose.orientation = quatOf(yaw);
      path.poses.push_back(ps);
    }
    return path;
  }

  // ------------------------------------------------------------------------------------------ services
  bool onMakePlan(nav_msgs::GetPlan::Request& req, nav_msgs::GetPlan::Response& res)
  {
    std::string err;
    nav::Pose2 s, g;
    const bool start_given = !req.start.header.frame_id.empty();
    if ((start_given ? !toGrid(req.start, &s, &err) : !robotPose(&s, &err)) || !toGrid(req.goal, &g, &err))
    {
      ROS_WARN("osmag_navigator: make_plan: %s", err.c_str());
      return true;
    }
    std::lock_guard<std::mutex> lock(mu_);
    if (!grid_ok_)
    {
      ROS_WARN("osmag_navigator: make_plan: no grid yet");
      return true;
    }
    nav::PlanOptions opt = popt_;
    opt.snap_radius = std::max(opt.snap_radius, static_cast<double>(req.tolerance));
    const nav::HierarchicalResult r = planner_.plan(s.position(), g.position(), opt, hopt_);
    if (!r.plan.ok())
    {
      ROS_WARN("osmag_navigator: make_plan: %s", r.plan.message.c_str());
      return true;
    }
    res.plan = toPath(r.plan.points, g.yaw);
    return true;
  }

  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg)
  {
    move_base_msgs::MoveBaseActionGoal g;
    g.header.stamp = ros::Time::now();
    g.goal.target_pose = *msg;
    ROS_INFO("osmag_navigator: goal from %s (%.2f, %.2f) in '%s'", simple_goal_topic_.c_str(),
             msg->pose.position.x, msg->pose.position.y, msg->header.frame_id.c_str());
    goal_pub_.publish(g);
  }

  bool onPathLengths(osmag_llm::PathLengths::Request& req, osmag_llm::PathLengths::Response& res)
  {
    const ros::WallTime t0 = ros::WallTime::now();
    auto fail = [&](const std::string& why) {
      res.success = false;
      res.message = why;
      res.lengths.clear();
      res.elapsed_s = static_cast<float>((ros::WallTime::now() - t0).toSec());
      ROS_WARN("osmag_navigator: path_lengths: %s", why.c_str());
      return true;
    };
    if (!req.goal_levels.empty() && req.goal_levels.size() != req.goals.size())
      return fail("goal_levels has " + std::to_string(req.goal_levels.size()) + " entries for " +
                  std::to_string(req.goals.size()) + " goals: give none or one per goal");
    std::string err;
    nav::Pose2 s;
    if (req.start.header.frame_id.empty() ? !robotPose(&s, &err) : !toGrid(req.start, &s, &err))
      return fail("start: " + err);
    std::vector<nav::Vec2> goals(req.goals.size());
    std::vector<bool> skip(req.goals.size(), false);
    std::vector<std::string> notes(req.goals.size());
    for (size_t i = 0; i < req.goals.size(); ++i)
    {
      nav::Pose2 g;
      if (!toGrid(req.goals[i], &g, &err))
      {
        skip[i] = true;
        notes[i] = err;
        continue;
      }
      goals[i] = g.position();
    }
    std::lock_guard<std::mutex> lock(mu_);
    if (!grid_ok_)
      return fail("no grid yet (" + map_topic_ + ")");
    const std::string start_level = req.start_level.empty() ? level_ : req.start_level;
    if (!level_.empty() && !nav::sameLevel(start_level, level_))
      return fail("start_level '" + start_level + "' is not the current level '" + level_ +
                  "': paths are planned on the current level's grid");
    for (size_t i = 0; i < req.goals.size(); ++i)
    {
      const std::string gl = req.goal_levels.empty() || req.goal_levels[i].empty() ? start_level : req.goal_levels[i];
      if (!skip[i] && !level_.empty() && !nav::sameLevel(gl, level_))
      {
        skip[i] = true;
        notes[i] = "on level '" + gl + "', not the current level '" + level_ + "'";
      }
    }
    const nav::PathLengths r = nav::pathLengths(planner_, s.position(), goals, popt_, hopt_, &skip);
    res.success = true;
    res.lengths = r.lengths;
    size_t ok = 0;
    std::string why;
    for (size_t i = 0; i < r.lengths.size(); ++i)
    {
      if (r.lengths[i] >= 0.0)
      {
        ++ok;
        continue;
      }
      const std::string& n = notes[i].empty() ? r.notes[i] : notes[i];
      if (why.size() < 400)
        why += "; goal " + std::to_string(i) + ": " + n;
    }
    res.message = std::to_string(ok) + " of " + std::to_string(r.lengths.size()) + " goals reachable" + why;
    res.elapsed_s = static_cast<float>((ros::WallTime::now() - t0).toSec());
    return true;
  }

  bool onApproachPose(osmag_llm::ApproachPose::Request& req, osmag_llm::ApproachPose::Response& res)
  {
    res.same_level = true;
    nav::Pose2 robot;
    std::string err;
    const bool have_robot = req.from_robot && robotPose(&robot, &err);
    if (req.from_robot && !have_robot)
    {
      res.message = err;
      return true;
    }
    nav::Vec2 target_point;
    if (req.node_id.empty())
    {
      geometry_msgs::PoseStamped p;
      p.header = req.target.header;
      p.pose.position = req.target.point;
      p.pose.orientation.w = 1.0;
      nav::Pose2 t;
      if (!toGrid(p, &t, &err))
      {
        res.message = err;
        return true;
      }
      target_point = t.position();
    }
    std::lock_guard<std::mutex> lock(mu_);
    if (!grid_ok_)
    {
      res.message = "no grid yet";
      return true;
    }
    if (approach_dirty_)
    {
      approach_planner_.refresh();
      approach_dirty_ = false;
    }
    const nav::Vec2 rp = robot.position();
    nav::ApproachResult r;
    if (!req.node_id.empty())
    {
      const nav::SemanticTarget* t = graph_ ? graph_->findTarget(req.node_id) : nullptr;
      if (!t)
      {
        res.message = graph_ ? "no semantic node '" + req.node_id + "' in " + osmag_file_
                             : "no ~osmag_file: semantic nodes are unknown (give `target` instead)";
        return true;
      }
      res.level = t->level;
      if (!level_.empty() && !nav::sameLevel(t->level, level_))
      {
        res.same_level = false;
        res.message = "other level: node " + t->sid + " is on level " + t->level + ", the current level is " + level_;
        return true;
      }
      r = approach_planner_.approach(*t, approach_, have_robot ? &rp : nullptr);
    }
    else
    {
      res.level = level_;
      r = approach_planner_.approachPoint(target_point, -1, approach_, have_robot ? &rp : nullptr);
    }
    res.success = r.ok;
    res.message = r.message;
    if (!r.ok)
      return true;
    res.pose.header.frame_id = grid_frame_.empty() ? global_frame_ : grid_frame_;
    res.pose.header.stamp = ros::Time::now();
    res.pose.pose.position.x = r.position.x;
    res.pose.pose.position.y = r.position.y;
    res.pose.pose.orientation = quatOf(r.yaw);
    res.distance = r.distance;
    res.from_viewpoint = r.from_viewpoint;
    if (graph_ && r.area >= 0 && static_cast<size_t>(r.area) < graph_->areas.size())
    {
      res.area_id = graph_->areas[static_cast<size_t>(r.area)].id;
      res.area_name = graph_->areas[static_cast<size_t>(r.area)].name;
    }
    return true;
  }

  // ------------------------------------------------------------------------------------------ the action
  void stop()
  {
    cmd_pub_.publish(geometry_msgs::Twist());
  }

  void abort(const std::string& why)
  {
    stop();
    {
      std::lock_guard<std::mutex> lock(mu_);
      loop_.clear();
    }
    ROS_WARN("osmag_navigator: goal aborted: %s", why.c_str());
    as_->setAborted(move_base_msgs::MoveBaseResult(), why);
  }

  /// The goal in the grid frame, and its level connectors when its frame names another level ("osmag@2").
  bool acceptGoal(const geometry_msgs::PoseStamped& in, nav::Pose2* goal, std::string* err)
  {
    std::string frame, level;
    if (!nav::splitGoalFrame(in.header.frame_id, &frame, &level, err))
      return false;
    geometry_msgs::PoseStamped p = in;
    p.header.frame_id = frame;
    if (!toGrid(p, goal, err))
      return false;
    nav::Pose2 robot;
    std::unique_lock<std::mutex> lock(mu_);
    const std::string here = level_;
    if (level.empty() || here.empty() || nav::sameLevel(level, here))
    {
      loop_.start(goal->position(), goal->yaw, level.empty() ? here : level, {});
      return true;
    }
    if (change_level_action_.empty())
      return fail(err, "the goal is on level " + level + ", the robot on level " + here +
                           " and ~change_level_action is empty (no level changes)");
    if (!graph_)
      return fail(err, "the goal is on level " + level + ": a level change needs the passage graph (~osmag_file)");
    lock.unlock();
    const bool have_pose = robotPose(&robot, err);
    lock.lock();
    if (!have_pose)
      return false;
    const nav::LevelHopPlan hp = nav::planLevelHops(*graph_, robot.position(), here, goal->position(), level, mopt_);
    if (!hp.ok)
      return fail(err, hp.message);
    loop_.start(goal->position(), goal->yaw, level, hp.hops);
    std::string via;
    for (const nav::LevelHop& h : hp.hops)
      via += " " + h.area_label + " (" + h.from_level + " -> " + h.to_level + ")";
    ROS_INFO("osmag_navigator: goal on level %s, the robot on level %s: via%s", level.c_str(), here.c_str(),
             via.c_str());
    return true;
  }

  static bool fail(std::string* err, const std::string& why)
  {
    *err = why;
    return false;
  }

  /// Rides `hop` through the ChangeLevel action and waits until the current level and its grid are in.
  bool rideHop(const nav::LevelHop& hop, std::string* err)
  {
    using Client = actionlib::SimpleActionClient<osmag_llm::ChangeLevelAction>;
    if (!level_client_)
      level_client_.reset(new Client(nh_, change_level_action_, true));
    if (!level_client_->waitForServer(ros::Duration(5.0)))
      return fail(err, "no ChangeLevel action server '" + change_level_action_ + "' (to ride " + hop.area_label +
                           " from level " + hop.from_level + " to " + hop.to_level + ")");
    const int seq0 = grid_seq_;
    osmag_llm::ChangeLevelGoal g;
    g.connector_area_id = hop.area_id;
    g.from_level = hop.from_level;
    g.to_level = hop.to_level;
    ROS_INFO("osmag_navigator: at %s: change_level from level %s to %s", hop.area_label.c_str(),
             hop.from_level.c_str(), hop.to_level.c_str());
    level_client_->sendGoal(g);
    const ros::WallTime t0 = ros::WallTime::now();
    while (ros::ok() && !level_client_->getState().isDone())
    {
      if (as_->isPreemptRequested() || (ros::WallTime::now() - t0).toSec() > level_change_timeout_)
      {
        level_client_->cancelGoal();
        return fail(err, as_->isPreemptRequested() ? "preempted during the level change"
                                                   : "change_level did not end within ~level_change_timeout");
      }
      ros::WallDuration(0.05).sleep();
    }
    const osmag_llm::ChangeLevelResultConstPtr r = level_client_->getResult();
    if (!r || level_client_->getState() != actionlib::SimpleClientGoalState::SUCCEEDED ||
        r->outcome != osmag_llm::ChangeLevelResult::SUCCESS)
      return fail(err, "change_level through " + hop.area_label + " failed (" +
                           level_client_->getState().toString() + ", outcome " +
                           std::to_string(r ? r->outcome : 99) + "): " + (r ? r->message : std::string("no result")));
    if (!fixed_level_.empty())
    {
      std::lock_guard<std::mutex> lock(mu_);
      level_ = hop.to_level;
      overlay_->clear();
      if (render_self_)
        renderLevelLocked(level_);
    }
    const ros::WallTime t1 = ros::WallTime::now();
    while (ros::ok())
    {
      {
        std::lock_guard<std::mutex> lock(mu_);
        if (nav::sameLevel(level_, hop.to_level) && grid_ok_ && (grid_seq_ != seq0 || render_self_))
          break;
      }
      if (as_->isPreemptRequested())
        return fail(err, "preempted while waiting for level " + hop.to_level);
      if ((ros::WallTime::now() - t1).toSec() > level_switch_timeout_)
        return fail(err, "rode " + hop.area_label + " to level " + hop.to_level + " but no grid of that level came (" +
                             level_topic_ + ", " + map_topic_ + ") within ~level_switch_timeout");
      ros::WallDuration(0.05).sleep();
    }
    ROS_INFO("osmag_navigator: on level %s after %.1f s", hop.to_level.c_str(), (ros::WallTime::now() - t0).toSec());
    return true;
  }

  void execute(const move_base_msgs::MoveBaseGoalConstPtr& goal_msg)
  {
    nav::Pose2 goal;
    std::string err;
    // wait for a grid (the map server may still be starting)
    const ros::WallTime wait_start = ros::WallTime::now();
    while (ros::ok() && !grid_ok_ && (ros::WallTime::now() - wait_start).toSec() < map_timeout_)
      ros::WallDuration(0.05).sleep();
    if (!grid_ok_)
      return abort("no grid: nothing received on " + (render_self_ ? std::string("~render_self") : map_topic_) +
                   " within ~map_timeout");
    if (!acceptGoal(goal_msg->target_pose, &goal, &err))
      return abort(err);
    ROS_INFO("osmag_navigator: new goal %s in '%s'", fmt("(%.2f, %.2f)", goal.x, goal.y).c_str(),
             gridFrame().c_str());
    ros::Rate rate(std::max(1.0, controller_frequency_));
    ros::Time tf_ok = ros::Time::now();
    const nav::GoalLoop::PlanFn plan = [this](const nav::Vec2& from, const nav::Vec2& to) {
      return planner_.plan(from, to, popt_, hopt_);
    };
    while (ros::ok())
    {
      if (as_->isPreemptRequested())
      {
        if (as_->isNewGoalAvailable())
        {
          const move_base_msgs::MoveBaseGoalConstPtr next = as_->acceptNewGoal();
          if (!acceptGoal(next->target_pose, &goal, &err))
            return abort(err);
          ROS_INFO("osmag_navigator: goal replaced by %s", fmt("(%.2f, %.2f)", goal.x, goal.y).c_str());
          continue;
        }
        stop();
        {
          std::lock_guard<std::mutex> lock(mu_);
          loop_.clear();
        }
        ROS_INFO("osmag_navigator: goal preempted");
        as_->setPreempted(move_base_msgs::MoveBaseResult(), "preempted");
        return;
      }
      nav::Pose2 robot;
      if (!robotPose(&robot, &err))
      {
        stop();
        if ((ros::Time::now() - tf_ok).toSec() > tf_timeout_)
          return abort(err);
        rate.sleep();
        continue;
      }
      tf_ok = ros::Time::now();
      nav::GoalTick t;
      nav::LevelHop hop;
      {
        std::lock_guard<std::mutex> lock(mu_);
        t = loop_.tick(robot, ros::Time::now().toSec(), plan, costs_.overlayCount());
        if (t.step == nav::GoalStep::kChangeLevel)
          hop = *loop_.goal().pendingHop();
        if (t.planned)
          plan_pub_.publish(toPath(t.plan.plan.points, loop_.goal().targetYaw(robot.yaw)));
      }
      if (t.planned)
      {
        if (t.freed_after >= 0.0)
          ROS_INFO("osmag_navigator: a path is free again after %.1f s", t.freed_after);
        ROS_DEBUG("osmag_navigator: plan %d: %.2f m, %zu cells, %.1f ms (%s)", loop_.plans(), t.plan.plan.length,
                  t.plan.expanded_total, t.plan.total_ms, t.plan.mode.c_str());
      }
      if (t.blocked_started)
        ROS_WARN("osmag_navigator: no path (%s); waiting up to %.1f s for the obstacles to clear", t.message.c_str(),
                 loop_.params().blocked_timeout);
      switch (t.step)
      {
        case nav::GoalStep::kAbort:
          return abort(t.message);
        case nav::GoalStep::kWait:
          stop();
          break;
        case nav::GoalStep::kChangeLevel:
          stop();
          if (!rideHop(hop, &err))
          {
            if (as_->isPreemptRequested())
              continue;  // handled at the top of the loop (a new goal or a cancel)
            return abort(err);
          }
          {
            std::lock_guard<std::mutex> lock(mu_);
            loop_.hopDone();
          }
          continue;
        case nav::GoalStep::kDone:
          stop();
          ROS_INFO("osmag_navigator: goal reached");
          as_->setSucceeded(move_base_msgs::MoveBaseResult(), "goal reached");
          return;
        case nav::GoalStep::kDrive:
        {
          geometry_msgs::Twist tw;
          tw.linear.x = t.cmd.v;
          tw.angular.z = t.cmd.w;
          cmd_pub_.publish(tw);
          move_base_msgs::MoveBaseFeedback fb;
          fb.base_position.header.frame_id = gridFrame();
          fb.base_position.header.stamp = ros::Time::now();
          fb.base_position.pose.position.x = robot.x;
          fb.base_position.pose.position.y = robot.y;
          fb.base_position.pose.orientation = quatOf(robot.yaw);
          as_->publishFeedback(fb);
          break;
        }
      }
      rate.sleep();
    }
    stop();
  }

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

  // state (mu_)
  std::mutex mu_;
  std::unique_ptr<osmag::Map> map_;
  std::unique_ptr<nav::RouteGraph> graph_;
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
