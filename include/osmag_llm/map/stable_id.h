// Stable short ids for semantic nodes and areas: they survive JOSM re-saves and uploads (which renumber elements).
// C++ port of src/osmag_llm/map/stable_id.py (the same scheme, bit for bit):
//   prefix + hex, prefix 'o' (object node), 'v' (viewpoint node) or 'r' (area); hex = the leading hex digits of
//   FNV-1a-64 over the UTF-8 key
//     object/viewpoint:  "<kind>|<label>|<level as written, stripped>|<lat %.7f>,<lon %.7f>"
//     area:              "area|<name>|<level raw>|<mean lat %.7f>,<mean lon %.7f> of its distinct ring nodes"
//   Six digits; distinct keys sharing their leading digits all get more digits until they differ; elements with
//   the very same key share the base id and get "-2", "-3", ... in element id order.  An explicit
//   `semantic_osmAG:id` tag overrides the derived id (done by the loader).
#ifndef OSMAG_LLM_MAP_STABLE_ID_H
#define OSMAG_LLM_MAP_STABLE_ID_H

#include <cstdint>
#include <string>
#include <vector>

namespace osmag
{

uint64_t fnv1a64(const std::string& utf8);
std::string nodeKey(const std::string& kind, const std::string& label, const std::string& level_raw, double lat,
                    double lon);
std::string areaKey(const std::string& name, const std::string& level_raw, double mean_lat, double mean_lon);

struct StableIdRequest
{
  std::string element_id;  ///< OSM element id (for the order of identical keys)
  std::string key;
  std::string prefix;
};

/// Stable ids for the requests, in the same order.
std::vector<std::string> assignStableIds(const std::vector<StableIdRequest>& requests);
/// The same with another 64-bit hash (tests: full-hash collisions, which FNV-1a makes constructible, are told apart
/// by "~2", "~3", ... in key order once 16 digits do not separate them).
std::vector<std::string> assignStableIds(const std::vector<StableIdRequest>& requests,
                                         uint64_t (*hash)(const std::string&));

/// Python's _id_order: numeric ids by |value|, then the others by text.
bool elementIdLess(const std::string& a, const std::string& b);

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_STABLE_ID_H
