// osmag::raster::ExtentIndex (private to src/lib/render): which boxes may overlap a query box, without a scan of all.
//
// A uniform grid of buckets over the union of the items' boxes, about one bucket per item (a long thin level gets
// long thin rows of square buckets); each item is listed in every bucket its box touches. query() returns, in
// ascending order and without duplicates, a superset of the items whose box overlaps the query box (closed boxes,
// as raster::overlaps): the callers keep their exact test, so the index changes only how many items they test,
// never which ones pass or in what order. Items with an empty box are never returned (they overlap nothing); items
// or queries with non-finite coordinates fall back to every item, and so does every query when the bucket lists
// would exceed 16 entries per item plus 2^20 (boxes that each cover much of the map) or the boxes' spread overflows
// a double: the plain scan, in bounded memory.
//
// Why: the rasterizer's passage carving and wall pass tested every passage against every area and every wall edge
// against every carve box, quadratic in the map (50,000 rooms: 25,000 x 25,000 per level, seconds of a render).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "osmag_llm/rasterizer.h"

namespace osmag
{
namespace raster
{
class ExtentIndex
{
public:
  /// Indexes `items` (their positions are the indices query() returns).
  void build(const std::vector<Extent>& items)
  {
    n_ = items.size();
    nx_ = ny_ = 0;
    start_.clear();
    list_.clear();
    wild_.clear();
    stamp_.assign(n_, 0);
    gen_ = 0;
    Extent all;
    size_t boxed = 0;
    for (size_t i = 0; i < n_; ++i)
    {
      const Extent& e = items[i];
      if (e.empty())
        continue;
      if (!finite(e))
      {
        wild_.push_back(static_cast<uint32_t>(i));
        continue;
      }
      all.add(e);
      ++boxed;
    }
    if (boxed == 0)
      return;
    x0_ = all.min_x;
    y0_ = all.min_y;
    const double w = all.width(), h = all.height();
    s_ = std::max({std::sqrt(w * h / static_cast<double>(boxed)), std::max(w, h) / static_cast<double>(boxed),
                   1e-9});
    if (!std::isfinite(w) || !std::isfinite(h) || !std::isfinite(w * h) || !std::isfinite(s_))
    {
      scanAll(items);  // finite boxes whose spread overflows a double (|x| near 1e308): no bucket arithmetic
      return;
    }
    nx_ = std::max(1, static_cast<int>(std::min(1e6, std::ceil(w / s_))));
    ny_ = std::max(1, static_cast<int>(std::min(1e6, std::ceil(h / s_))));
    // the lists' total size first: many boxes that each cover much of the map (e.g. hundreds of thousands of nested
    // areas) would make it quadratic, and then every item is a candidate of every query instead (the plain scan)
    size_t total = 0;
    forEachRange(items, [&](size_t, int bx0, int by0, int bx1, int by1) {
      total += static_cast<size_t>(bx1 - bx0 + 1) * static_cast<size_t>(by1 - by0 + 1);
    });
    if (total > 16 * boxed + (size_t(1) << 20))
    {
      scanAll(items);
      return;
    }
    // counting pass, then the lists (compressed rows: bucket b's items are list_[start_[b] .. start_[b + 1]))
    start_.assign(static_cast<size_t>(nx_) * static_cast<size_t>(ny_) + 1, 0);
    list_.resize(total);
    for (int pass = 0; pass < 2; ++pass)
    {
      if (pass == 1)
        for (size_t b = 1; b < start_.size(); ++b)
          start_[b] += start_[b - 1];
      forEachRange(items, [&](size_t i, int bx0, int by0, int bx1, int by1) {
        for (int by = by0; by <= by1; ++by)
          for (int bx = bx0; bx <= bx1; ++bx)
          {
            const size_t b = static_cast<size_t>(by) * static_cast<size_t>(nx_) + static_cast<size_t>(bx);
            if (pass == 0)
              ++start_[b + 1];
            else
              list_[start_[b]++] = static_cast<uint32_t>(i);
          }
      });
    }
    // the second pass advanced every start to the next bucket's: shift back
    for (size_t b = start_.size() - 1; b > 0; --b)
      start_[b] = start_[b - 1];
    start_[0] = 0;
  }

