// Umbrella header of the osmAG map model library (target osmag_map).  See docs/cpp_map_model.md.
//
//   #include <osmag_llm/osmag_map.h>
//   osmag::Map m = osmag::loadMap("maps/demo_building.osm");   // throws osmag::MapError
//   for (int i : m.areasOnLevel("1")) std::cout << m.areas()[i].sid << " " << m.areas()[i].name << "\n";
#ifndef OSMAG_LLM_OSMAG_MAP_H
#define OSMAG_LLM_OSMAG_MAP_H

#include "osmag_llm/map/canonical.h"
#include "osmag_llm/map/errors.h"
#include "osmag_llm/map/geo.h"
#include "osmag_llm/map/geometry.h"
#include "osmag_llm/map/levels.h"
#include "osmag_llm/map/loader.h"
#include "osmag_llm/map/model.h"
#include "osmag_llm/map/passage_graph.h"
#include "osmag_llm/map/stable_id.h"

#endif  // OSMAG_LLM_OSMAG_MAP_H
