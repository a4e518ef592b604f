// osmag_navigator: the map file, the level, the grid (osmag/map or rendered here), the sensor intake
// (clouds, scans -> the OctoMap overlay) and ~clear_obstacles. See navigator.h.
#include "navigator.h"

#include <sys/stat.h>
#include <unistd.h>

#ifdef OSMAG_HAVE_RASTERIZER
#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/render_map.h"
#endif

namespace osmag_navigator
{

// ------------------------------------------------------------------------------------------ map and level
bool Navigator::readMap(std::shared_ptr<osmag::Map>* map, std::unique_ptr<nav::RouteGraph>* graph,
                        std::string* error) const
{
  try
  {
    if (observations_file_.empty() || access(observations_file_.c_str(), F_OK) != 0)
      *map = osmag::ros_helpers::loadMapFile(osmag_file_, error);
    else
      *map = std::make_shared<osmag::Map>(osmag::loadMapWithObservations(osmag_file_, observations_file_));
    if (*map)
      graph->reset(new nav::RouteGraph(nav::routeGraphFromMap(**map)));
  }
  catch (const std::exception& e)
  {
    *error = e.what();
    map->reset();
  }
  return *map != nullptr;
}

std::string Navigator::inputStamp() const
{
  std::string out;
  for (const std::string& path : {osmag_file_, observations_file_})
  {
    struct stat st;
    out += path.empty() || stat(path.c_str(), &st) != 0
               ? std::string("-;")
               : std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec) + ":" +
                     std::to_string(st.st_size) + ";";
  }
  return out;
}

void Navigator::loadMapFile()
{
  std::string error;
  loaded_stamp_ = inputStamp();
  if (!readMap(&map_, &graph_, &error))
  {
    ROS_ERROR("osmag_navigator: cannot load ~osmag_file: %s (planning without the passage graph)", error.c_str());
    graph_.reset();
    return;
  }
  ROS_INFO("osmag_navigator: %s: %zu areas, %zu doors, %zu semantic nodes", osmag_file_.c_str(),
           graph_->areas.size(), graph_->doors.size(), graph_->targets.size());
}

void Navigator::onMapVersion(const std_msgs::String::ConstPtr& msg)
{
  if (msg->data == map_version_)
    return;
  const std::string stamp = inputStamp();
  if (stamp == loaded_stamp_)
  {
    map_version_ = msg->data;  // the files this map was loaded from (the first version after start-up)
    return;
  }
  std::string error;
  std::shared_ptr<osmag::Map> m;
  std::unique_ptr<nav::RouteGraph> g;
  if (!readMap(&m, &g, &error))  // outside the lock: goals go on meanwhile
  {
    ROS_ERROR("osmag_navigator: map version %s: %s (the previous map stays)", msg->data.substr(0, 12).c_str(),
              error.c_str());
    return;
  }
  std::lock_guard<std::mutex> lock(mu_);
  map_version_ = msg->data;
  loaded_stamp_ = stamp;
  map_ = m;
  g.swap(graph_);  // the old graph lives on in g until the planners are rebound
  if (grid_ok_)
    bindPlanners();  // the approach planner and the route use the moved nodes from now on
  ROS_INFO("osmag_navigator: map version %s (%s): %zu semantic nodes", map_version_.substr(0, 12).c_str(),
           observations_file_.c_str(), graph_->targets.size());
}

void Navigator::onLevel(const std_msgs::String::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mu_);
  if (nav::sameLevel(msg->data, level_) && grid_ok_)
    return;
  ROS_INFO("osmag_navigator: level %s", msg->data.c_str());
  const bool changed = !nav::sameLevel(msg->data, level_);
  level_ = msg->data;
  if (changed)
  {
    // the obstacles seen on the old level, also those already projected onto a new grid that came first, and the
    // scans still in flight from there
    clearObstaclesLocked();
    sensors_since_s_ = ros::Time::now().toSec();
  }
  if (render_self_)
    renderLevelLocked(level_);
  else if (grid_ok_)
    bindPlanners();
}

