// Canonical JSON of the map model: byte-for-byte the output of the Python `osmag dump FILE`
// (src/osmag_llm/map/canonical.py + json.dumps(indent=1, sort_keys=True)); what the C++/Python agreement test
// compares.  Coordinates in metres rounded to 4 decimals; lists sorted.
#ifndef OSMAG_LLM_MAP_CANONICAL_H
#define OSMAG_LLM_MAP_CANONICAL_H

#include <string>

#include "osmag_llm/map/model.h"

namespace osmag
{

/// The canonical dump, with a trailing newline (as Python's print()).
std::string canonicalJson(const Map& map);
/// The warnings as a JSON list of {"code", "element", "line", "message"} objects, in load order (line null when
/// unknown), one per line.
std::string warningsJson(const Map& map);

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_CANONICAL_H
