// Errors and warnings of the osmAG map model (C++ port of src/osmag_llm/map/errors.py).
//
// A hard error is an osmag::MapError carrying the file, the line and the offending element; what() is one line,
// "file:line: element: message" (the line and the element are left out when unknown, "<map>" stands for no file).
// Untidy but usable maps load with osmag::MapWarning entries (Map::warnings()).
#ifndef OSMAG_LLM_MAP_ERRORS_H
#define OSMAG_LLM_MAP_ERRORS_H

#include <stdexcept>
#include <string>

namespace osmag
{

class MapError : public std::runtime_error
{
public:
  /// `line` 0 = unknown.  `element` e.g. "way -151980 '1d-204'", "node 12", "<osm>".
  explicit MapError(const std::string& message, const std::string& file = "", int line = 0,
                    const std::string& element = "");

  const std::string& message() const { return message_; }
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& element() const { return element_; }

  /// The what() text for these fields: "file:line: element: message".
  static std::string format(const std::string& message, const std::string& file, int line,
                            const std::string& element);

private:
  std::string message_;
  std::string file_;
  int line_;
  std::string element_;
};

struct MapWarning
{
  std::string code;     ///< stable machine-readable name, one of osmag::warn::*
  std::string message;
  std::string element;  ///< e.g. "way -151980 '1d-204'" ("" when not about one element)
  int line = 0;         ///< 0 = unknown

  /// "line N: element: message [code]" (as Python's str(MapWarning)).
  std::string str() const;
};

/// Warning codes (the same strings as the Python model; docs/osmag_map_model.md).
namespace warn
{
constexpr const char* kUnclosedRing = "unclosed_ring";
constexpr const char* kPassageExtraNodes = "passage_extra_nodes";
constexpr const char* kRefInferred = "ref_inferred";
constexpr const char* kRefUnresolved = "ref_unresolved";
constexpr const char* kUnreferencedNode = "unreferenced_node";
constexpr const char* kDuplicateName = "duplicate_name";
constexpr const char* kNoRoot = "no_root";
constexpr const char* kSemanticNoRoom = "semantic_no_room";
constexpr const char* kSemanticOutsideRoom = "semantic_outside_room";
constexpr const char* kDuplicateStableId = "duplicate_stable_id";
constexpr const char* kBadValue = "bad_value";
constexpr const char* kZeroArea = "zero_area";
constexpr const char* kSelfIntersecting = "self_intersecting";
constexpr const char* kRoomDisconnected = "room_disconnected";
}  // namespace warn

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_ERRORS_H
