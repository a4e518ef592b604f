// osmag_map_server: renders one level of an osmAG map into a nav_msgs/OccupancyGrid and owns the current level and
// the door states.  Works without move_base.  Topics, services and parameters: docs/rendering.md.
#include <chrono>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/GetMap.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include "osmag_llm/ClosedPassages.h"
#include "osmag_llm/SetLevel.h"
#include "osmag_llm/SetPassageState.h"
#include "osmag_llm/map/errors.h"
#include "osmag_llm/map/levels.h"
#include "osmag_llm/map/loader.h"
#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/render_map.h"
#include "osmag_llm/ros/grid_msg.h"
#include "osmag_llm/ros/map_helpers.h"
#include "osmag_llm/ros/map_markers.h"
#include "osmag_llm/ros/render_params.h"

namespace
{

class OsmagMapServer
{
public:
  OsmagMapServer() : pnh_("~")
  {
    pnh_.param("osmag_file", osmag_file_, std::string());
    pnh_.param("resolution", resolution_, 0.05);
    pnh_.param("frame_id", frame_id_, std::string("osmag"));
    pnh_.param("map_frame", map_frame_, std::string("map"));
    pnh_.param("extent", extent_mode_, std::string("map"));
    pnh_.param("padding", padding_, 0.5);
    pnh_.param("closed_from_tags", closed_from_tags_, false);
    pnh_.param("publish_markers", publish_markers_, true);
    pnh_.param("marker_labels", marker_options_.labels, true);
    pnh_.param("marker_text_size", marker_options_.text_size, marker_options_.text_size);
    marker_options_.frame_id = frame_id_;
    if (!(resolution_ > 0.0))
      throw std::runtime_error(pnh_.resolveName("resolution") + " must be > 0");
    if (extent_mode_ != "map" && extent_mode_ != "level")
      throw std::runtime_error(pnh_.resolveName("extent") + " must be map or level");
    rasterizer_.setOptions(osmag::ros_params::readRenderOptions(pnh_));
    const std::string want_level = osmag::ros_params::readLevel(pnh_, "level");
    const std::vector<std::string> closed_refs = osmag::ros_params::readStringList(pnh_, "closed_passages");
    if (osmag_file_.empty())
      throw std::runtime_error(pnh_.resolveName("osmag_file") + " is not set");

    std::string error;
    std::shared_ptr<osmag::Map> m = osmag::ros_helpers::loadMapFile(osmag_file_, &error);
    if (!m)
      throw std::runtime_error(error);
    map_ = m;
    level_ = want_level.empty() ? firstLevel(*map_) : matchLevel(*map_, want_level);
    if (level_.empty())
      throw std::runtime_error("level '" + want_level + "' is not in " + osmag_file_ + " (levels: " +
                               osmag::joinLevels(map_->levels()) + ")");
    for (const std::string& u : osmag::unknownPassages(*map_, closed_refs))
      ROS_WARN("osmag_map_server: ~closed_passages: '%s' names no passage of %s", u.c_str(), osmag_file_.c_str());
    for (const osmag::Passage& p : map_->passages())
      for (const std::string& ref : closed_refs)
        if (ref == p.id || ref == p.name)
          closed_.insert(p.id);
    addTaggedClosed();

    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("osmag/map", 1, true);
    meta_pub_ = nh_.advertise<nav_msgs::MapMetaData>("osmag/map_metadata", 1, true);
    level_pub_ = nh_.advertise<std_msgs::String>("osmag/current_level", 1, true);
    closed_pub_ = nh_.advertise<osmag_llm::ClosedPassages>("osmag/closed_passages", 1, true);
    if (publish_markers_)
      markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("osmag/markers", 1, true);

    if (!renderAndPublish(&error))
      throw std::runtime_error(error);
    publishStaticTf();

    static_map_srv_ = nh_.advertiseService("osmag/static_map", &OsmagMapServer::onStaticMap, this);
    set_level_srv_ = nh_.advertiseService("osmag/set_level", &OsmagMapServer::onSetLevel, this);
    passage_srv_ = nh_.advertiseService("osmag/set_passage_state", &OsmagMapServer::onSetPassage, this);
    reload_srv_ = nh_.advertiseService("osmag/reload", &OsmagMapServer::onReload, this);
  }

private:
  static std::string firstLevel(const osmag::Map& m)
  {
    const std::vector<std::string> lv = m.levels();
    return lv.empty() ? std::string(osmag::kDefaultLevel) : lv.front();
  }

  /// The map's own spelling of `level` ("1.0" -> "1"), "" when the map has no such level (shared helper).
  static std::string matchLevel(const osmag::Map& m, const std::string& level)
  {
    return osmag::ros_helpers::matchLevel(m, level);
  }

  void addTaggedClosed()
  {
    if (!closed_from_tags_)
      return;
    for (const osmag::Passage& p : map_->passages())
    {
      auto it = p.tags.find("osmAG:passage_status");
      if (it != p.tags.end() && it->second == "closed")
        closed_.insert(p.id);
    }
  }

