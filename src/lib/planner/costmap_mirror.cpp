#include "osmag_llm/planner/costmap_mirror.h"

#include <algorithm>
#include <chrono>
#include <cstring>

namespace osmag
{
namespace nav
{

CostmapMirror::Update CostmapMirror::sync(const GridGeometry& g, const unsigned char* costs, CostGrid* grid)
{
  const auto t0 = std::chrono::steady_clock::now();
  Update u;
  const size_t n = g.size();
  if (!have_ || !geometry_.sameAs(g) || !grid->geometry().sameAs(g))
  {
    grid->resetFromCostmap(g, costs, cost_scale_, allow_unknown_, unknown_penalty_);
    copy_.assign(costs, costs + n);
    geometry_ = g;
    have_ = true;
    u.reset = true;
  }
  else if (std::memcmp(costs, copy_.data(), n) != 0)  // one pass when nothing changed (the usual case)
  {
    for (int ty = 0; ty < g.height; ty += kTile)
      for (int tx = 0; tx < g.width; tx += kTile)
      {
        const int x1 = std::min(g.width, tx + kTile) - 1, y1 = std::min(g.height, ty + kTile) - 1;
        const size_t len = static_cast<size_t>(x1 - tx + 1);
        if (tx == 0)  // a band of tile rows that did not change is skipped whole
        {
          const size_t a = static_cast<size_t>(g.index(0, ty)), b = static_cast<size_t>(g.index(0, y1 + 1));
          if (std::memcmp(costs + a, &copy_[a], b - a) == 0)
            break;
        }
        bool diff = false;
        for (int y = ty; y <= y1 && !diff; ++y)
        {
          const size_t i = static_cast<size_t>(g.index(tx, y));
          diff = std::memcmp(costs + i, &copy_[i], len) != 0;
        }
        if (!diff)
          continue;
        const CellWindow w(tx, ty, x1, y1);
        grid->updateFromCostmap(w, costs);
        for (int y = ty; y <= y1; ++y)
        {
          const size_t i = static_cast<size_t>(g.index(tx, y));
          std::memcpy(&copy_[i], costs + i, len);
        }
        u.changed.push_back(w);
      }
  }
  u.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return u;
}

}  // namespace nav
}  // namespace osmag