void Navigator::renderLevel(const std::string& level)
{
  std::lock_guard<std::mutex> lock(mu_);
  renderLevelLocked(level);
}

void Navigator::renderLevelLocked(const std::string& level)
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

void Navigator::onMap(const nav_msgs::OccupancyGrid::ConstPtr& msg)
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

void Navigator::setGridLocked(const nav::NavGrid& grid)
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

void Navigator::bindPlanners()
{
  // the passage graph is in the osmag frame: use it only for a grid in that frame, on a known level
  if (graph_ && hopt_.enabled && !level_.empty() && grid_frame_ == osmag_frame_name())
    planner_.setLevel(graph_.get(), level_, &costs_);
  else
    planner_.setGrid(&costs_);
  approach_planner_.bind(&costs_, planner_.hasGraph() ? &planner_.labels() : nullptr, graph_.get());
  approach_dirty_ = false;
}

nav_msgs::OccupancyGrid Navigator::toMsg(const nav::NavGrid& g)
{
  nav_msgs::OccupancyGrid m;
  osmag::ros_helpers::setGridHeader(&m, g.frame_id, ros::Time::now(), g.geometry.resolution, g.geometry.width,
                                    g.geometry.height, g.geometry.origin_x, g.geometry.origin_y);
  m.data = g.data;
  return m;
}

// ------------------------------------------------------------------------------------------ sensors
/// The frame of the grid (global_frame until a grid arrived).
std::string Navigator::gridFrame()
{
  std::lock_guard<std::mutex> lock(mu_);
  return grid_frame_.empty() ? global_frame_ : grid_frame_;
}

bool Navigator::sensorTransform(const std::string& frame, const ros::Time& stamp, tf2::Transform* out)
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

bool Navigator::rateOk(size_t idx, const ros::Time& stamp)
{
  if (!stamp.isZero() && stamp.toSec() < sensors_since_s_)
    return false;  // taken before the level change
  if (sensor_rate_ <= 0.0)
    return true;
  const ros::Time now = stamp.isZero() ? ros::Time::now() : stamp;
  if (!last_sensor_[idx].isZero() && (now - last_sensor_[idx]).toSec() < 1.0 / sensor_rate_ &&
      now >= last_sensor_[idx])
    return false;
  last_sensor_[idx] = now;
  return true;
}

void Navigator::onCloud(const sensor_msgs::PointCloud2::ConstPtr& msg, size_t idx)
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

void Navigator::onScan(const sensor_msgs::LaserScan::ConstPtr& msg, size_t idx)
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

void Navigator::integrate(const nav::Point3& origin, const std::vector<nav::Point3>& pts,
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

void Navigator::reprojectOverlayLocked()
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
bool Navigator::pathBlockedLocked() const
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

void Navigator::onObstacleTimer(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mu_);
  if (!obstacles_dirty_ || !grid_ok_ || obstacles_pub_.getNumSubscribers() == 0)
    return;
  obstacles_dirty_ = false;
  nav_msgs::OccupancyGrid m;
  const nav::GridGeometry& g = costs_.geometry();
  osmag::ros_helpers::setGridHeader(&m, grid_frame_, ros::Time::now(), g.resolution, g.width, g.height, g.origin_x,
                                    g.origin_y);
  m.data.assign(g.size(), 0);
  for (size_t i = 0; i < g.size(); ++i)
    if (costs_.overlay(static_cast<int>(i)))
      m.data[i] = 100;
  obstacles_pub_.publish(m);
}

void Navigator::clearObstaclesLocked()
{
  overlay_->clear();
  if (grid_ok_)
    costs_.clearOverlay();
  overlay_window_ = nav::CellWindow();
  obstacles_dirty_ = true;
  approach_dirty_ = true;
  loop_.requestReplan();
}

bool Navigator::onClearObstacles(std_srvs::Empty::Request&, std_srvs::Empty::Response&)
{
  std::lock_guard<std::mutex> lock(mu_);
  clearObstaclesLocked();
  ROS_INFO("osmag_navigator: obstacles cleared");
  return true;
}

}  // namespace osmag_navigator