  /// Items whose box may overlap `q`, ascending (a superset of the exact answer; see above).
  void query(const Extent& q, std::vector<uint32_t>* out) const
  {
    out->clear();
    if (q.empty())
      return;
    if (!finite(q))
    {
      for (size_t i = 0; i < n_; ++i)
        out->push_back(static_cast<uint32_t>(i));
      return;
    }
    if (++gen_ == 0)
    {
      std::fill(stamp_.begin(), stamp_.end(), 0);
      gen_ = 1;
    }
    for (uint32_t i : wild_)
      take(i, out);
    if (nx_ > 0)
    {
      int bx0, by0, bx1, by1;
      range(q, &bx0, &by0, &bx1, &by1);
      for (int by = by0; by <= by1; ++by)
        for (int bx = bx0; bx <= bx1; ++bx)
        {
          const size_t b = static_cast<size_t>(by) * static_cast<size_t>(nx_) + static_cast<size_t>(bx);
          for (uint32_t k = start_[b]; k < start_[b + 1]; ++k)
            take(list_[k], out);
        }
    }
    std::sort(out->begin(), out->end());
  }

  /// Items whose box may contain the point `p`.
  void query(const Point& p, std::vector<uint32_t>* out) const
  {
    Extent e;
    e.add(p);
    query(e, out);
  }

  /// Bucket entries held (0 when every query scans: see above).
  size_t listed() const { return nx_ > 0 ? list_.size() : 0; }

private:
  /// Every non-empty item becomes a candidate of every query (the plain scan).
  void scanAll(const std::vector<Extent>& items)
  {
    nx_ = ny_ = 0;
    for (size_t i = 0; i < n_; ++i)
      if (!items[i].empty() && finite(items[i]))
        wild_.push_back(static_cast<uint32_t>(i));
    std::sort(wild_.begin(), wild_.end());
  }
  /// fn(item, bucket range) for every item with a finite, non-empty box.
  template <class Fn>
  void forEachRange(const std::vector<Extent>& items, Fn fn) const
  {
    for (size_t i = 0; i < n_; ++i)
    {
      const Extent& e = items[i];
      if (e.empty() || !finite(e))
        continue;
      int bx0, by0, bx1, by1;
      range(e, &bx0, &by0, &bx1, &by1);
      fn(i, bx0, by0, bx1, by1);
    }
  }
  static bool finite(const Extent& e)
  {
    return std::isfinite(e.min_x) && std::isfinite(e.min_y) && std::isfinite(e.max_x) && std::isfinite(e.max_y);
  }
  int clampX(double x) const
  {
    const double b = std::floor((x - x0_) / s_);
    return b < 0 ? 0 : (b >= nx_ ? nx_ - 1 : static_cast<int>(b));
  }
  int clampY(double y) const
  {
    const double b = std::floor((y - y0_) / s_);
    return b < 0 ? 0 : (b >= ny_ ? ny_ - 1 : static_cast<int>(b));
  }
  void range(const Extent& e, int* bx0, int* by0, int* bx1, int* by1) const
  {
    *bx0 = clampX(e.min_x);
    *by0 = clampY(e.min_y);
    *bx1 = clampX(e.max_x);
    *by1 = clampY(e.max_y);
  }
  void take(uint32_t i, std::vector<uint32_t>* out) const
  {
    if (stamp_[i] != gen_)
    {
      stamp_[i] = gen_;
      out->push_back(i);
    }
  }

  size_t n_ = 0;
  double x0_ = 0.0, y0_ = 0.0, s_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<uint32_t> start_;  ///< nx_ * ny_ + 1 offsets into list_
  std::vector<uint32_t> list_;   ///< item indices, bucket by bucket
  std::vector<uint32_t> wild_;   ///< items with non-finite boxes: candidates of every query
  mutable std::vector<uint32_t> stamp_;  ///< per item: the query that last took it (dedupe)
  mutable uint32_t gen_ = 0;
};

}  // namespace raster
}  // namespace osmag
