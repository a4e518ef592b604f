// Loading an osmAG / semantic-osmAG OSM XML file into an osmag::Map (C++ port of src/osmag_llm/map/loader.py,
// resolve.py and xml_io.py; docs/cpp_map_model.md lists the conventions).
#ifndef OSMAG_LLM_MAP_LOADER_H
#define OSMAG_LLM_MAP_LOADER_H

#include <cstddef>
#include <string>

#include "osmag_llm/map/model.h"

namespace osmag
{

constexpr std::size_t kDefaultMaxBytes = 200u * 1024u * 1024u;

struct LoadOptions
{
  std::size_t max_bytes = kDefaultMaxBytes;  ///< larger files are refused before reading
};

/// Load a file.  Throws osmag::MapError for unusable input; untidy input loads with Map::warnings().
Map loadMap(const std::string& path, const LoadOptions& options = LoadOptions());
/// Load from memory; `path` is used in messages only.
Map loadMapFromString(const std::string& data, const std::string& path = "<bytes>");

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_LOADER_H
