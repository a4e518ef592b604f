// raster::ExtentIndex (src/lib/render/extent_index.h): its answers against a scan of every item.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "extent_index.h"
#include "raster_primitives.h"

using osmag::Extent;
using osmag::Point;
using osmag::raster::ExtentIndex;
using osmag::raster::overlaps;

namespace
{
Extent box(double x0, double y0, double x1, double y1)
{
  Extent e;
  e.add(Point(x0, y0));
  e.add(Point(x1, y1));
  return e;
}

std::vector<uint32_t> scan(const std::vector<Extent>& items, const Extent& q)
{
  std::vector<uint32_t> out;
  for (size_t i = 0; i < items.size(); ++i)
    if (overlaps(items[i], q))
      out.push_back(static_cast<uint32_t>(i));
  return out;
}

// the index's candidates, cut to the exact test as the rasterizer does
std::vector<uint32_t> indexed(const ExtentIndex& ix, const std::vector<Extent>& items, const Extent& q)
{
  std::vector<uint32_t> cand, out;
  ix.query(q, &cand);
  for (size_t k = 1; k < cand.size(); ++k)
    EXPECT_LT(cand[k - 1], cand[k]) << "candidates ascending, no duplicates";
  for (uint32_t i : cand)
    if (overlaps(items[i], q))
      out.push_back(i);
  return out;
}
}  // namespace

TEST(ExtentIndex, SameAnswersAsAScanOnALongThinLevelWithHugeAndEmptyItems)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-50.0, 5000.0), uy(-20.0, 40.0), size(0.0, 12.0);
  std::vector<Extent> items;
  for (int i = 0; i < 3000; ++i)
  {
    const double x = ux(rng), y = uy(rng);
    items.push_back(box(x, y, x + size(rng), y + size(rng)));
  }
  items.push_back(box(-100.0, -100.0, 6000.0, 100.0));  // a hull over everything
  items.push_back(Extent());                              // empty: overlaps nothing
  items.push_back(box(10.0, 10.0, 10.0, 10.0));           // a point
  ExtentIndex ix;
  ix.build(items);
  for (int k = 0; k < 2000; ++k)
  {
    const double x = ux(rng) * 1.1 - 200.0, y = uy(rng) * 1.5 - 10.0, s = k % 10 == 0 ? 400.0 : size(rng);
    const Extent q = box(x, y, x + s, y + 0.3 * s);
    ASSERT_EQ(indexed(ix, items, q), scan(items, q)) << "query " << k;
  }
  // touching boxes overlap (closed boxes), a point query on a corner finds the point item and the hull
  EXPECT_EQ(indexed(ix, items, box(10.0, 10.0, 10.0, 10.0)), scan(items, box(10.0, 10.0, 10.0, 10.0)));
  EXPECT_EQ(indexed(ix, items, box(1e6, 1e6, 1e6 + 1, 1e6 + 1)), std::vector<uint32_t>());
  std::vector<uint32_t> none;
  ix.query(Extent(), &none);
  EXPECT_TRUE(none.empty());
}

TEST(ExtentIndex, NonFiniteItemsAndQueriesFallBackToEveryItem)
{
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Extent> items = {box(0, 0, 1, 1), box(5, 5, 6, 6)};
  Extent wild;
  wild.min_x = -inf;
  wild.min_y = 0.0;
  wild.max_x = inf;
  wild.max_y = 1.0;
  items.push_back(wild);
  ExtentIndex ix;
  ix.build(items);
  std::vector<uint32_t> c;
  ix.query(box(5.5, 5.5, 5.6, 5.6), &c);
  EXPECT_EQ(c, (std::vector<uint32_t>{1, 2})) << "the unbounded item is a candidate of every query";
  Extent q = box(0, 0, 1, 1);
  q.max_x = inf;
  ix.query(q, &c);
  EXPECT_EQ(c, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ExtentIndex, EmptyAndDegenerateInputs)
{
  ExtentIndex ix;
  std::vector<uint32_t> c;
  ix.build({});
  ix.query(box(0, 0, 1, 1), &c);
  EXPECT_TRUE(c.empty());
  // every item at one point: one bucket
  ix.build({box(2, 2, 2, 2), box(2, 2, 2, 2)});
  ix.query(box(2, 2, 2, 2), &c);
  EXPECT_EQ(c, (std::vector<uint32_t>{0, 1}));
  // collinear items (zero height)
  std::vector<Extent> row;
  for (int i = 0; i < 100; ++i)
    row.push_back(box(i, 0, i + 0.5, 0));
  ix.build(row);
  ix.query(box(10.2, -1, 12.1, 1), &c);
  std::vector<uint32_t> exact;
  for (uint32_t i : c)
    if (overlaps(row[i], box(10.2, -1, 12.1, 1)))
      exact.push_back(i);
  EXPECT_EQ(exact, (std::vector<uint32_t>{10, 11, 12}));
}

TEST(ExtentIndex, NestedBoxesCoveringTheMapFallBackToTheScanInBoundedMemory)
{
  // 3,000 concentric boxes (areas nested inside each other): bucket lists would hold ~3 M entries
  std::vector<Extent> nested;
  for (int i = 0; i < 3000; ++i)
    nested.push_back(box(-3000.0 + i, -3000.0 + i, 3000.0 - i, 3000.0 - i));
  ExtentIndex ix;
  ix.build(nested);
  EXPECT_EQ(ix.listed(), 0u);
  for (const Extent& q : {box(0, 0, 1, 1), box(2500, 2500, 2600, 2600), box(-2999.5, 0, -2999.5, 0)})
    EXPECT_EQ(indexed(ix, nested, q), scan(nested, q));
  // 3,000 rooms side by side: indexed, a few entries each
  std::vector<Extent> rooms;
  for (int i = 0; i < 3000; ++i)
    rooms.push_back(box((i % 60) * 5.0, (i / 60) * 5.0, (i % 60) * 5.0 + 4.5, (i / 60) * 5.0 + 4.5));
  ix.build(rooms);
  EXPECT_GT(ix.listed(), 0u);
  EXPECT_LE(ix.listed(), 16u * rooms.size());
  EXPECT_EQ(indexed(ix, rooms, box(12.0, 12.0, 13.0, 13.0)), scan(rooms, box(12.0, 12.0, 13.0, 13.0)));
}

TEST(ExtentIndex, FiniteBoxesWhoseSpreadOverflowsADoubleAreScanned)
{
  // |x| near 1e308: the width of their union is inf (it used to make the bucket size inf and an index NaN)
  const std::vector<Extent> far = {box(-1e308, 0, -1e308, 1), box(1e308, 0, 1e308, 1), box(0, 0, 1, 1)};
  ExtentIndex ix;
  ix.build(far);
  EXPECT_EQ(ix.listed(), 0u);
  EXPECT_EQ(indexed(ix, far, box(1e308, 0.5, 1e308, 0.5)), (std::vector<uint32_t>{1}));
  EXPECT_EQ(indexed(ix, far, box(0.5, 0.5, 0.5, 0.5)), (std::vector<uint32_t>{2}));
  // zero height and an overflowing width
  const std::vector<Extent> flat = {box(-1e308, 0, -1e308, 0), box(1e308, 0, 1e308, 0)};
  ix.build(flat);
  EXPECT_EQ(indexed(ix, flat, box(-1e308, 0, -1e308, 0)), (std::vector<uint32_t>{0}));
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
