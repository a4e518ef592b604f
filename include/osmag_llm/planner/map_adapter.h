// Adapters from the project's map model and rasterizer to the planner types:
//   routeGraphFromMap (needs osmag_map): RouteGraph with the same area indices as Map::areas();
//   toNavGrid / renderLevel (need the osmag_rasterizer target, see haveRasterizer()): the rasterizer's grid as a
//   NavGrid (same cell convention: corner origin, row 0 at min y, values -1 / 0 / 100).
#ifndef OSMAG_LLM_PLANNER_MAP_ADAPTER_H
#define OSMAG_LLM_PLANNER_MAP_ADAPTER_H

#include <string>

#include "osmag_llm/planner/nav_grid.h"
#include "osmag_llm/planner/route_graph.h"

namespace osmag
{
class Map;
struct Grid;
struct RenderOptions;
struct MapRenderOptions;

namespace nav
{

/// Areas (index i = Map::areas()[i]), doors (the passages whose both ends resolved to two different areas) and the
/// semantic nodes (room = the node's room index).
RouteGraph routeGraphFromMap(const osmag::Map& map);

/// False when the library was built without the rasterizer: then toNavGrid / renderLevel throw std::runtime_error.
bool haveRasterizer();

/// The rasterizer's grid as a NavGrid in `frame_id`.
NavGrid toNavGrid(const osmag::Grid& grid, const std::string& frame_id = "osmag");

/// Renders `level` of `map` at `resolution` over the whole map's extent grown by `padding` (so every level's grid
/// is the same, cell for cell, as the map server's): osmag::fromMap + GridSpec::fit(mapExtent) + Rasterizer.
NavGrid renderLevel(const osmag::Map& map, const std::string& level, double resolution, double padding,
                    const osmag::RenderOptions& render_options, const osmag::MapRenderOptions& map_options);
/// The same with the rasterizer's defaults (walls 0.10 m, outside unknown, furniture lethal, doors open).
NavGrid renderLevel(const osmag::Map& map, const std::string& level, double resolution = 0.05, double padding = 0.5);

}  // namespace nav
}  // namespace osmag

#endif  // OSMAG_LLM_PLANNER_MAP_ADAPTER_H
