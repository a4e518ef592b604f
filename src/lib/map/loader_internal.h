// Private to src/lib/map (not installed): what loader.cpp, resolve.cpp and semantic_nodes.cpp share, the C++ port
// of src/osmag_llm/map/loader.py + resolve.py: the osmAG tag keys (semantic_keys.py), the tag helpers and the
// MapBuilder (its members are defined in loader.cpp: build_map and loader.py; resolve.cpp: resolve.py;
// semantic_nodes.cpp: loader.py's _semantic_nodes).
#ifndef OSMAG_LLM_MAP_LOADER_INTERNAL_H
#define OSMAG_LLM_MAP_LOADER_INTERNAL_H

#include <cstddef>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "osmag_llm/map/loader.h"
#include "xml_io.h"

namespace osmag
{
namespace detail
{

// semantic_keys.py
const char* const kType = "osmAG:type";
const char* const kAreaType = "osmAG:areaType";
const char* const kAreaUsage = "osmAG:area_usage";
const char* const kParent = "osmAG:parent";
const char* const kFrom = "osmAG:from";
const char* const kTo = "osmAG:to";
const char* const kPassageType = "osmAG:passage_type";
const char* const kLevel = "level";
const char* const kHeight = "height";
const char* const kName = "name";
const char* const kRootName = "root";
const char* const kFurniturePrefix = "osmAG:furniture_";
const char* const kObjectName = "semantic_osmAG:object_name";
const char* const kObservedObject = "semantic_osmAG:observed_object";
const char* const kDescription = "semantic_osmAG:description";
const char* const kYaw = "semantic_osmAG:yaw";
const char* const kZ = "semantic_osmAG:z";
const char* const kStableId = "semantic_osmAG:id";

inline std::string tagOr(const Tags& tags, const char* key, const std::string& dflt = std::string())
{
  auto it = tags.find(key);
  return it == tags.end() ? dflt : it->second;
}

inline bool hasTag(const Tags& tags, const char* key)
{
  return tags.find(key) != tags.end();
}

/// The <tag k= v=> children of an element (a later k wins, as in a Python dict).
inline Tags tagsOf(const XmlDoc& doc, const XmlElem& el)
{
  Tags out;
  for (const XmlElem& t : doc.children(el))
  {
    if (!t.name.is("tag"))
      continue;
    const StrRef* k = doc.get(t, "k");
    if (!k)
      continue;
    const StrRef* v = doc.get(t, "v");
    auto r = out.emplace(k->str(), std::string());
    if (v)
      r.first->second.assign(v->data, v->size);
    else
      r.first->second.clear();
  }
  return out;
}

struct ResolvedRef
{
  int area = -1;
  RefHow how = RefHow::None;
};

class MapBuilder
{
public:
  MapBuilder(const std::string& path) : path_(path) { m_.path_ = path; }

  Map build(const XmlDoc& doc);

private:
  void warn(const char* code, const std::string& msg, const std::string& element, int line)
  {
    m_.warnings_.push_back(MapWarning{ code, msg, element, line });
  }
  [[noreturn]] void fail(const std::string& msg, int line, const std::string& element)
  {
    throw MapError(msg, path_, line, element);
  }

  double coord(const XmlDoc& doc, const XmlElem& el, const char* attr, double lo, double hi);
  bool floatTag(const Tags& tags, const char* key, const std::string& element, int line, double* out);
  // idx: the way's nodes as indices into m_.nodes_
  void addArea(const std::string& wid, const std::string& name, const std::string& elabel, const std::vector<int>& idx,
               Tags tags, int line);
  void addPassage(const std::string& wid, const std::string& name, const std::string& elabel,
                  const std::vector<int>& idx, Tags tags, int line);

  // resolve.py
  ResolvedRef resolveRef(const std::string& value, const std::vector<std::string>& levels, int exclude) const;
  std::string describeFailure(const std::string& value) const;
  void resolveParents();
  void breakCycles();
  int inferParent(size_t child) const;
  std::vector<int> wallCandidates(const Passage& p) const;
  std::vector<int> sideAreas(const Passage& p) const;
  /// The smallest area containing p on the first of `levels` that has one (any level when `levels` is empty);
  /// a level as the areas spell it ("1.0" -> "1": levels.py level_speller).
  int areaOnLevels(const Point& p, const std::vector<std::string>& levels) const;
  /// Takes the areas' levels as they are now (resolvePassages and semanticNodes start with it, as Python's do).
  void resetSpeller();
  std::string spell(const std::string& level) const;
  void resolvePassages();
  // loader.py
  void inheritAreaLevels();
  void passageLevels();
  void duplicateNames();
  void areaIds();
  std::unordered_map<std::string, std::string> explicitIds(
      const std::vector<std::tuple<std::string, const Tags*, std::string, int>>& elems);
  void semanticNodes();
  void finish();

  std::vector<std::string> area_levels_;  // sorted, distinct (resetSpeller)
  mutable std::unordered_map<std::string, std::string> spelled_;

  const Node& nodeAt(int i) const { return m_.nodes_[static_cast<size_t>(i)]; }

  std::string path_;
  Map m_;
  std::vector<std::vector<std::string>> raw_levels_;  // per area: split_levels(level_raw)
  std::vector<std::vector<int>> area_nodes_;           // per area: node_ids as indices into m_.nodes_
  std::unordered_map<std::string, std::vector<int>> by_name_;  // area name -> indices, file order (resolve by name)
};

}  // namespace detail
}  // namespace osmag

#endif  // OSMAG_LLM_MAP_LOADER_INTERNAL_H
