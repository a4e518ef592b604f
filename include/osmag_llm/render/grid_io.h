// Writing rendered grids: map_server files (PGM + YAML) and PNG images (library osmag_render).
//
// Image convention (map_server / map_saver): row 0 of the image is the NORTH edge (max y) of the grid, so the image
// is the grid flipped vertically; pixel values free 254, lethal 0, unknown 205, and the YAML says
// negate 0, occupied_thresh 0.65, free_thresh 0.196, mode trinary - map_server loads it back cell for cell.
#ifndef OSMAG_LLM_RENDER_GRID_IO_H
#define OSMAG_LLM_RENDER_GRID_IO_H

#include <cstdint>
#include <string>

#include "osmag_llm/rasterizer.h"

namespace osmag
{

/// map_saver's grey value of a cell: 254 free, 0 lethal (>= 65), 205 unknown; values in between scaled.
uint8_t pgmValue(int8_t cell);

struct MapServerFiles
{
  std::string pgm;
  std::string yaml;
};

/// Writes PREFIX.pgm (binary P5) and PREFIX.yaml (image: the PGM's file name).  Throws std::runtime_error.
MapServerFiles writeMapServer(const Grid& grid, const std::string& prefix);

/// Writes an 8-bit greyscale PNG (the PGM values, north up; zlib).  Throws std::runtime_error.
void writePng(const Grid& grid, const std::string& path);

/// Reads a map_server PGM + YAML pair back (P5 only, mode trinary, negate 0), for tests and tools.
/// Throws std::runtime_error.
Grid readMapServer(const std::string& yaml_path);

}  // namespace osmag

#endif  // OSMAG_LLM_RENDER_GRID_IO_H
