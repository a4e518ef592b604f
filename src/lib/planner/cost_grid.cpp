#include "osmag_llm/planner/cost_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace osmag
{
namespace nav
{

void NavGrid::fillBox(double x0, double y0, double x1, double y1, int8_t value)
{
  const GridGeometry& g = geometry;
  // cells whose centre c satisfies x0 <= c <= x1: (i + 0.5) * res + ox >= x0
  const int ix0 = std::max(0, static_cast<int>(std::ceil((x0 - g.origin_x) / g.resolution - 0.5 - 1e-9)));
  const int ix1 = std::min(g.width - 1, static_cast<int>(std::floor((x1 - g.origin_x) / g.resolution - 0.5 + 1e-9)));
  const int iy0 = std::max(0, static_cast<int>(std::ceil((y0 - g.origin_y) / g.resolution - 0.5 - 1e-9)));
  const int iy1 = std::min(g.height - 1, static_cast<int>(std::floor((y1 - g.origin_y) / g.resolution - 0.5 + 1e-9)));
  for (int y = iy0; y <= iy1; ++y)
    for (int x = ix0; x <= ix1; ++x)
      at(x, y) = value;
}

bool parseUnknownPolicy(const std::string& text, UnknownPolicy* out)
{
  if (text == "lethal")
    *out = UnknownPolicy::kLethal;
  else if (text == "free")
    *out = UnknownPolicy::kFree;
  else if (text == "penalty")
    *out = UnknownPolicy::kPenalty;
  else
    return false;
  return true;
}

const char* unknownPolicyName(UnknownPolicy p)
{
  switch (p)
  {
    case UnknownPolicy::kLethal:
      return "lethal";
    case UnknownPolicy::kFree:
      return "free";
    case UnknownPolicy::kPenalty:
      return "penalty";
  }
  return "?";
}

CellWindow CellWindow::clipped(const GridGeometry& g) const
{
  CellWindow w(std::max(0, x0), std::max(0, y0), std::min(g.width - 1, x1), std::min(g.height - 1, y1));
  return w;
}

void CellWindow::add(int x, int y)
{
  if (empty())
  {
    x0 = x1 = x;
    y0 = y1 = y;
    return;
  }
  x0 = std::min(x0, x);
  y0 = std::min(y0, y);
  x1 = std::max(x1, x);
  y1 = std::max(y1, y);
}

void CellWindow::add(const CellWindow& o)
{
  if (o.empty())
    return;
  add(o.x0, o.y0);
  add(o.x1, o.y1);
}

std::string CostParams::validate(double resolution) const
{
  char buf[200];
  auto bad = [&](const char* name, double v, const char* rule) {
    std::snprintf(buf, sizeof(buf), "%s %g: must be %s", name, v, rule);
    return std::string(buf);
  };
  if (!std::isfinite(resolution) || resolution <= 0.0)
    return bad("resolution", resolution, "a finite number > 0 (m per cell)");
  if (!std::isfinite(robot_radius) || robot_radius < 0.0)
    return bad("robot_radius", robot_radius, "a finite number >= 0 (m)");
  if (!std::isfinite(inflation_margin) || inflation_margin < 0.0)
    return bad("inflation_margin", inflation_margin, "a finite number >= 0 (m)");
  if (robot_radius + inflation_margin > kMaxReach)
  {
    std::snprintf(buf, sizeof(buf), "robot_radius %g + inflation_margin %g: must be <= %g m together",
                  robot_radius, inflation_margin, kMaxReach);
    return buf;
  }
  if ((robot_radius + inflation_margin) / resolution > 1e5)
    return bad("robot_radius + inflation_margin", robot_radius + inflation_margin, "<= 100000 cells");
  if (!std::isfinite(cost_scale) || cost_scale < 0.0)
    return bad("cost_scale", cost_scale, "a finite number >= 0");
  if (!std::isfinite(unknown_penalty) || unknown_penalty < 0.0)
    return bad("unknown_penalty", unknown_penalty, "a finite number >= 0");
  return std::string();
}

int CostGrid::inflationCells() const
{
  const double reach = params_.robot_radius + std::max(0.0, params_.inflation_margin);
  return static_cast<int>(std::ceil(reach / base_.geometry.resolution)) + 1;
}

void CostGrid::updateFactors()
{
  for (int c = 0; c <= kMaxCost; ++c)
  {
    factor_[c] = 1.0 + std::max(0.0, params_.cost_scale) * c / static_cast<double>(kMaxCost);
    factor_unknown_[c] = factor_[c] + (params_.unknown == UnknownPolicy::kPenalty ? params_.unknown_penalty : 0.0);
  }
  factor_[kBlocked] = factor_unknown_[kBlocked] = std::numeric_limits<double>::infinity();
}

void CostGrid::refreshObstacleBit(size_t i)
{
  uint8_t f = flags_[i] & static_cast<uint8_t>(~kObstacleBit);
  if ((f & (kOccupiedBit | kOverlayBit)) || ((f & kUnknownBit) && params_.unknown == UnknownPolicy::kLethal))
    f |= kObstacleBit;
  flags_[i] = f;
}

void CostGrid::reset(const NavGrid& grid, const CostParams& params)
{
  const std::string err = params.validate(grid.geometry.resolution);
  if (!err.empty())
    throw std::invalid_argument(err);
  base_ = grid;
  params_ = params;
  const size_t n = base_.geometry.size();
  if (base_.data.size() != n)
    base_.data.resize(n, kUnknownCell);
  flags_.assign(n, 0);
  cost_.assign(n, 0);
  cell_factor_.assign(n, 1.0f);
  overlay_count_ = 0;
  for (size_t i = 0; i < n; ++i)
  {
    const int8_t v = base_.data[i];
    if (v < 0)
      flags_[i] = kUnknownBit;
    else if (v >= params_.lethal_threshold)
      flags_[i] = kOccupiedBit;
    refreshObstacleBit(i);
  }
  updateFactors();
  if (n > 0)
    recompute(CellWindow(0, 0, base_.geometry.width - 1, base_.geometry.height - 1));
}

void CostGrid::setParams(const CostParams& params)
{
  const std::string err = params.validate(base_.geometry.resolution);
  if (!err.empty())
    throw std::invalid_argument(err);
  params_ = params;
  for (size_t i = 0; i < flags_.size(); ++i)
  {
    const int8_t v = base_.data[i];
    uint8_t f = flags_[i] & kOverlayBit;
    if (v < 0)
      f |= kUnknownBit;
    else if (v >= params_.lethal_threshold)
      f |= kOccupiedBit;
    flags_[i] = f;
    refreshObstacleBit(i);
  }
  updateFactors();
  if (!flags_.empty())
    recompute(CellWindow(0, 0, base_.geometry.width - 1, base_.geometry.height - 1));
}

void CostGrid::resetFromCostmap(const GridGeometry& geometry, const unsigned char* costs, double cost_scale,
                                bool allow_unknown, double unknown_penalty)
{
  const size_t n = geometry.size();
  base_.geometry = geometry;
  base_.data.assign(n, kFreeCell);
  params_ = CostParams();
  params_.robot_radius = 0.0;
  params_.inflation_margin = 0.0;
  params_.cost_scale = cost_scale;
  params_.unknown = allow_unknown ? UnknownPolicy::kPenalty : UnknownPolicy::kLethal;
  params_.unknown_penalty = unknown_penalty;
  updateFactors();
  flags_.assign(n, 0);
  cost_.assign(n, 0);
  cell_factor_.assign(n, 1.0f);
  overlay_count_ = 0;
  for (size_t i = 0; i < n; ++i)
    setFromCostmap(i, costs[i], allow_unknown);
}

void CostGrid::setFromCostmap(size_t i, unsigned char c, bool allow_unknown)
{
  uint8_t level;
  flags_[i] = 0;
  if (c == 255)
  {
    base_.data[i] = kUnknownCell;
    flags_[i] = kUnknownBit;
    level = allow_unknown ? 0 : kBlocked;
  }
  else if (c >= 253)
  {
    base_.data[i] = kOccupiedCell;
    flags_[i] = kOccupiedBit;
    level = kBlocked;
  }
  else
  {
    base_.data[i] = kFreeCell;
    level = static_cast<uint8_t>(std::lround(kMaxCost * c / 252.0));
  }
  refreshObstacleBit(i);
  cost_[i] = level;
  cell_factor_[i] = static_cast<float>((flags_[i] & kUnknownBit) ? factor_unknown_[level] : factor_[level]);
}

void CostGrid::updateFromCostmap(const CellWindow& window, const unsigned char* costs)
{
  const GridGeometry& g = base_.geometry;
  const CellWindow w = window.clipped(g);
  if (w.empty())
    return;
  const bool allow_unknown = params_.unknown != UnknownPolicy::kLethal;
  for (int y = w.y0; y <= w.y1; ++y)
    for (int x = w.x0; x <= w.x1; ++x)
    {
      const size_t i = static_cast<size_t>(g.index(x, y));
      setFromCostmap(i, costs[i], allow_unknown);
    }
}

CellWindow CostGrid::setOverlay(const CellWindow& window, const std::vector<uint8_t>& lethal)
{
  const GridGeometry& g = base_.geometry;
  CellWindow changed;
  const CellWindow w = window.clipped(g);
  if (w.empty() || lethal.size() < static_cast<size_t>(window.width()) * static_cast<size_t>(window.height()))
    return changed;
  for (int y = w.y0; y <= w.y1; ++y)
  {
    for (int x = w.x0; x <= w.x1; ++x)
    {
      const size_t li = static_cast<size_t>(y - window.y0) * static_cast<size_t>(window.width()) +
                        static_cast<size_t>(x - window.x0);
      const bool want = lethal[li] != 0;
      const size_t i = static_cast<size_t>(g.index(x, y));
      const bool have = (flags_[i] & kOverlayBit) != 0;
      if (want == have)
        continue;
      if (want)
      {
        flags_[i] |= kOverlayBit;
        ++overlay_count_;
      }
      else
      {
        flags_[i] &= static_cast<uint8_t>(~kOverlayBit);
        --overlay_count_;
      }
      refreshObstacleBit(i);
      changed.add(x, y);
    }
  }
  if (changed.empty())
    return changed;
  const CellWindow affected = changed.grown(inflationCells()).clipped(g);
  recompute(affected);
  return affected;
}

CellWindow CostGrid::clearOverlay()
{
  CellWindow changed;
  if (overlay_count_ == 0)
    return changed;
  const GridGeometry& g = base_.geometry;
  for (size_t i = 0; i < flags_.size(); ++i)
  {
    if (flags_[i] & kOverlayBit)
    {
      flags_[i] &= static_cast<uint8_t>(~kOverlayBit);
      refreshObstacleBit(i);
      const Cell c = g.cellOf(static_cast<int>(i));
      changed.add(c.x, c.y);
    }
  }
  overlay_count_ = 0;
  const CellWindow affected = changed.grown(inflationCells()).clipped(g);
  recompute(affected);
  return affected;
}

namespace
{
// Felzenszwalb & Huttenlocher's 1-D squared distance transform of f[0..n) into d[0..n).
void dt1d(const float* f, int n, float* d, int* v, float* z)
{
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<float>::infinity();
  z[1] = std::numeric_limits<float>::infinity();
  for (int q = 1; q < n; ++q)
  {
    const double fq = static_cast<double>(f[q]) + static_cast<double>(q) * q;
    double s = (fq - (static_cast<double>(f[v[k]]) + static_cast<double>(v[k]) * v[k])) / (2.0 * (q - v[k]));
    while (s <= z[k])  // z[0] = -inf ends the loop
    {
      --k;
      s = (fq - (static_cast<double>(f[v[k]]) + static_cast<double>(v[k]) * v[k])) / (2.0 * (q - v[k]));
    }
    ++k;
    v[k] = q;
    z[k] = static_cast<float>(s);
    z[k + 1] = std::numeric_limits<float>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q)
  {
    while (z[k + 1] < q)
      ++k;
    const double dq = q - v[k];
    d[q] = static_cast<float>(dq * dq + f[v[k]]);
  }
}
}  // namespace

void CostGrid::recompute(const CellWindow& inner_in)
{
  const GridGeometry& g = base_.geometry;
  const CellWindow inner = inner_in.clipped(g);
  if (inner.empty())
    return;
  const int reach = inflationCells();
  const CellWindow outer = inner.grown(reach).clipped(g);
  const int ow = outer.width(), oh = outer.height(), iw = inner.width(), ih = inner.height();
  const float kFar = 1e9f;  // "no obstacle": far beyond any reach that matters

  // Column pass over every column of the outer window, rows of the inner window kept: col[(y - inner.y0) * ow + ...]
  const int nmax = std::max(ow, oh);
  edt_f_.resize(static_cast<size_t>(nmax));
  edt_d_.resize(static_cast<size_t>(nmax));
  edt_z_.resize(static_cast<size_t>(nmax) + 1);
  edt_v_.resize(static_cast<size_t>(nmax));
  edt_col_.resize(static_cast<size_t>(ow) * static_cast<size_t>(ih));
  for (int x = outer.x0; x <= outer.x1; ++x)
  {
    for (int y = outer.y0; y <= outer.y1; ++y)
      edt_f_[static_cast<size_t>(y - outer.y0)] =
          (flags_[static_cast<size_t>(g.index(x, y))] & kObstacleBit) ? 0.0f : kFar;
    dt1d(edt_f_.data(), oh, edt_d_.data(), edt_v_.data(), edt_z_.data());
    for (int y = inner.y0; y <= inner.y1; ++y)
      edt_col_[static_cast<size_t>(y - inner.y0) * static_cast<size_t>(ow) + static_cast<size_t>(x - outer.x0)] =
          edt_d_[static_cast<size_t>(y - outer.y0)];
  }
  const double res = g.resolution;
  const double r = params_.robot_radius;
  const double m = std::max(0.0, params_.inflation_margin);
  for (int y = inner.y0; y <= inner.y1; ++y)
  {
    const float* row = &edt_col_[static_cast<size_t>(y - inner.y0) * static_cast<size_t>(ow)];
    dt1d(row, ow, edt_d_.data(), edt_v_.data(), edt_z_.data());
    for (int x = inner.x0; x <= inner.x1; ++x)
    {
      const size_t i = static_cast<size_t>(g.index(x, y));
      const double d2 = edt_d_[static_cast<size_t>(x - outer.x0)];
      uint8_t c;
      if (flags_[i] & kObstacleBit)
      {
        c = kBlocked;
      }
      else
      {
        const double d = std::sqrt(d2) * res;
        if (d < r - 1e-9)
          c = kBlocked;
        else if (m <= 0.0 || d >= r + m)
          c = 0;
        else
          c = static_cast<uint8_t>(std::lround(kMaxCost * (r + m - d) / m));
      }
      cost_[i] = c;
      cell_factor_[i] = static_cast<float>((flags_[i] & kUnknownBit) ? factor_unknown_[c] : factor_[c]);
    }
  }
  (void)iw;
}

}  // namespace nav
}  // namespace osmag
