// Observations beside a map (the lifelong map; docs/executive.md "Observations"): the C++ side of
// src/osmag_llm/map/observations.py.  The observations file is an OSM XML overlay of <node> elements: a node whose
// id is a node of the map replaces it (a miss, or a moved node: its tags, semantic_osmAG:id pinned, the
// observation keys); a node with an id the map does not have is added after the map's last node.  The merged
// document is then loaded like a map, so both models give the same nodes, rooms and stable ids.
#ifndef OSMAG_LLM_MAP_OBSERVATIONS_H
#define OSMAG_LLM_MAP_OBSERVATIONS_H

#include <string>
#include <vector>

#include "osmag_llm/map/loader.h"
#include "osmag_llm/map/model.h"

namespace osmag
{

/// The map merged with the observations file (`obs_path` "" or absent: the map alone).  Throws MapError naming
/// the file for unusable input (an observations file may hold only <node id=...> elements).  Errors, warnings and
/// element lines name each element's own file and line: an observation node's bad latitude is
/// "obs.osm:4: node -12: lat 'abc' is not a number"; a warning about it names "obs.osm:7" in its element.
Map loadMapWithObservations(const std::string& map_path, const std::string& obs_path,
                            const LoadOptions& options = LoadOptions());

/// Where a line of the merged text came from: an element of the observations file (`second`) or of the map, and
/// its line there (0: none, e.g. the XML declaration).
struct MergedLine
{
  bool second = false;
  int line = 0;
};

/// The merged OSM XML text (map + overlay); `map_path` / `obs_path` name the inputs in messages; `lines` (when
/// given) gets the origin of each line of the text, in order.
std::string mergeObservationsXml(const std::string& map_xml, const std::string& obs_xml,
                                 const std::string& map_path = "<map>", const std::string& obs_path = "<observations>",
                                 std::vector<MergedLine>* lines = nullptr);

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_OBSERVATIONS_H
