// osmag_render: render one level (or every level) of an osmAG map into map_server files (PGM + YAML).
// Run as `osmag render ...` (the Python CLI dispatches to this binary) or directly.  docs/rendering.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "osmag_llm/map/errors.h"
#include "osmag_llm/map/levels.h"
#include "osmag_llm/map/loader.h"
#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/grid_io.h"
#include "osmag_llm/render/render_map.h"
#include "tool_flags.h"
#include "tool_outputs.h"

namespace
{
const char* kUsage =
    "usage: osmag render MAP [--level L | --all-levels] [--resolution R] --out PREFIX [options]\n"
    "\n"
    "Render osmAG areas, walls and passages of one level into an occupancy grid and write PREFIX.pgm +\n"
    "PREFIX.yaml (map_server format; with --all-levels PREFIX_<level>.pgm/.yaml per level).  Prints the cell\n"
    "counts and the milliseconds spent parsing and rendering.\n"
    "\n"
    "options:\n"
    "  --level L             level to render (needed when the map has several)\n"
    "  --all-levels          render every level\n"
    "  --resolution R        m per cell (default 0.05)\n"
    "  --out PREFIX          output prefix (required unless --no-write)\n"
    "  --png FILE            also write a PNG (with --all-levels: FILE is a prefix, FILE_<level>.png)\n"
    "  --wall-thickness M    wall thickness, m (default 0.10)\n"
    "  --passage-margin M    extra carve depth each side of a passage, m (default 0.05)\n"
    "  --max-passage-depth M farthest a passage is carved looking for free space, m (default 0.60)\n"
    "  --outside POLICY      unknown | lethal | free: cells outside every area (default unknown)\n"
    "  --furniture MODE      lethal | ignore (default lethal)\n"
    "  --closed LIST         passages (ids or names, comma separated) rendered closed\n"
    "  --closed-from-tags    also close passages tagged osmAG:passage_status=closed\n"
    "  --extent map|level    grid over the whole map (default: every level the same grid) or this level\n"
    "  --padding M           margin around the extent, m (default 0.5)\n"
    "  --max-cells N         refuse larger grids (default 200000000)\n"
    "  --no-write            render only (timing)\n"
    "  -h, --help            this text\n"
    "numbers must be finite: resolution in (0, 100], wall/margin [0, 10], depth [0, 100], padding [0, 1000],\n"
    "max-cells a whole number in [1, 4e9]; anything else is a one-line error (exit 2)\n";

double msSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

[[noreturn]] void fail(const std::string& what)
{
  std::fprintf(stderr, "osmag render: error: %s\n", what.c_str());
  std::exit(1);
}

[[noreturn]] void usageError(const std::string& what)
{
  std::fprintf(stderr, "%sosmag render: error: %s\n", kUsage, what.c_str());
  std::exit(2);
}

[[noreturn]] void flagError(const std::string& what)
{
  std::fprintf(stderr, "osmag render: error: %s\n", what.c_str());
  std::exit(2);
}

// A finite number in [lo, hi] (lo excluded when open_lo): one line naming the flag, the range and the value.
double toDouble(const std::string& opt, const std::string& v, double lo, double hi, bool open_lo = false)
{
  double d = 0.0;
  if (!osmag::tools::decimalNumber(v, &d))
    flagError(opt + " needs a number, got '" + v + "'");
  if (!std::isfinite(d) || d < lo || (open_lo && d == lo) || d > hi)
  {
    char range[96];
    std::snprintf(range, sizeof(range), "%s%g, %g]", open_lo ? "(" : "[", lo, hi);
    flagError(opt + " must be a finite number in " + range + ", got '" + v + "'");
  }
  return d;
}

// A whole number in [lo, hi] (no wrap-around: -1 is refused, not read as 2^64 - 1).
std::size_t toCount(const std::string& opt, const std::string& v, double lo, double hi)
{
  const double d = toDouble(opt, v, lo, hi);
  if (d != std::floor(d))
    flagError(opt + " must be a whole number, got '" + v + "'");
  return static_cast<std::size_t>(d);
}

std::string safeLevel(const std::string& level)
{
  std::string s;
  for (char c : level)
    s.push_back((c == '/' || c == ' ' || c == ';') ? '_' : c);
  return s;
}
}  // namespace

