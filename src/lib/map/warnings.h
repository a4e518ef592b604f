// Geometry and connectivity warnings of a loaded map (C++ port of src/osmag_llm/map/checks.py: same rules, order
// and messages).
#ifndef OSMAG_LLM_SRC_LIB_MAP_WARNINGS_H
#define OSMAG_LLM_SRC_LIB_MAP_WARNINGS_H

#include <vector>

#include "osmag_llm/map/model.h"

namespace osmag
{
namespace detail
{

/// True when two non-adjacent edges of the ring cross (by more than 1 um either side).
bool selfIntersects(const Polygon& poly);

/// zero_area, self_intersecting (every area, file order), then room_disconnected (rooms, each of their levels).
std::vector<MapWarning> geometryWarnings(const std::vector<Area>& areas, const std::vector<Passage>& passages);

}  // namespace detail
}  // namespace osmag

#endif  // OSMAG_LLM_SRC_LIB_MAP_WARNINGS_H
