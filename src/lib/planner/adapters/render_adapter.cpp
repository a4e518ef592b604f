// toNavGrid / renderLevel: the project's rasterizer -> NavGrid (library osmag_planner_map). Built with the rasterizer
// when the target osmag_rasterizer exists (OSMAG_HAVE_RASTERIZER, see cmake/navigation.cmake); without it these throw.
#include "osmag_llm/planner/map_adapter.h"

#include <stdexcept>

#include "osmag_llm/map/model.h"
#ifdef OSMAG_HAVE_RASTERIZER
#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/render_map.h"
#endif

namespace osmag
{
namespace nav
{

bool haveRasterizer()
{
#ifdef OSMAG_HAVE_RASTERIZER
  return true;
#else
  return false;
#endif
}

#ifdef OSMAG_HAVE_RASTERIZER

NavGrid toNavGrid(const osmag::Grid& grid, const std::string& frame_id)
{
  NavGrid out;
  out.geometry.width = grid.spec.width;
  out.geometry.height = grid.spec.height;
  out.geometry.resolution = grid.spec.resolution;
  out.geometry.origin_x = grid.spec.origin_x;
  out.geometry.origin_y = grid.spec.origin_y;
  out.data = grid.data;
  out.frame_id = frame_id;
  return out;
}

NavGrid renderLevel(const osmag::Map& map, const std::string& level, double resolution, double padding,
                    const osmag::RenderOptions& render_options, const osmag::MapRenderOptions& map_options)
{
  const osmag::RenderInput input = osmag::fromMap(map, level, map_options);
  const osmag::GridSpec spec = osmag::GridSpec::fit(osmag::mapExtent(map), resolution, padding);
  osmag::Rasterizer rasterizer(render_options);
  return toNavGrid(rasterizer.render(input, spec));
}

NavGrid renderLevel(const osmag::Map& map, const std::string& level, double resolution, double padding)
{
  return renderLevel(map, level, resolution, padding, osmag::RenderOptions(), osmag::MapRenderOptions());
}
#else
NavGrid toNavGrid(const osmag::Grid&, const std::string&)
{
  throw std::runtime_error("osmag_llm was built without the rasterizer (target osmag_rasterizer)");
}

NavGrid renderLevel(const osmag::Map&, const std::string&, double, double, const osmag::RenderOptions&,
                    const osmag::MapRenderOptions&)
{
  throw std::runtime_error("osmag_llm was built without the rasterizer (target osmag_rasterizer)");
}

NavGrid renderLevel(const osmag::Map&, const std::string&, double, double)
{
  throw std::runtime_error("osmag_llm was built without the rasterizer (target osmag_rasterizer)");
}
#endif

}  // namespace nav
}  // namespace osmag