int main(int argc, char** argv)
{
  std::string map_path, level, out, png, extent_mode = "map";
  bool all_levels = false, write = true, closed_from_tags = false;
  double resolution = 0.05, padding = 0.5;
  osmag::RenderOptions ro;
  std::vector<std::string> closed;
  std::vector<std::string> args(argv + 1, argv + argc);
  for (std::size_t k = 0; k < args.size(); ++k)
  {
    const std::string& a = args[k];
    auto value = [&]() -> std::string {
      if (k + 1 >= args.size())
        usageError(a + " needs a value");
      return args[++k];
    };
    if (a == "-h" || a == "--help")
    {
      std::fputs(kUsage, stdout);
      return 0;
    }
    else if (a == "--level")
      level = value();
    else if (a == "--all-levels")
      all_levels = true;
    else if (a == "--resolution")
      resolution = toDouble(a, value(), 0.0, 100.0, true);
    else if (a == "--out")
      out = value();
    else if (a == "--png")
      png = value();
    else if (a == "--wall-thickness")
      ro.wall_thickness = toDouble(a, value(), 0.0, 10.0);
    else if (a == "--passage-margin")
      ro.passage_margin = toDouble(a, value(), 0.0, 10.0);
    else if (a == "--max-passage-depth")
      ro.max_passage_depth = toDouble(a, value(), 0.0, 100.0);
    else if (a == "--outside")
    {
      const std::string v = value();
      if (!osmag::parseOutsidePolicy(v, &ro.outside))
        usageError("--outside must be unknown, lethal or free, got '" + v + "'");
    }
    else if (a == "--furniture")
    {
      const std::string v = value();
      if (v != "lethal" && v != "ignore")
        usageError("--furniture must be lethal or ignore, got '" + v + "'");
      ro.furniture_lethal = v == "lethal";
    }
    else if (a == "--closed")
    {
      for (const std::string& s : osmag::splitList(value()))
        closed.push_back(s);
    }
    else if (a == "--closed-from-tags")
      closed_from_tags = true;
    else if (a == "--extent")
    {
      extent_mode = value();
      if (extent_mode != "map" && extent_mode != "level")
        usageError("--extent must be map or level");
    }
    else if (a == "--padding")
      padding = toDouble(a, value(), 0.0, 1000.0);
    else if (a == "--max-cells")
      ro.max_cells = toCount(a, value(), 1.0, 4e9);
    else if (a == "--no-write")
      write = false;
    else if (!a.empty() && a[0] == '-')
      usageError("unknown option " + a);
    else if (map_path.empty())
      map_path = a;
    else
      usageError("unexpected argument " + a);
  }
  if (map_path.empty())
    usageError("MAP is required");
  if (write && out.empty())
    usageError("--out PREFIX is required");
  if (!(resolution > 0.0))
    usageError("--resolution must be > 0");

  const auto t_parse = std::chrono::steady_clock::now();
  osmag::Map map;
  try
  {
    map = osmag::loadMap(map_path);
  }
  catch (const osmag::MapError& e)
  {
    fail(e.what());
  }
  catch (const std::exception& e)
  {
    fail(map_path + ": " + e.what());
  }
  const double parse_ms = msSince(t_parse);

  const std::vector<std::string> levels = map.levels();
  std::vector<std::string> todo;
  if (all_levels)
    todo = levels;
  else if (!level.empty())
  {
    bool known = false;
    for (const std::string& l : levels)
      known = known || osmag::sameLevel(l, level);
    if (!known)
      fail("level '" + level + "' is not in " + map_path + " (levels: " + osmag::joinLevels(levels) + ")");
    todo.push_back(level);
  }
  else if (levels.size() == 1)
    todo = levels;
  else
    fail("the map has " + std::to_string(levels.size()) + " levels (" + osmag::joinLevels(levels) +
         "): pick one with --level or use --all-levels");
  if (write)
  {
    // every file this run writes, checked before any is: none is the map or a directory, no two are the same file
    // (levels whose names differ only where safeLevel() joins them)
    std::vector<std::pair<std::string, std::string>> outputs;
    for (const std::string& lv : todo)
    {
      const std::string prefix = all_levels ? out + "_" + safeLevel(lv) : out;
      const std::string of = all_levels ? "--out (level " + lv + ")" : "--out";
      outputs.emplace_back(of, prefix + ".pgm");
      outputs.emplace_back(of, prefix + ".yaml");
      if (!png.empty())
        outputs.emplace_back(all_levels ? "--png (level " + lv + ")" : "--png",
                             all_levels ? png + "_" + safeLevel(lv) + ".png" : png);
    }
    const std::string problem = osmag::tools::outputProblem(outputs, { { "map", map_path } });
    if (!problem.empty())
      fail(problem);
  }
  for (const std::string& u : osmag::unknownPassages(map, closed))
    std::fprintf(stderr, "osmag render: warning: --closed %s names no passage of the map\n", u.c_str());

  std::printf("map: %s (%zu areas, %zu passages, %zu furniture; parse %.1f ms)\n", map_path.c_str(),
              map.areas().size(), map.passages().size(), map.furniture().size(), parse_ms);
  osmag::MapRenderOptions mo;
  mo.closed_passages = closed;
  mo.closed_from_tags = closed_from_tags;
  osmag::Rasterizer rasterizer(ro);
  const osmag::Extent whole = osmag::mapExtent(map);
  for (const std::string& lv : todo)
  {
    const auto t_render = std::chrono::steady_clock::now();
    osmag::Grid grid;
    osmag::RenderInput input;
    try
    {
      input = osmag::fromMap(map, lv, mo);
      const osmag::GridSpec spec =
          osmag::GridSpec::fit(extent_mode == "map" ? whole : input.extent(), resolution, padding);
      rasterizer.render(input, spec, &grid);
    }
    catch (const std::exception& e)
    {
      fail("level " + lv + ": " + e.what());
    }
    const double render_ms = msSince(t_render);
    const osmag::GridStats st = osmag::countCells(grid);
    std::size_t n_closed = 0;
    for (const osmag::RenderPassage& p : input.passages)
      n_closed += p.closed ? 1 : 0;
    std::string written;
    const auto t_write = std::chrono::steady_clock::now();
    if (write)
    {
      const std::string prefix = all_levels ? out + "_" + safeLevel(lv) : out;
      try
      {
        const osmag::MapServerFiles f = osmag::writeMapServer(grid, prefix);
        written = f.pgm + " " + f.yaml;
        if (!png.empty())
        {
          const std::string png_path = all_levels ? png + "_" + safeLevel(lv) + ".png" : png;
          osmag::writePng(grid, png_path);
          written += " " + png_path;
        }
      }
      catch (const std::exception& e)
      {
        fail(e.what());
      }
    }
    const double write_ms = msSince(t_write);
    std::printf(
        "level %s: %d x %d cells (%zu) at %.3f m, origin (%.3f, %.3f): %zu occupied, %zu free, %zu unknown; "
        "%zu areas, %zu passages (%zu closed), %zu furniture; render %.1f ms, write %.1f ms%s%s\n",
        lv.c_str(), grid.spec.width, grid.spec.height, grid.spec.size(), resolution, grid.spec.origin_x,
        grid.spec.origin_y, st.lethal, st.free, st.unknown, input.areas.size(), input.passages.size(), n_closed,
        input.furniture.size(), render_ms, write_ms, written.empty() ? "" : " -> ", written.c_str());
  }
  return 0;
}
