// osmag_llm::OsmagLayer (include/osmag_llm/osmag_layer.h): the osmAG map rendered into a costmap_2d layer.
#include "osmag_llm/osmag_layer.h"

#include <algorithm>
#include <cmath>

#include <geometry_msgs/TransformStamped.h>
#include <pluginlib/class_list_macros.hpp>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_ros/buffer.h>

#include "osmag_llm/render/render_map.h"
#include "osmag_llm/ros/map_helpers.h"
#include "osmag_llm/ros/render_params.h"

#ifdef OSMAG_HAVE_DYNAMIC_RECONFIGURE
#include <dynamic_reconfigure/server.h>

#include "osmag_llm/OsmagLayerConfig.h"
#endif

PLUGINLIB_EXPORT_CLASS(osmag_llm::OsmagLayer, costmap_2d::Layer)

namespace osmag_llm
{

using osmag::ros_helpers::loadMapFile;
using osmag::ros_helpers::matchLevel;
using osmag::ros_helpers::resolvePassages;

OsmagLayer::OsmagLayer() = default;

OsmagLayer::~OsmagLayer()
{
  dsrv_.reset();
}

void OsmagLayer::readParams(const ros::NodeHandle& nh)
{
  nh.param("osmag_file", osmag_file_, std::string());
  fixed_level_ = osmag::ros_params::readLevel(nh, "level");
  nh.param("level_topic", level_topic_, std::string("osmag/current_level"));
  nh.param("closed_passages_topic", closed_topic_, std::string("osmag/closed_passages"));
  closed_param_ = osmag::ros_params::readStringList(nh, "closed_passages");
  nh.param("closed_from_tags", closed_from_tags_, false);
  nh.param("osmag_frame", osmag_frame_, std::string("osmag"));
  nh.param("extent", extent_mode_, std::string("level"));
  if (extent_mode_ != "map" && extent_mode_ != "level")
  {
    ROS_ERROR("OsmagLayer %s: extent must be map or level, got '%s': using level", name_.c_str(),
              extent_mode_.c_str());
    extent_mode_ = "level";
  }
  nh.param("wait_for_map", wait_for_map_, false);
  nh.param("wait_for_map_timeout", wait_timeout_, 0.0);
  nh.param("size_costmap", size_costmap_, true);
  nh.param("use_maximum", use_maximum_, false);
  nh.param("transform_timeout", transform_timeout_, 5.0);
  nh.param("resolution", resolution_param_, 0.0);
  nh.param("padding", padding_, 0.5);
  bool enabled = true;
  nh.param("enabled", enabled, true), enabled_ = enabled;
  render_options_ = osmag::ros_params::readRenderOptions(nh);
  have_map_to_osmag_ = osmag::ros_params::readMapToOsmag(nh, "map_to_osmag", &map_to_osmag_);
  bool track = layered_costmap_->isTrackingUnknown();
  nh.param("track_unknown_space", track, track), track_unknown_ = track;
}

void OsmagLayer::onInitialize()
{
  ros::NodeHandle nh("~/" + name_), g_nh;
  current_ = readiness_.restart();
  try
  {
    readParams(nh);
  }
  catch (const std::exception& e)
  {
    ROS_ERROR("OsmagLayer %s: %s: the layer stays empty", name_.c_str(), e.what());
    return;
  }
  rasterizer_.setOptions(render_options_);
  following_ = osmag_file_.empty();
  std::string error;
  if (following_)
  {
    if (closed_topic_.empty())
    {
      ROS_ERROR("OsmagLayer %s: neither %s nor closed_passages_topic is set: the layer stays empty", name_.c_str(),
                nh.resolveName("osmag_file").c_str());
      return;
    }
    ROS_INFO("OsmagLayer %s: no osmag_file: rendering the file osmag_map_server announces on %s", name_.c_str(),
             g_nh.resolveName(closed_topic_).c_str());
  }
  else if (!(map_ = loadMapFile(osmag_file_, &error)))
  {
    ROS_ERROR("OsmagLayer %s: %s: the layer stays empty (call %s after fixing it)", name_.c_str(), error.c_str(),
              nh.resolveName("reload").c_str());
  }
  else
  {
    const std::vector<std::string> levels = map_->levels();
    if (!fixed_level_.empty())
    {
      level_ = matchLevel(*map_, fixed_level_);
      if (level_.empty())
      {
        ROS_ERROR("OsmagLayer %s: level '%s' is not in %s (levels: %s): using %s", name_.c_str(),
                  fixed_level_.c_str(), osmag_file_.c_str(), osmag::joinLevels(levels).c_str(),
                  levels.empty() ? "0" : levels.front().c_str());
      }
    }
    if (level_.empty())
      level_ = levels.empty() ? std::string(osmag::kDefaultLevel) : levels.front();
    for (const std::string& u : osmag::unknownPassages(*map_, closed_param_))
      ROS_WARN("OsmagLayer %s: closed_passages: '%s' names no passage of %s", name_.c_str(), u.c_str(),
               osmag_file_.c_str());
    closed_ids_ = resolvePassages(*map_, closed_param_, closed_from_tags_);
  }

  // the frame: map_to_osmag when given, else tf (the static map -> osmag of osmag_map_server)
  resolveFrame(map_ ? transform_timeout_ : 0.0);
  if (map_ && frame_ok_)
  {
    rebuildInput();
    if (size_costmap_ && !layered_costmap_->isRolling())
      sizeMasterToExtent();
  }
  // this layer's grid follows the master (resizeMap() above, or later by Costmap2DROS, also calls matchSize())
  costmap_2d::Costmap2D* master = layered_costmap_->getCostmap();
  if (master->getSizeInCellsX() != size_x_ || master->getSizeInCellsY() != size_y_ ||
      master->getResolution() != resolution_ || master->getOriginX() != origin_x_ ||
      master->getOriginY() != origin_y_)
    matchSize();
  need_render_ = true;

  // activate() runs this again: drop the previous subscriptions, service and reconfigure server first
  level_sub_.shutdown();
  closed_sub_.shutdown();
  reload_srv_.shutdown();
  dsrv_.reset();
  if (fixed_level_.empty() && !level_topic_.empty())
    level_sub_ = g_nh.subscribe(level_topic_, 1, &OsmagLayer::onLevel, this);
  if (!closed_topic_.empty())
    closed_sub_ = g_nh.subscribe(closed_topic_, 1, &OsmagLayer::onClosed, this);
  reload_srv_ = nh.advertiseService("reload", &OsmagLayer::onReload, this);

#ifdef OSMAG_HAVE_DYNAMIC_RECONFIGURE
  auto server = std::make_shared<dynamic_reconfigure::Server<OsmagLayerConfig>>(nh);
  server->setCallback([this](OsmagLayerConfig& config, uint32_t level) { onReconfigure(config, level); });
  dsrv_ = server;
#endif
  if (wait_for_map_)
    waitForMap();
  ROS_INFO("OsmagLayer %s: %s level %s in frame %s (%s), %s, %zu closed passages", name_.c_str(),
           following_ ? "(the map server's file)" : osmag_file_.c_str(),
           level_.empty() ? "(not yet known)" : level_.c_str(), layered_costmap_->getGlobalFrameID().c_str(),
           frame_ok_ ? "transform resolved" : "waiting for the transform",
           size_costmap_ ? "sizes the costmap" : "overlay", closed_ids_.size());
}

void OsmagLayer::waitForMap()
{
  // as StaticLayer: move_base (its make_plan too) waits here until the map is in and the costmap sized to it
  const ros::WallTime t0 = ros::WallTime::now();
  ros::WallTime last_note = t0;
  while (ros::ok() && !(map_ && frame_ok_))
  {
    if (wait_timeout_ > 0.0 && (ros::WallTime::now() - t0).toSec() > wait_timeout_)
    {
      ROS_ERROR("OsmagLayer %s: no map after %.1f s (wait_for_map_timeout): the costmap starts without it",
                name_.c_str(), wait_timeout_);
      return;
    }
    if ((ros::WallTime::now() - last_note).toSec() > 5.0 && (last_note = ros::WallTime::now(), true))
      ROS_INFO("OsmagLayer %s: waiting for %s", name_.c_str(), readiness_.waitingFor(map_ != nullptr, frame_ok_));
    ros::spinOnce();
    applyPending();
    if (map_ && !frame_ok_ && resolveFrame(0.1))
    {
      rebuildInput();
      if (size_costmap_ && !layered_costmap_->isRolling())
        sizeMasterToExtent();
      need_render_ = true;
    }
    ros::WallDuration(0.05).sleep();
  }
}

bool OsmagLayer::resolveFrame(double timeout)
{
  const std::string global = layered_costmap_->getGlobalFrameID();
  if (have_map_to_osmag_)
  {
    osmag_to_global_ = map_to_osmag_.inverse();
    frame_ok_ = true;
    return true;
  }
  if (global == osmag_frame_)
  {
    osmag_to_global_ = osmag::Transform2D();
    frame_ok_ = true;
    return true;
  }
  if (!tf_)
    return false;
  try
  {
    const geometry_msgs::TransformStamped t =
        tf_->lookupTransform(global, osmag_frame_, ros::Time(0), ros::Duration(std::max(0.0, timeout)));
    tf2::Quaternion q(t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
                      t.transform.rotation.w);
    double roll, pitch, yaw;
    tf2::Matrix3x3(q).getRPY(roll, pitch, yaw);
    osmag_to_global_ = osmag::Transform2D(t.transform.translation.x, t.transform.translation.y, yaw, 1.0);
    frame_ok_ = true;
    ROS_INFO("OsmagLayer %s: %s -> %s from tf: x %.3f y %.3f yaw %.5f", name_.c_str(), global.c_str(),
             osmag_frame_.c_str(), osmag_to_global_.x, osmag_to_global_.y, osmag_to_global_.yaw);
    return true;
  }
  catch (const tf2::TransformException& e)
  {
    if (timeout > 0.0 || (ros::Time::now() - last_frame_warning_).toSec() > 5.0)
    {
      ROS_WARN("OsmagLayer %s: no transform %s -> %s yet (%s); set %s/map_to_osmag or publish it "
               "(osmag_map_server ~map_to_osmag)",
               name_.c_str(), global.c_str(), osmag_frame_.c_str(), e.what(), name_.c_str());
      last_frame_warning_ = ros::Time::now();
    }
    return false;
  }
}

void OsmagLayer::rebuildInput()
{
  osmag::MapRenderOptions mo;
  mo.closed_passages.assign(closed_ids_.begin(), closed_ids_.end());
  input_ = osmag::fromMap(*map_, level_, mo);
  input_.transform(osmag_to_global_);
  if (extent_mode_ == "level")
    extent_ = input_.extent();
  else
  {
    extent_ = osmag::Extent();
    for (const osmag::Area& a : map_->areas())
      for (const osmag::Point& p : a.polygon)
        extent_.add(osmag_to_global_.apply(p));
  }
}

void OsmagLayer::sizeMasterToExtent()
{
  if (extent_.empty())
    return;
  costmap_2d::Costmap2D* master = layered_costmap_->getCostmap();
  double res = resolution_param_;
  if (!(res > 0.0))
    res = master->getResolution();
  if (!(res > 0.0))
  {
    // plugins are initialised before Costmap2DROS sizes the master: take the costmap's own `resolution`
    const std::size_t slash = name_.find_last_of('/');
    const std::string parent = slash == std::string::npos ? std::string("~") : "~/" + name_.substr(0, slash);
    ros::NodeHandle(parent).param("resolution", res, 0.05);
  }
  osmag::GridSpec spec;
  try
  {
    spec = osmag::GridSpec::fit(extent_, res, padding_);
  }
  catch (const std::exception& e)
  {
    ROS_ERROR("OsmagLayer %s: cannot size the costmap: %s", name_.c_str(), e.what());
    return;
  }
  if (spec.size() > render_options_.max_cells)
  {
    ROS_ERROR("OsmagLayer %s: the osmAG extent needs %d x %d cells at %.3f m, more than max_cells %zu: the costmap "
              "keeps its size",
              name_.c_str(), spec.width, spec.height, res, render_options_.max_cells);
    return;
  }
  if (master->getSizeInCellsX() != static_cast<unsigned int>(spec.width) ||
      master->getSizeInCellsY() != static_cast<unsigned int>(spec.height) || master->getResolution() != res ||
      master->getOriginX() != spec.origin_x || master->getOriginY() != spec.origin_y)
  {
    ROS_INFO("OsmagLayer %s: resizing the costmap to %d x %d cells at %.3f m, origin (%.3f, %.3f)", name_.c_str(),
             spec.width, spec.height, res, spec.origin_x, spec.origin_y);
    // calls matchSize() of every layer, this one included (size_locked: reconfigure keeps this size)
    layered_costmap_->resizeMap(static_cast<unsigned int>(spec.width), static_cast<unsigned int>(spec.height), res,
                                spec.origin_x, spec.origin_y, true);
  }
}

void OsmagLayer::matchSize()
{
  CostmapLayer::matchSize();  // this layer's grid = the master's size, resolution and origin
  need_render_ = true;
}

void OsmagLayer::activate()
{
  onInitialize();
}

void OsmagLayer::deactivate()
{
  level_sub_.shutdown();
  closed_sub_.shutdown();
}

void OsmagLayer::reset()
{
  need_render_ = true;
}

std::string OsmagLayer::currentLevel() const
{
  return level_;
}

std::set<std::string> OsmagLayer::closedPassages() const
{
  return closed_ids_;
}

bool OsmagLayer::requestLevel(const std::string& level, std::string* message)
{
  std::lock_guard<std::mutex> lock(pending_mutex_);
  pending_.level = true;
  pending_.level_value = level;
  has_pending_ = true;
  if (message)
    *message = "level " + level + " queued";
  return true;
}

void OsmagLayer::requestClosed(const std::vector<std::string>& ids_or_names)
{
  std::lock_guard<std::mutex> lock(pending_mutex_);
  pending_.closed = true;
  pending_.closed_refs = ids_or_names;
  has_pending_ = true;
}

bool OsmagLayer::requestReload(const std::string& path, std::string* message)
{
  std::string error;
  std::shared_ptr<const osmag::Map> m = loadMapFile(path, &error);
  if (!m)
  {
    *message = error + " (the layer keeps " + (osmag_file_.empty() ? std::string("nothing") : osmag_file_) + ")";
    return false;
  }
  std::lock_guard<std::mutex> lock(pending_mutex_);
  pending_.map = m;
  pending_.map_path = path;
  has_pending_ = true;
  *message = "loaded " + path + " (" + std::to_string(m->areas().size()) + " areas); applied at the next update";
  return true;
}

void OsmagLayer::onLevel(const std_msgs::String::ConstPtr& msg)
{
  requestLevel(msg->data, nullptr);
}

void OsmagLayer::onClosed(const osmag_llm::ClosedPassages::ConstPtr& msg)
{
  if (following_ && !msg->osmag_file.empty())
  {
    std::string announced;
    {
      std::lock_guard<std::mutex> lock(pending_mutex_);
      announced = announced_file_;
    }
    if (msg->osmag_file != announced)
    {
      std::string message;
      if (!requestReload(msg->osmag_file, &message))
        ROS_ERROR("OsmagLayer %s: %s", name_.c_str(), message.c_str());
      std::lock_guard<std::mutex> lock(pending_mutex_);
      announced_file_ = msg->osmag_file;
    }
  }
  requestClosed(msg->ids);
}

bool OsmagLayer::onReload(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
{
  std::string path;
  ros::NodeHandle("~/" + name_).getParam("osmag_file", path);
  if (path.empty())
  {
    std::lock_guard<std::mutex> lock(pending_mutex_);
    path = following_ ? announced_file_ : osmag_file_;
  }
  res.success = requestReload(path, &res.message);
  if (!res.success)
    ROS_ERROR("OsmagLayer %s: reload failed: %s", name_.c_str(), res.message.c_str());
  return true;
}

#ifdef OSMAG_HAVE_DYNAMIC_RECONFIGURE
void OsmagLayer::onReconfigure(OsmagLayerConfig& config, uint32_t)
{
  osmag::RenderOptions o = render_options_;
  o.wall_thickness = config.wall_thickness;
  o.passage_margin = config.passage_margin;
  o.max_passage_depth = config.max_passage_depth;
  if (!osmag::parseOutsidePolicy(config.outside, &o.outside))
    o.outside = render_options_.outside;
  o.furniture_lethal = config.furniture != "ignore";
  std::lock_guard<std::mutex> lock(pending_mutex_);
  pending_.options = true;
  pending_.render_options = o;
  pending_.use_maximum = config.use_maximum;
  if (config.enabled != enabled_)
  {
    // set here, as StaticLayer does: a disabled layer gets no updateBounds() to apply it in
    enabled_ = config.enabled;
    pending_.enable = true;
    pending_.enabled_value = config.enabled;
  }
  has_pending_ = true;
}
#else
void OsmagLayer::onReconfigure(OsmagLayerConfig&, uint32_t) {}
#endif

void OsmagLayer::applyPending()
{
  Pending p;
  {
    std::lock_guard<std::mutex> lock(pending_mutex_);
    if (!has_pending_)
      return;
    std::swap(p, pending_);
    has_pending_ = false;
  }
  bool rebuild = false, resize = false;
  if (p.level)
    wanted_level_ = p.level_value;
  if (p.closed)
    wanted_closed_ = p.closed_refs;
  if (p.map)
  {
    const bool first = !map_;
    const std::string old_level = level_.empty() ? wanted_level_ : level_;
    map_ = p.map;
    osmag_file_ = p.map_path;
    level_ = matchLevel(*map_, fixed_level_.empty() ? old_level : fixed_level_);
    if (level_.empty())
    {
      const std::vector<std::string> levels = map_->levels();
      level_ = levels.empty() ? std::string(osmag::kDefaultLevel) : levels.front();
    }
    std::set<std::string> kept;
    if (first)
      kept = resolvePassages(*map_, closed_param_, closed_from_tags_);
    for (const std::string& id : closed_ids_)
      if (map_->passage(id))
        kept.insert(id);
    closed_ids_ = kept;
    if (first && !p.closed && !wanted_closed_.empty())
      closed_ids_ = resolvePassages(*map_, wanted_closed_, false);
    ROS_INFO("OsmagLayer %s: %s %s, level %s", name_.c_str(), first ? "loaded" : "reloaded", osmag_file_.c_str(),
             level_.c_str());
    rebuild = resize = true;
  }
  if (p.level && map_)
  {
    const std::string lv = matchLevel(*map_, p.level_value);
    if (lv.empty())
      ROS_ERROR("OsmagLayer %s: level '%s' is not in %s: staying on level %s", name_.c_str(), p.level_value.c_str(),
                osmag_file_.c_str(), level_.c_str());
    else if (lv != level_)
    {
      ROS_INFO("OsmagLayer %s: level %s -> %s", name_.c_str(), level_.c_str(), lv.c_str());
      level_ = lv;
      rebuild = true;
      resize = extent_mode_ == "level";
    }
  }
  if (p.closed && map_)
  {
    std::set<std::string> ids = resolvePassages(*map_, p.closed_refs, false);
    if (ids != closed_ids_)
    {
      closed_ids_ = ids;
      rebuild = true;
    }
  }
  if (p.options)
  {
    render_options_ = p.render_options;
    rasterizer_.setOptions(render_options_);
    use_maximum_ = p.use_maximum;
    need_render_ = true;
  }
  if (p.enable && p.enabled_value)
    grow_bounds_ = true;  // re-enabled: write everything again
  if (rebuild && map_ && frame_ok_)
  {
    rebuildInput();
    if (resize && size_costmap_ && !layered_costmap_->isRolling())
      sizeMasterToExtent();
    need_render_ = true;
  }
}

void OsmagLayer::render()
{
  if (!(resolution_ > 0.0) || size_x_ == 0 || size_y_ == 0)
    return readiness_.rendered(false);  // the master has no size yet
  osmag::GridSpec spec;
  spec.origin_x = origin_x_;
  spec.origin_y = origin_y_;
  spec.resolution = resolution_;
  spec.width = static_cast<int>(size_x_);
  spec.height = static_cast<int>(size_y_);
  try
  {
    rasterizer_.render(input_, spec, &grid_);
  }
  catch (const std::exception& e)
  {
    ROS_ERROR_THROTTLE(5.0, "OsmagLayer %s: %s", name_.c_str(), e.what());
    return readiness_.rendered(false);
  }
  const unsigned char unknown = track_unknown_ ? costmap_2d::NO_INFORMATION : costmap_2d::FREE_SPACE;
  const std::size_t n = grid_.data.size();
  for (std::size_t k = 0; k < n; ++k)
  {
    const int8_t v = grid_.data[k];
    costmap_[k] = v == osmag::kCellLethal ? costmap_2d::LETHAL_OBSTACLE
                  : v == osmag::kCellFree ? costmap_2d::FREE_SPACE
                                          : unknown;
  }
  last_origin_x_ = origin_x_;
  last_origin_y_ = origin_y_;
  readiness_.rendered(true);
  ++render_count_;
}

void OsmagLayer::updateBounds(double, double, double, double* min_x, double* min_y, double* max_x, double* max_y)
{
  applyPending();
  if (!map_)
    return;
  if (!frame_ok_)
  {
    if (!resolveFrame(0.0))
      return;
    rebuildInput();
    if (size_costmap_ && !layered_costmap_->isRolling())
      sizeMasterToExtent();
    need_render_ = true;
  }
  if (layered_costmap_->isRolling())
  {
    // this layer's grid follows the master window; re-render when it moved
    costmap_2d::Costmap2D* master = layered_costmap_->getCostmap();
    if (master->getOriginX() != origin_x_ || master->getOriginY() != origin_y_)
      updateOrigin(master->getOriginX(), master->getOriginY());
    if (origin_x_ != last_origin_x_ || origin_y_ != last_origin_y_)
      need_render_ = true;
  }
  if (need_render_)
  {
    render();
    need_render_ = false;
    grow_bounds_ = true;
    current_ = readiness_.current();
  }
  useExtraBounds(min_x, min_y, max_x, max_y);
  if (!grow_bounds_ || !readiness_.hasGrid())
    return;
  *min_x = std::min(*min_x, origin_x_);
  *min_y = std::min(*min_y, origin_y_);
  *max_x = std::max(*max_x, origin_x_ + size_x_ * resolution_);
  *max_y = std::max(*max_y, origin_y_ + size_y_ * resolution_);
  grow_bounds_ = false;
}

void OsmagLayer::updateCosts(costmap_2d::Costmap2D& master_grid, int min_i, int min_j, int max_i, int max_j)
{
  if (!enabled_ || !readiness_.hasGrid())
    return;
  if (master_grid.getSizeInCellsX() != size_x_ || master_grid.getSizeInCellsY() != size_y_)
    return;  // matchSize() has not run yet
  if (use_maximum_)
    updateWithMax(master_grid, min_i, min_j, max_i, max_j);
  else
    updateWithTrueOverwrite(master_grid, min_i, min_j, max_i, max_j);
}

}  // namespace osmag_llm
