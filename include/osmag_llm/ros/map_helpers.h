// Map helpers shared by the ROS-side parts (OsmagLayer, osmag_map_server, osmag_navigator, OsmagGlobalPlanner):
// load a map with one clear error, the map's own spelling of a level, closed passages by id / name / tag.
// Header-only, ROS-free.
#ifndef OSMAG_LLM_ROS_MAP_HELPERS_H
#define OSMAG_LLM_ROS_MAP_HELPERS_H

#include <cstdlib>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "osmag_llm/map/errors.h"
#include "osmag_llm/map/levels.h"
#include "osmag_llm/map/loader.h"
#include "osmag_llm/map/model.h"

namespace osmag
{
namespace ros_helpers
{

/// The map of `path`, or nullptr with `*error` = one line naming the file and what is wrong.
inline std::shared_ptr<osmag::Map> loadMapFile(const std::string& path, std::string* error)
{
  try
  {
    return std::make_shared<osmag::Map>(osmag::loadMap(path));
  }
  catch (const osmag::MapError& e)
  {
    *error = e.what();
  }
  catch (const std::exception& e)
  {
    *error = path + ": " + e.what();
  }
  return nullptr;
}

/// An observations path as every node takes it (Python: osmag_llm.map.observations.resolve_path): "" stays "",
/// `~/` is $HOME, a relative path is under $ROS_HOME (default ~/.ros), so nothing is written beside the maps.
inline std::string resolveObservationsPath(const std::string& path)
{
  if (path.empty())
    return path;
  const char* home_env = std::getenv("HOME");
  const std::string home = home_env ? home_env : "";
  if (path == "~" || path.compare(0, 2, "~/") == 0)
    return home + path.substr(1);
  if (path[0] == '/')
    return path;
  const char* ros_home = std::getenv("ROS_HOME");
  return (ros_home && *ros_home ? std::string(ros_home) : home + "/.ros") + "/" + path;
}

/// The map's own spelling of `level` ("1.0" -> "1"), "" when the map has no such level.
inline std::string matchLevel(const osmag::Map& m, const std::string& level)
{
  for (const std::string& l : m.levels())
    if (l == level)
      return l;
  for (const std::string& l : m.levels())
    if (osmag::sameLevel(l, level))
      return l;
  return "";
}

/// Ids of the passages named (id or name) in `refs`, plus those tagged osmAG:passage_status=closed when from_tags.
inline std::set<std::string> resolvePassages(const osmag::Map& m, const std::vector<std::string>& refs,
                                             bool from_tags)
{
  std::set<std::string> ids;
  for (const osmag::Passage& p : m.passages())
  {
    for (const std::string& r : refs)
      if (!r.empty() && (r == p.id || r == p.name))
        ids.insert(p.id);
    if (from_tags)
    {
      auto it = p.tags.find("osmAG:passage_status");
      if (it != p.tags.end() && it->second == "closed")
        ids.insert(p.id);
    }
  }
  return ids;
}

}  // namespace ros_helpers
}  // namespace osmag

#endif  // OSMAG_LLM_ROS_MAP_HELPERS_H