  /// Renders the current level with the current doors and publishes grid, metadata, level, doors and markers.
  bool renderAndPublish(std::string* error)
  {
    const auto t0 = std::chrono::steady_clock::now();
    osmag::MapRenderOptions mo;
    mo.closed_passages.assign(closed_.begin(), closed_.end());
    osmag::RenderInput in = osmag::fromMap(*map_, level_, mo);
    try
    {
      const osmag::Extent e = extent_mode_ == "map" ? osmag::mapExtent(*map_) : in.extent();
      rasterizer_.render(in, osmag::GridSpec::fit(e, resolution_, padding_), &grid_);
    }
    catch (const std::exception& ex)
    {
      *error = osmag_file_ + " level " + level_ + ": " + ex.what();
      return false;
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const ros::Time now = ros::Time::now();
    osmag::ros_helpers::setGridHeader(&grid_msg_, frame_id_, now, grid_.spec.resolution, grid_.spec.width,
                                      grid_.spec.height, grid_.spec.origin_x, grid_.spec.origin_y);
    grid_msg_.data.assign(grid_.data.begin(), grid_.data.end());
    map_pub_.publish(grid_msg_);
    meta_pub_.publish(grid_msg_.info);
    std_msgs::String lv;
    lv.data = level_;
    level_pub_.publish(lv);
    publishClosed(now);
    if (publish_markers_)
      markers_pub_.publish(osmag::levelMarkers(*map_, level_, closed_, marker_options_, now));
    const osmag::GridStats st = osmag::countCells(grid_);
    ROS_INFO("osmag_map_server: %s level %s: %d x %d cells at %.3f m, origin (%.2f, %.2f), %zu occupied, %zu free, "
             "%zu closed passages; rendered in %.1f ms",
             osmag_file_.c_str(), level_.c_str(), grid_.spec.width, grid_.spec.height, grid_.spec.resolution,
             grid_.spec.origin_x, grid_.spec.origin_y, st.lethal, st.free, closed_.size(), ms);
    return true;
  }

  void publishClosed(const ros::Time& now)
  {
    osmag_llm::ClosedPassages c;
    c.header.stamp = now;
    c.header.frame_id = frame_id_;
    c.osmag_file = osmag_file_;
    c.ids.assign(closed_.begin(), closed_.end());
    closed_pub_.publish(c);
  }

  void publishStaticTf()
  {
    osmag::Transform2D map_to_osmag;
    bool have = false;
    try
    {
      have = osmag::ros_params::readMapToOsmag(pnh_, "map_to_osmag", &map_to_osmag);
    }
    catch (const std::exception& e)
    {
      throw std::runtime_error(e.what());
    }
    bool publish_tf = true;
    pnh_.param("publish_tf", publish_tf, true);
    if (!have || !publish_tf)
      return;
    if (std::fabs(map_to_osmag.scale - 1.0) > 1e-9)
      ROS_WARN("osmag_map_server: map_to_osmag/scale %.6f cannot be expressed in tf: the static transform %s -> %s "
               "carries the rotation and translation only (the OsmagLayer applies the scale itself)",
               map_to_osmag.scale, map_frame_.c_str(), frame_id_.c_str());
    // pose of the osmag frame in map: p_map = osmag_to_map(p_osmag)
    const osmag::Transform2D o2m = map_to_osmag.inverse();
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = map_frame_;
    t.child_frame_id = frame_id_;
    t.transform.translation.x = o2m.x;
    t.transform.translation.y = o2m.y;
    t.transform.translation.z = 0.0;
    t.transform.rotation.z = std::sin(0.5 * o2m.yaw);
    t.transform.rotation.w = std::cos(0.5 * o2m.yaw);
    tf_broadcaster_.sendTransform(t);
    ROS_INFO("osmag_map_server: static tf %s -> %s: x %.3f y %.3f yaw %.5f (from map_to_osmag x %.3f y %.3f yaw %.5f)",
             map_frame_.c_str(), frame_id_.c_str(), o2m.x, o2m.y, o2m.yaw, map_to_osmag.x, map_to_osmag.y,
             map_to_osmag.yaw);
  }

  bool onStaticMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res)
  {
    res.map = grid_msg_;
    return true;
  }

  bool onSetLevel(osmag_llm::SetLevel::Request& req, osmag_llm::SetLevel::Response& res)
  {
    res.levels = map_->levels();
    const std::string lv = matchLevel(*map_, req.level);
    if (lv.empty())
    {
      res.success = false;
      res.message = "level '" + req.level + "' is not in " + osmag_file_ + " (levels: " +
                    osmag::joinLevels(res.levels) + "); still on level " + level_;
      return true;
    }
    if (lv == level_)
    {
      res.success = true;
      res.message = "already on level " + level_ + " (latched topics unchanged)";
      return true;
    }
    const std::string previous = level_;
    level_ = lv;
    std::string error;
    if (!renderAndPublish(&error))
    {
      level_ = previous;
      std::string ignored;
      renderAndPublish(&ignored);
      res.success = false;
      res.message = error + "; still on level " + level_;
      return true;
    }
    res.success = true;
    res.message = "level " + level_ + " published (" + std::to_string(grid_.spec.width) + " x " +
                  std::to_string(grid_.spec.height) + " cells)";
    return true;
  }

