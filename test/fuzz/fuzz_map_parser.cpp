// libFuzzer target of the osmAG map parser (osmag_map): any input must either load or throw osmag::MapError, never
// crash, hang, leak or hit undefined behaviour (built with -fsanitize=fuzzer,address,undefined).
// Build: cmake -DOSMAG_FUZZ=ON (target osmag_fuzz_parser) or test/fuzz/run_map_fuzz.sh, which also runs it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "osmag_llm/osmag_map.h"

namespace
{
void check(bool ok)
{
  if (!ok)
    std::abort();
}

void exercise(const osmag::Map& m)
{
  const int na = static_cast<int>(m.areas().size());
  const int np = static_cast<int>(m.passages().size());
  for (int i = 0; i < na; ++i)
  {
    const osmag::Area& a = m.areas()[static_cast<size_t>(i)];
    check(a.polygon.size() >= 3 && !a.levels.empty() && a.parent < na && !a.sid.empty());
    check(a.parent < 0 || m.areas()[static_cast<size_t>(a.parent)].id == a.parent_id);
    (void)m.ancestors(i);
    (void)m.children(i);
    (void)m.areaAt(a.polygon[0], a.levels[0]);
  }
  const osmag::PassageGraph& g = m.graph();
  for (int p = 0; p < np; ++p)
  {
    const osmag::Passage& ps = m.passages()[static_cast<size_t>(p)];
    check(ps.from < na && ps.to < na && !ps.levels.empty());
    for (const osmag::DoorLink& l : g.doorLinks(p))
      check(l.door >= 0 && l.door < np && l.area >= 0 && l.area < na && l.distance >= 0.0);
  }
  for (const osmag::SemanticNode& s : m.semanticNodes())
    check(m.semanticBySid(s.sid) == &s && s.room < na);
  (void)m.levels();
  (void)m.bbox();
  (void)osmag::canonicalJson(m);
  (void)osmag::warningsJson(m);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
  const std::string text(reinterpret_cast<const char*>(data), size);
  try
  {
    exercise(osmag::loadMapFromString(text, "<fuzz>"));
  }
  catch (const osmag::MapError& e)
  {
    check(e.what()[0] != '\0' && !e.message().empty());
  }
  return 0;
}
