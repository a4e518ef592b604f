// osmag_dump: load an osmAG map with the C++ model and print the canonical JSON of `osmag dump FILE` (Python).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "osmag_llm/osmag_map.h"
#include "tool_flags.h"

namespace
{
void usage(std::FILE* f)
{
  std::fprintf(f,
               "usage: osmag_dump [--warnings] [--max-mb MB] FILE\n"
               "Load an osmAG / semantic-osmAG map with the C++ model (osmag_map) and print the canonical JSON\n"
               "model dump, the same as the Python `osmag dump FILE`.\n"
               "  --warnings   print the warnings instead, as a JSON list of {code, element, line, message}\n"
               "  --max-mb MB  refuse files larger than this (default 200)\n"
               "Exit status: 0 loaded, 1 map error (one line on stderr: file:line: element: message), 2 usage.\n");
}
}  // namespace

int main(int argc, char** argv)
{
  bool warnings = false;
  double max_mb = 200.0;
  std::string file;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help")
    {
      usage(stdout);
      return 0;
    }
    if (a == "--warnings")
    {
      warnings = true;
    }
    else if (a == "--max-mb" && i + 1 < argc)
    {
      const char* text = argv[++i];
      // finite, > 0 and <= 1e6 MB: the byte count must fit size_t (inf / 1e30 used to wrap to 0); decimal, as the
      // Python tools read it (0x10 is refused there)
      if (!osmag::tools::finiteNumber(text, &max_mb) || !(max_mb > 0.0) || max_mb > 1e6)
      {
        std::fprintf(stderr, "osmag_dump: error: --max-mb must be a number in (0, 1e6] MB, got '%s'\n", text);
        return 2;
      }
    }
    else if (!a.empty() && a[0] == '-' && a != "-")
    {
      usage(stderr);
      return 2;
    }
    else if (file.empty())
    {
      file = a;
    }
    else
    {
      usage(stderr);
      return 2;
    }
  }
  if (file.empty())
  {
    usage(stderr);
    return 2;
  }
  try
  {
    osmag::LoadOptions opt;
    opt.max_bytes = static_cast<std::size_t>(max_mb * 1024.0 * 1024.0);
    const osmag::Map m = osmag::loadMap(file, opt);
    const std::string out = warnings ? osmag::warningsJson(m) : osmag::canonicalJson(m);
    std::fwrite(out.data(), 1, out.size(), stdout);
    return std::fflush(stdout) == 0 ? 0 : 1;
  }
  catch (const osmag::MapError& e)
  {
    std::fprintf(stderr, "osmag_dump: error: %s\n", e.what());
    return 1;
  }
}
