#include "osmag_llm/planner/obstacle_overlay.h"

#include <algorithm>
#include <cmath>

#include <octomap/OcTree.h>

namespace osmag
{
namespace nav
{

CellWindow Box2::cells(const GridGeometry& g, int grow) const
{
  if (empty())
    return CellWindow();
  const Cell lo = g.worldToCell(Vec2(min_x, min_y)), hi = g.worldToCell(Vec2(max_x, max_y));
  return CellWindow(lo.x, lo.y, hi.x, hi.y).grown(grow);
}

namespace
{
std::unique_ptr<octomap::OcTree> makeTree(const OverlayParams& p)
{
  std::unique_ptr<octomap::OcTree> t(new octomap::OcTree(p.resolution));
  t->setProbHit(p.prob_hit);
  t->setProbMiss(p.prob_miss);
  t->setClampingThresMin(p.clamp_min);
  t->setClampingThresMax(p.clamp_max);
  t->setOccupancyThres(p.occupancy_threshold);
  return t;
}
}  // namespace

ObstacleOverlay::ObstacleOverlay(const OverlayParams& params) : params_(params), tree_(makeTree(params)) {}

ObstacleOverlay::~ObstacleOverlay() = default;

void ObstacleOverlay::setParams(const OverlayParams& params)
{
  const bool same_res = params.resolution == params_.resolution;
  params_ = params;
  if (!same_res)
  {
    tree_ = makeTree(params_);
    return;
  }
  tree_->setProbHit(params_.prob_hit);
  tree_->setProbMiss(params_.prob_miss);
  tree_->setClampingThresMin(params_.clamp_min);
  tree_->setClampingThresMax(params_.clamp_max);
  tree_->setOccupancyThres(params_.occupancy_threshold);
}

void ObstacleOverlay::clear()
{
  tree_->clear();
}

Box2 ObstacleOverlay::insertScan(const Point3& origin, const std::vector<Point3>& points,
                                 const std::vector<Point3>& clear_only)
{
  Box2 box;
  octomap::KeySet free_keys, hit_keys;
  octomap::KeyRay ray;
  const octomap::point3d o(static_cast<float>(origin.x), static_cast<float>(origin.y), static_cast<float>(origin.z));
  auto clearTo = [&](const octomap::point3d& end) {
    if (tree_->computeRayKeys(o, end, ray))
      free_keys.insert(ray.begin(), ray.end());
    box.add(end.x(), end.y());
  };
  // endpoints deduplicated by voxel: one ray per hit voxel, to its centre
  octomap::KeySet endpoint_keys;
  for (const Point3& p : points)
  {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      continue;
    const double dx = p.x - origin.x, dy = p.y - origin.y, dz = p.z - origin.z;
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (d < 1e-6)
      continue;
    const bool in_band = p.z >= params_.min_height && p.z <= params_.max_height;
    const octomap::point3d end(static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z));
    if (in_band && d <= params_.obstacle_range)
    {
      octomap::OcTreeKey k;
      if (tree_->coordToKeyChecked(end, k) && endpoint_keys.insert(k).second)
      {
        hit_keys.insert(k);
        clearTo(tree_->keyToCoord(k));
      }
      continue;
    }
    // not marking: clear along the ray, up to the point (its own voxel excluded) or raytrace_range
    const double t = std::min(1.0, params_.raytrace_range / d);
    const octomap::point3d e(static_cast<float>(origin.x + t * dx), static_cast<float>(origin.y + t * dy),
                             static_cast<float>(origin.z + t * dz));
    clearTo(e);
  }
  for (const Point3& p : clear_only)
  {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      continue;
    const double dx = p.x - origin.x, dy = p.y - origin.y, dz = p.z - origin.z;
    const double d = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (d < 1e-6)
      continue;
    const double t = std::min(1.0, params_.raytrace_range / d);
    clearTo(octomap::point3d(static_cast<float>(origin.x + t * dx), static_cast<float>(origin.y + t * dy),
                             static_cast<float>(origin.z + t * dz)));
  }
  for (const octomap::OcTreeKey& k : free_keys)
    if (!hit_keys.count(k))
      tree_->updateNode(k, false, true);
  for (const octomap::OcTreeKey& k : hit_keys)
    tree_->updateNode(k, true, true);
  tree_->updateInnerOccupancy();
  if (!box.empty() || !free_keys.empty())
  {
    box.add(origin.x, origin.y);
    const double h = 0.5 * params_.resolution;
    box.add(box.min_x - h, box.min_y - h);
    box.add(box.max_x + h, box.max_y + h);
  }
  return box;
}

void ObstacleOverlay::project(const GridGeometry& g, const CellWindow& window, std::vector<uint8_t>* patch) const
{
  patch->assign(static_cast<size_t>(window.width()) * static_cast<size_t>(window.height()), 0);
  const CellWindow w = window.clipped(g);
  if (w.empty() || tree_->size() == 0)
    return;
  const double res = g.resolution;
  const octomap::point3d lo(static_cast<float>(g.origin_x + w.x0 * res), static_cast<float>(g.origin_y + w.y0 * res),
                            static_cast<float>(params_.min_height));
  const octomap::point3d hi(static_cast<float>(g.origin_x + (w.x1 + 1) * res),
                            static_cast<float>(g.origin_y + (w.y1 + 1) * res), static_cast<float>(params_.max_height));
  for (auto it = tree_->begin_leafs_bbx(lo, hi), end = tree_->end_leafs_bbx(); it != end; ++it)
  {
    if (!tree_->isNodeOccupied(*it))
      continue;
    const double cz = it.getZ();
    if (cz < params_.min_height - 0.5 * params_.resolution || cz > params_.max_height + 0.5 * params_.resolution)
      continue;
    const double h = 0.5 * it.getSize();
    const double x0 = it.getX() - h, x1 = it.getX() + h, y0 = it.getY() - h, y1 = it.getY() + h;
    // cells whose centre lies in [x0, x1) x [y0, y1)
    const int ix0 = std::max(w.x0, static_cast<int>(std::ceil((x0 - g.origin_x) / res - 0.5)));
    const int ix1 = std::min(w.x1, static_cast<int>(std::ceil((x1 - g.origin_x) / res - 0.5)) - 1);
    const int iy0 = std::max(w.y0, static_cast<int>(std::ceil((y0 - g.origin_y) / res - 0.5)));
    const int iy1 = std::min(w.y1, static_cast<int>(std::ceil((y1 - g.origin_y) / res - 0.5)) - 1);
    for (int y = iy0; y <= iy1; ++y)
      for (int x = ix0; x <= ix1; ++x)
        (*patch)[static_cast<size_t>(y - window.y0) * static_cast<size_t>(window.width()) +
                 static_cast<size_t>(x - window.x0)] = 1;
  }
}

Box2 ObstacleOverlay::occupiedBox() const
{
  Box2 b;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
  {
    if (!tree_->isNodeOccupied(*it))
      continue;
    const double cz = it.getZ();
    if (cz < params_.min_height - 0.5 * params_.resolution || cz > params_.max_height + 0.5 * params_.resolution)
      continue;
    const double h = 0.5 * it.getSize();
    b.add(it.getX() - h, it.getY() - h);
    b.add(it.getX() + h, it.getY() + h);
  }
  return b;
}

size_t ObstacleOverlay::occupiedCount() const
{
  size_t n = 0;
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it)
  {
    const double cz = it.getZ();
    if (tree_->isNodeOccupied(*it) && cz >= params_.min_height - 0.5 * params_.resolution &&
        cz <= params_.max_height + 0.5 * params_.resolution)
      ++n;
  }
  return n;
}

}  // namespace nav
}  // namespace osmag
