// The thin adapter osmag::Map -> osmag::RenderInput (library osmag_render; needs osmag_map).
#ifndef OSMAG_LLM_RENDER_RENDER_MAP_H
#define OSMAG_LLM_RENDER_RENDER_MAP_H

#include <string>
#include <vector>

#include "osmag_llm/map/model.h"
#include "osmag_llm/rasterizer.h"

namespace osmag
{

struct MapRenderOptions
{
  /// Passages (id or name; a name closes every passage of that name) rendered closed.
  std::vector<std::string> closed_passages;
  /// Also close the passages tagged osmAG:passage_status=closed (cad_small.osm has them).  Off by default: the
  /// tag describes a door's usual state, and navigation assumes doors open unless told otherwise.
  bool closed_from_tags = false;
};

/// The areas, passages and furniture of `level` (Area/Passage::onLevel).  Furniture is on the levels of the area its
/// osmAG:parent names (id, stable id or name, same level first), else of the smallest area containing its first
/// point; furniture with neither is left out.  An unknown level gives an input without elements.
RenderInput fromMap(const Map& map, const std::string& level, const MapRenderOptions& options = MapRenderOptions());

/// The box of every area polygon of every level: the default grid extent, so every level of a map gets the same
/// grid (GridSpec::fit(mapExtent(m), r, padding)).
Extent mapExtent(const Map& map);

/// The refs (passage ids or names) that name no passage of the map, on any level.
std::vector<std::string> unknownPassages(const Map& map, const std::vector<std::string>& refs);

/// Splits "a, b;c d" at commas and semicolons, trimmed: {"a", "b", "c d"}.
std::vector<std::string> splitList(const std::string& text);

}  // namespace osmag

#endif  // OSMAG_LLM_RENDER_RENDER_MAP_H
