// osmag_llm/OsmagGlobalPlanner: the osmag planner core as a nav_core::BaseGlobalPlanner for move_base
// (docs/navigation.md). Plans on the global costmap's own costs (its inflation layer gives the clearance): with
// ~osmag_file, the hierarchical planner (passage-graph route, door costs per area computed on first need and cached,
// A* restricted to the route's areas and guided by the door fields; plain A* as the fallback), else plain A*. The
// costmap is mirrored, not copied per call: only 64 x 64 tiles that changed since the last plan are re-read, and the
// door costs of the areas they touch are dropped. Start and goal in any tf frame are transformed into the costmap
// frame; the published plan is densified (no gap longer than ~plan_spacing) whatever the shortcut.
// Built only when nav_core and costmap_2d are found.
#include "osmag_llm/ros/osmag_global_planner.h"

#include <cmath>
#include <stdexcept>

#include <nav_msgs/Path.h>
#include <pluginlib/class_list_macros.hpp>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "osmag_llm/map/loader.h"
#include "osmag_llm/ros/level_param.h"
#include "osmag_llm/ros/map_helpers.h"
#include "osmag_llm/planner/map_adapter.h"

namespace osmag_llm
{

namespace nav = osmag::nav;

void OsmagGlobalPlanner::initialize(std::string name, costmap_2d::Costmap2DROS* costmap_ros)
{
  if (initialized_)
    return;
  costmap_ = costmap_ros->getCostmap();
  frame_ = costmap_ros->getGlobalFrameID();
  setUp(name, true);
}

void OsmagGlobalPlanner::initialize(const std::string& name, costmap_2d::Costmap2D* costmap, const std::string& frame)
{
  if (initialized_)
    return;
  costmap_ = costmap;
  frame_ = frame;
  setUp(name, false);
}

void OsmagGlobalPlanner::setUp(const std::string& name, bool with_tf)
{
  ros::NodeHandle pnh("~/" + name), nh;
  bool allow_unknown = false;
  double unknown_penalty = 1.0, cost_scale = 3.0;
  pnh.param("allow_unknown", allow_unknown, false);
  pnh.param("unknown_penalty", unknown_penalty, 1.0);
  pnh.param("cost_scale", cost_scale, 3.0);
  mirror_.reset(new nav::CostmapMirror(cost_scale, allow_unknown, unknown_penalty));
  pnh.param("shortcut", opt_.shortcut, true);
  pnh.param("snap_radius", opt_.snap_radius, 0.5);
  pnh.param("plan_spacing", plan_spacing_, 0.0);
  pnh.param("tf_timeout", tf_timeout_, 0.5);
  pnh.param("osmag_file", osmag_file_, std::string());
  pnh.param("osmag_frame", osmag_frame_, std::string("osmag"));
  pnh.param("hierarchical", hopt_.enabled, true);
  pnh.param("route_slack", hopt_.route_slack, 0.15);
  pnh.param("heuristic_weight", hopt_.heuristic_weight, hopt_.enabled && !osmag_file_.empty() ? 1.03 : 1.0);
  pnh.param("coarse_resolution", coarse_resolution_, 0.2);
  std::string level_topic;
  try
  {
    level_ = osmag::ros_params::readLevel(pnh, "level");
  }
  catch (const std::exception& e)
  {
    ROS_WARN("OsmagGlobalPlanner %s: %s: following the level topic instead", name.c_str(), e.what());
  }
  pnh.param("level_topic", level_topic, std::string("osmag/current_level"));
  if (with_tf)
  {
    tf_.reset(new tf2_ros::Buffer());
    tf_listener_.reset(new tf2_ros::TransformListener(*tf_));
  }
  if (!osmag_file_.empty() && hopt_.enabled)
  {
    try
    {
      std::string error;
      const std::shared_ptr<osmag::Map> loaded = osmag::ros_helpers::loadMapFile(osmag_file_, &error);
      if (!loaded)
        throw std::runtime_error(error);
      const osmag::Map& map = *loaded;
      graph_osmag_ = nav::routeGraphFromMap(map);
      if (level_.empty() && !level_topic.empty())
        level_sub_ = nh.subscribe(level_topic, 1, &OsmagGlobalPlanner::onLevel, this);
      if (level_.empty() && !map.levels().empty())
        level_ = map.levels().front();
    }
    catch (const std::exception& e)
    {
      ROS_ERROR("OsmagGlobalPlanner %s: %s: planning with plain A*", name.c_str(), e.what());
      osmag_file_.clear();
    }
  }
  else
  {
    opt_.heuristic_weight = 1.0;
  }
  plan_pub_ = pnh.advertise<nav_msgs::Path>("plan", 1);
  // the costmap is usually sized by now (OsmagLayer / StaticLayer wait for their map): mirror it and label the areas
  // here, so the first plan does not pay for it
  if (costmap_->getSizeInCellsX() > 0 && costmap_->getSizeInCellsY() > 0)
  {
    std::lock_guard<std::mutex> guard(mu_);
    sync(costmap_);
    bind(frame_);
  }
  initialized_ = true;
  ROS_INFO("OsmagGlobalPlanner %s: %s on the costmap '%s' (allow_unknown %s, shortcut %s, plan spacing %s)",
           name.c_str(), osmag_file_.empty() ? "plain A*" : ("hierarchical (" + osmag_file_ + ")").c_str(),
           frame_.c_str(), allow_unknown ? "true" : "false",
           opt_.shortcut ? "true" : "false",
           plan_spacing_ > 0 ? (std::to_string(plan_spacing_) + " m").c_str() : "= costmap resolution");
}

bool OsmagGlobalPlanner::makePlan(const geometry_msgs::PoseStamped& start_in,
                                  const geometry_msgs::PoseStamped& goal_in,
                                  std::vector<geometry_msgs::PoseStamped>& plan)
{
  plan.clear();
  if (!initialized_)
  {
    ROS_ERROR("OsmagGlobalPlanner: not initialized");
    return false;
  }
  const std::string frame = frame_;
  geometry_msgs::PoseStamped start, goal;
  std::string err;
  if (!toFrame(start_in, frame, &start, &err) || !toFrame(goal_in, frame, &goal, &err))
  {
    ROS_ERROR("OsmagGlobalPlanner: %s", err.c_str());
    return false;
  }
  std::lock_guard<std::mutex> guard(mu_);
  costmap_2d::Costmap2D* cm = costmap_;
  const nav::CostmapMirror::Update up = sync(cm);
  if (up.reset || level_changed_ || !bound_)
    bind(frame);
  else
    for (const nav::CellWindow& w : up.changed)
      planner_.invalidate(w.grown(1));
  last_ = planner_.plan(nav::Vec2(start.pose.position.x, start.pose.position.y),
                        nav::Vec2(goal.pose.position.x, goal.pose.position.y), opt_, hopt_);
  const nav::HierarchicalResult& r = last_;
  if (!r.plan.ok())
  {
    ROS_WARN("OsmagGlobalPlanner: %s", r.plan.message.c_str());
    return false;
  }
  const double spacing = plan_spacing_ > 0.0 ? plan_spacing_ : grid_.geometry().resolution;
  const std::vector<nav::Vec2> pts = nav::densifyPolyline(r.plan.points, spacing);
  const ros::Time now = ros::Time::now();
  for (size_t i = 0; i < pts.size(); ++i)
  {
    geometry_msgs::PoseStamped p;
    p.header.frame_id = frame;
    p.header.stamp = now;
    p.pose.position.x = pts[i].x;
    p.pose.position.y = pts[i].y;
    if (i + 1 < pts.size())
    {
      const double yaw = std::atan2(pts[i + 1].y - pts[i].y, pts[i + 1].x - pts[i].x);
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
  ROS_DEBUG("OsmagGlobalPlanner: %.2f m, %zu poses, %zu cells expanded, %.1f ms (%s, sync %.1f ms, %zu tiles, "
            "%zu areas computed)", r.plan.length, plan.size(), r.expanded_total, r.total_ms, r.mode.c_str(), up.ms,
            up.changed.size(), r.areas_computed);
  return true;
}

osmag::nav::CostmapMirror::Update OsmagGlobalPlanner::sync(costmap_2d::Costmap2D* cm)
{
  boost::unique_lock<costmap_2d::Costmap2D::mutex_t> lock(*(cm->getMutex()));
  nav::GridGeometry g;
  g.width = static_cast<int>(cm->getSizeInCellsX());
  g.height = static_cast<int>(cm->getSizeInCellsY());
  g.resolution = cm->getResolution();
  g.origin_x = cm->getOriginX();
  g.origin_y = cm->getOriginY();
  return mirror_->sync(g, cm->getCharMap(), &grid_);
}

void OsmagGlobalPlanner::onLevel(const std_msgs::String::ConstPtr& msg)
{
  std::lock_guard<std::mutex> guard(mu_);
  if (msg->data != level_)
  {
    level_ = msg->data;
    level_changed_ = true;
  }
}

bool OsmagGlobalPlanner::toFrame(const geometry_msgs::PoseStamped& in, const std::string& frame,
                                 geometry_msgs::PoseStamped* out, std::string* err)
{
  if (in.header.frame_id.empty() || in.header.frame_id == frame)
  {
    *out = in;
    out->header.frame_id = frame;
    return true;
  }
  if (!tf_)
  {
    *err = "a pose in '" + in.header.frame_id + "', not the costmap frame '" + frame + "' (no tf here)";
    return false;
  }
  try
  {
    geometry_msgs::PoseStamped p = in;
    p.header.stamp = ros::Time(0);
    tf_->transform(p, *out, frame, ros::Duration(tf_timeout_));
    return true;
  }
  catch (const tf2::TransformException& e)
  {
    *err = "cannot transform a pose from '" + in.header.frame_id + "' to the costmap frame '" + frame + "': " +
           e.what();
    return false;
  }
}

/// Binds the planner to the mirrored grid: with the passage graph moved into the costmap frame (osmag_frame ->
/// costmap frame from tf) when there is one, else plain A*.
void OsmagGlobalPlanner::bind(const std::string& frame)
{
  level_changed_ = false;
  bound_ = true;
  planner_.setCoarseResolution(coarse_resolution_);
  if (osmag_file_.empty() || !hopt_.enabled)
  {
    planner_.setGrid(&grid_);
    return;
  }
  graph_ = graph_osmag_;
  if (frame != osmag_frame_ && tf_)
  {
    try
    {
      const geometry_msgs::TransformStamped t =
          tf_->lookupTransform(frame, osmag_frame_, ros::Time(0), ros::Duration(tf_timeout_));
      const geometry_msgs::Quaternion& q = t.transform.rotation;
      double roll, pitch, yaw;
      tf2::Matrix3x3(tf2::Quaternion(q.x, q.y, q.z, q.w)).getRPY(roll, pitch, yaw);
      graph_.transform(t.transform.translation.x, t.transform.translation.y, yaw);
    }
    catch (const tf2::TransformException& e)
    {
      ROS_WARN_THROTTLE(10.0, "OsmagGlobalPlanner: no transform %s <- %s (%s): plain A* until there is one",
                        frame.c_str(), osmag_frame_.c_str(), e.what());
      planner_.setGrid(&grid_);
      bound_ = false;
      return;
    }
  }
  planner_.setLevel(&graph_, level_, &grid_);
  ROS_INFO("OsmagGlobalPlanner: level %s, grid %dx%d @ %.3f m, labels %.1f ms", level_.c_str(),
           grid_.geometry().width, grid_.geometry().height, grid_.geometry().resolution, planner_.setupMs());
}

}  // namespace osmag_llm

PLUGINLIB_EXPORT_CLASS(osmag_llm::OsmagGlobalPlanner, nav_core::BaseGlobalPlanner)
