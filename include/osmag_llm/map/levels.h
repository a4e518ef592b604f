// Level strings.  osmAG levels are strings: "-1", "0", "1", "0.5"; "1;2" means the element is on both levels.
// Ordering is numeric where the level parses as a number, and by text after all numeric levels otherwise.
// C++ port of src/osmag_llm/map/levels.py.
#ifndef OSMAG_LLM_MAP_LEVELS_H
#define OSMAG_LLM_MAP_LEVELS_H

#include <string>
#include <vector>

namespace osmag
{

constexpr const char* kDefaultLevel = "0";

/// "1;2" -> {"1", "2"}; empty or blank -> {}.  Tokens stripped, order kept, duplicates dropped.
std::vector<std::string> splitLevels(const std::string& raw);
/// ';'-joined
std::string joinLevels(const std::vector<std::string>& levels);
/// Strict weak order of levels: numeric ones by value (then text), then the others by text.
bool levelLess(const std::string& a, const std::string& b);
/// Distinct levels in levelLess order.
std::vector<std::string> sortedLevels(const std::vector<std::string>& levels);
bool levelsOverlap(const std::vector<std::string>& a, const std::vector<std::string>& b);
bool hasLevel(const std::vector<std::string>& levels, const std::string& level);
/// True when two level strings name the same level ("1" == "1.0").
bool sameLevel(const std::string& a, const std::string& b);

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_LEVELS_H
