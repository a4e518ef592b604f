// osmag_llm::OsmagLayer: a costmap_2d layer that renders an osmAG map (walls lethal, passages carved, doors closable)
// into the costmap, in the costmap's global frame.  Built only when costmap_2d is found; exported in
// costmap_plugins.xml as osmag_llm/OsmagLayer.  Parameters, topics and the contract: docs/rendering.md.
//
// Contract (as costmap_2d::StaticLayer):
//   * updateBounds() grows the bounds only on the first run and after a change (level, doors, reload, options,
//     resize, enable, rolling-window move); otherwise it leaves them untouched and allocates nothing;
//   * updateCosts() writes the whole window it is given (LayeredCostmap resets the master over the union of every
//     layer's bounds each cycle), with updateWithTrueOverwrite (default) or updateWithMax (use_maximum);
//   * static-layer replacement (size_costmap: true, the default): sizes the master costmap to the osmAG extent;
//     overlay (size_costmap: false): renders into whatever size / origin the master has (e.g. set by a StaticLayer).
//   * Level: a fixed `level` parameter, or the latched topic `level_topic` (osmag/current_level of osmag_map_server).
//   * Doors: `closed_passages`, then the latched topic `closed_passages_topic` (osmag/closed_passages).
//   * Map: `osmag_file`; when empty, the file osmag_map_server announces on `closed_passages_topic` (and its reloads).
#ifndef OSMAG_LLM_OSMAG_LAYER_H
#define OSMAG_LLM_OSMAG_LAYER_H

#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <costmap_2d/costmap_layer.h>
#include <costmap_2d/layered_costmap.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <std_srvs/Trigger.h>

#include "osmag_llm/ClosedPassages.h"
#include "osmag_llm/map/model.h"
#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/layer_readiness.h"
#include "osmag_llm/render/transform2d.h"

namespace osmag_llm
{

class OsmagLayerConfig;

class OsmagLayer : public costmap_2d::CostmapLayer
{
public:
  OsmagLayer();
  ~OsmagLayer() override;

  void onInitialize() override;
  void activate() override;
  void deactivate() override;
  void reset() override;
  void matchSize() override;
  void updateBounds(double robot_x, double robot_y, double robot_yaw, double* min_x, double* min_y, double* max_x,
                    double* max_y) override;
  void updateCosts(costmap_2d::Costmap2D& master_grid, int min_i, int min_j, int max_i, int max_j) override;

  // ---- introspection (tests, diagnostics) ----
  std::string currentLevel() const;
  std::set<std::string> closedPassages() const;
  /// How many times the layer re-rendered its grid.
  std::size_t renderCount() const { return render_count_; }
  /// The osmag -> global-frame transform in use (valid once frameResolved()).
  const osmag::Transform2D& osmagToGlobal() const { return osmag_to_global_; }
  bool frameResolved() const { return frame_ok_; }

  /// Queues a level / door set / map file as the topics and services do (applied by the next updateBounds()).
  bool requestLevel(const std::string& level, std::string* message);
  void requestClosed(const std::vector<std::string>& ids_or_names);
  bool requestReload(const std::string& path, std::string* message);

private:
  struct Pending
  {
    bool level = false;
    std::string level_value;
    bool closed = false;
    std::vector<std::string> closed_refs;
    std::shared_ptr<const osmag::Map> map;
    std::string map_path;
    bool options = false;
    osmag::RenderOptions render_options;
    bool use_maximum = false;
    bool enable = false;
    bool enabled_value = true;
  };

  void readParams(const ros::NodeHandle& nh);
  bool resolveFrame(double timeout);
  /// Blocks onInitialize() until the map is loaded and the transform known (~wait_for_map), spinning as StaticLayer.
  void waitForMap();
  void applyPending();
  void rebuildInput();
  void sizeMasterToExtent();
  void render();
  void onLevel(const std_msgs::String::ConstPtr& msg);
  void onClosed(const osmag_llm::ClosedPassages::ConstPtr& msg);
  bool onReload(std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res);
  void onReconfigure(OsmagLayerConfig& config, uint32_t level);

  // parameters
  std::string osmag_file_;
  std::string fixed_level_;
  std::string level_topic_;
  std::string closed_topic_;
  std::string osmag_frame_;
  std::string extent_mode_ = "level";
  bool wait_for_map_ = false;
  double wait_timeout_ = 0.0;
  bool size_costmap_ = true;
  bool use_maximum_ = false;
  bool closed_from_tags_ = false;
  bool have_map_to_osmag_ = false;
  osmag::Transform2D map_to_osmag_;
  double transform_timeout_ = 5.0;
  double resolution_param_ = 0.0;  // 0: the master's
  double padding_ = 0.5;
  osmag::RenderOptions render_options_;
  std::vector<std::string> closed_param_;

  bool following_ = false;         // no osmag_file: the file announced on closed_passages_topic

  // state of the costmap thread
  std::shared_ptr<const osmag::Map> map_;
  std::string wanted_level_;              // the last level asked for (kept while no map is loaded)
  std::vector<std::string> wanted_closed_;
  std::string level_;
  std::set<std::string> closed_ids_;
  osmag::RenderInput input_;       // the level in the global frame
  osmag::Extent extent_;           // of what sizes the master (global frame)
  osmag::Rasterizer rasterizer_;
  osmag::Grid grid_;
  osmag::Transform2D osmag_to_global_;
  bool frame_ok_ = false;
  bool need_render_ = true;
  bool grow_bounds_ = false;
  osmag::LayerReadiness readiness_;  // what current_ (isCurrent()) reports: the grid is in (layer_readiness.h)
  bool track_unknown_ = true;
  double last_origin_x_ = 0.0, last_origin_y_ = 0.0;
  std::size_t render_count_ = 0;
  ros::Time last_frame_warning_;

  // written by callbacks, read by the costmap thread
  mutable std::mutex pending_mutex_;
  Pending pending_;
  bool has_pending_ = false;
  std::string announced_file_;     // the last osmag_file of osmag/closed_passages (following mode)

  ros::Subscriber level_sub_, closed_sub_;
  ros::ServiceServer reload_srv_;
  std::shared_ptr<void> dsrv_;  // dynamic_reconfigure::Server<OsmagLayerConfig> when built with dynamic_reconfigure
};

}  // namespace osmag_llm

#endif  // OSMAG_LLM_OSMAG_LAYER_H