  bool onSetPassage(osmag_llm::SetPassageState::Request& req, osmag_llm::SetPassageState::Response& res)
  {
    std::vector<std::string> ids;
    for (const osmag::Passage& p : map_->passages())
      if (!req.passage.empty() && (req.passage == p.id || req.passage == p.name))
        ids.push_back(p.id);
    if (ids.empty())
    {
      res.success = false;
      res.message = "no passage with id or name '" + req.passage + "' in " + osmag_file_;
      res.closed_passages.assign(closed_.begin(), closed_.end());
      return true;
    }
    const std::set<std::string> before = closed_;
    for (const std::string& id : ids)
    {
      if (req.closed)
        closed_.insert(id);
      else
        closed_.erase(id);
    }
    if (closed_ == before)
    {
      res.success = true;
      res.message = std::string("already ") + (req.closed ? "closed" : "open") + " (" + osmag::joinLevels(ids) + ")";
      res.closed_passages.assign(closed_.begin(), closed_.end());
      return true;
    }
    std::string error;
    if (!renderAndPublish(&error))
    {
      closed_ = before;
      std::string ignored;
      renderAndPublish(&ignored);
      res.success = false;
      res.message = error;
    }
    else
    {
      res.success = true;
      res.message = std::string(req.closed ? "closed " : "opened ") + std::to_string(ids.size()) + " passage" +
                    (ids.size() == 1 ? "" : "s") + " (" + osmag::joinLevels(ids) + ")";
    }
    res.closed_passages.assign(closed_.begin(), closed_.end());
    return true;
  }

  bool onReload(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res)
  {
    std::string path = osmag_file_;
    pnh_.getParam("osmag_file", path);  // the parameter may have been changed to another file
    std::string error;
    std::shared_ptr<osmag::Map> m = osmag::ros_helpers::loadMapFile(path, &error);
    if (!m)
    {
      res.success = false;
      res.message = error + " (kept " + osmag_file_ + ", level " + level_ + ")";
      ROS_ERROR("osmag_map_server: reload failed: %s", res.message.c_str());
      return true;
    }
    const std::shared_ptr<const osmag::Map> old_map = map_;
    const std::string old_file = osmag_file_, old_level = level_;
    const std::set<std::string> old_closed = closed_;
    map_ = m;
    osmag_file_ = path;
    std::string note;
    level_ = matchLevel(*map_, old_level);
    if (level_.empty())
    {
      level_ = firstLevel(*map_);
      note = "; level " + old_level + " is not in the new map, now on level " + level_;
    }
    std::set<std::string> kept;
    for (const std::string& id : closed_)
      if (map_->passage(id))
        kept.insert(id);
    closed_ = kept;
    addTaggedClosed();
    if (!renderAndPublish(&error))
    {
      map_ = old_map;
      osmag_file_ = old_file;
      level_ = old_level;
      closed_ = old_closed;
      std::string ignored;
      renderAndPublish(&ignored);
      res.success = false;
      res.message = error + " (kept " + osmag_file_ + ")";
      return true;
    }
    res.success = true;
    res.message = "reloaded " + osmag_file_ + " (" + std::to_string(map_->areas().size()) + " areas, " +
                  std::to_string(map_->passages().size()) + " passages)" + note;
    ROS_INFO("osmag_map_server: %s", res.message.c_str());
    return true;
  }

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  std::string osmag_file_, level_, frame_id_, map_frame_, extent_mode_;
  double resolution_ = 0.05, padding_ = 0.5;
  bool closed_from_tags_ = false, publish_markers_ = true;
  osmag::MarkerOptions marker_options_;
  std::shared_ptr<const osmag::Map> map_;
  std::set<std::string> closed_;
  osmag::Rasterizer rasterizer_;
  osmag::Grid grid_;
  nav_msgs::OccupancyGrid grid_msg_;
  ros::Publisher map_pub_, meta_pub_, level_pub_, closed_pub_, markers_pub_;
  ros::ServiceServer static_map_srv_, set_level_srv_, passage_srv_, reload_srv_;
  tf2_ros::StaticTransformBroadcaster tf_broadcaster_;
};

}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "osmag_map_server");
  std::unique_ptr<OsmagMapServer> server;
  try
  {
    server.reset(new OsmagMapServer());
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("osmag_map_server: %s", e.what());
    return 1;
  }
  ros::spin();
  return 0;
}
