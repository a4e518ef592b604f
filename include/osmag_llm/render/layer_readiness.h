// When the OsmagLayer costmap plugin reports itself current (costmap_2d's Layer::isCurrent(), which move_base and
// Costmap2DROS::isCurrent() wait on): only once the last render wrote the level into the layer's grid — never while
// the map is not loaded, the transform into the costmap frame is unknown or the master costmap has no size yet, and
// not after a render that failed (whatever an earlier render left in the grid).  ROS-free and header-only, so the
// rule has a plain gtest (test/cpp/test_layer_readiness.cpp); src/plugins/osmag_layer.cpp drives it.
#ifndef OSMAG_LLM_RENDER_LAYER_READINESS_H
#define OSMAG_LLM_RENDER_LAYER_READINESS_H

namespace osmag
{

class LayerReadiness
{
public:
  /// (Re)initialised (onInitialize(), activate()): not current until the next render; a grid rendered before stays
  /// in the layer (hasGrid()) and is written until then.  Returns current() (false).
  bool restart()
  {
    current_ = false;
    return current_;
  }

  /// A render ran. `wrote`: the level is in the layer's grid (false: the master had no size yet, or the rasterizer
  /// failed).
  void rendered(bool wrote)
  {
    current_ = wrote;
    has_grid_ = has_grid_ || wrote;
  }

  /// What the layer reports as costmap_2d's current_.
  bool current() const { return current_; }

  /// A render succeeded once: updateBounds() / updateCosts() have something to write.
  bool hasGrid() const { return has_grid_; }

  /// What the layer still waits for, for its logs ("" when current).
  const char* waitingFor(bool map_loaded, bool frame_resolved) const
  {
    if (!map_loaded)
      return "the map";
    if (!frame_resolved)
      return "the transform to the osmag frame";
    return current_ ? "" : "a render of the level into the costmap";
  }

private:
  bool current_ = false;
  bool has_grid_ = false;
};

}  // namespace osmag

#endif  // OSMAG_LLM_RENDER_LAYER_READINESS_H
