// gtest of osmag::Rasterizer's passages on hand-made inputs (no map file): a passage opens exactly its segment and
// only the wall it lies on, a closed one blocks (also across a gap), one bridges a double wall, a slanted one
// connects.  Part of osmag_test_rasterizer (main in test_rasterizer.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "osmag_llm/rasterizer.h"
#include "render_test_utils.h"

using namespace osmag;        // Grid, Rasterizer, RenderInput, the cell values
using namespace osmag::test;  // the hand-made inputs and the reference helpers (render_test_utils.h)
// --------------------------------------------------------------------------------------------- passages
TEST(Rasterizer, PassageOpensExactlyItsSegment)
{
  for (double r : {0.05, 0.04, 0.1})
  {
    RenderInput in = twoRooms();
    in.passages.push_back(passage("d", Point(4, 1.0), Point(4, 1.9)));
    Rasterizer ras;
    const GridSpec g = specFor(in, r);
    const Grid grid = ras.render(in, g);
    EXPECT_TRUE(connected(grid, Point(2, 1.5), Point(6, 1.5))) << r;
    EXPECT_TRUE(connected(grid, Point(2, 1.5), Point(6, 1.5), false)) << "4-connected too, r " << r;
    // the cells of the wall x = 4 (centre within 0.05 of it)
    int opened = 0;
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i)
      {
        const double x = g.centreX(i), y = g.centreY(j);
        if (std::fabs(x - 4.0) > std::max(0.05, 0.5 * r) + 1e-9 || y < 0.1 || y > 2.9)
          continue;
        if (y >= 1.0 && y <= 1.9)
        {
          EXPECT_EQ(grid.at(i, j), kCellFree) << "r " << r << " y " << y;
          ++opened;
        }
        else
          EXPECT_EQ(grid.at(i, j), kCellLethal) << "r " << r << " y " << y;
      }
    EXPECT_GT(opened, 0);
    ASSERT_EQ(ras.carves().size(), 1u);
    EXPECT_TRUE(ras.carves()[0].left_reaches_area);
    EXPECT_TRUE(ras.carves()[0].right_reaches_area);
    EXPECT_LE(ras.carves()[0].depth_left, 0.6 + 1e-9);
  }
}

TEST(Rasterizer, PassageOpensOnlyTheWallItLiesOn)
{
  // corridor A below rooms B and C; the door A-B ends at the corner where the B/C wall meets the corridor wall
  for (double r : {0.05, 0.1, 0.2})
  {
    RenderInput in;
    in.areas.push_back(area("A", box(0, 0, 8, 2)));
    in.areas.push_back(area("B", box(0, 2, 4, 5)));
    in.areas.push_back(area("C", box(4, 2, 8, 5)));
    in.passages.push_back(passage("ab", Point(3.1, 2), Point(4.0, 2)));
    Rasterizer ras;
    const Grid grid = ras.render(in, specFor(in, r));
    const std::vector<int> l = freeComponents(grid, true);
    const int a = labelAt(grid, l, 4, 1), b = labelAt(grid, l, 2, 3.5), c = labelAt(grid, l, 6, 3.5);
    EXPECT_GE(a, 0);
    EXPECT_EQ(a, b) << "r " << r;
    EXPECT_NE(a, c) << "r " << r;
    EXPECT_NE(b, c) << "r " << r;
  }
}

TEST(Rasterizer, ClosedPassageBlocks)
{
  RenderInput in = twoRooms();
  in.passages.push_back(passage("d", Point(4, 1.0), Point(4, 1.9), true));
  Rasterizer ras;
  const GridSpec g = specFor(in);
  Grid grid = ras.render(in, g);
  EXPECT_FALSE(connected(grid, Point(2, 1.5), Point(6, 1.5)));
  EXPECT_EQ(cellAt(grid, 3.99, 1.45), kCellLethal);
  EXPECT_EQ(cellAt(grid, 4.01, 1.45), kCellLethal);
  // open it by name through setClosed
  EXPECT_EQ(in.setClosed({"nope"}), std::vector<std::string>{"nope"});
  EXPECT_FALSE(in.passages[0].closed);
  grid = ras.render(in, g);
  EXPECT_TRUE(connected(grid, Point(2, 1.5), Point(6, 1.5)));
  EXPECT_TRUE(in.setClosed({"name_d"}).empty());
  EXPECT_TRUE(in.passages[0].closed);
  grid = ras.render(in, g);
  EXPECT_FALSE(connected(grid, Point(2, 1.5), Point(6, 1.5)));
}

TEST(Rasterizer, ClosedPassageAcrossAGapStillBlocks)
{
  // a closed passage that does not lie on any wall (between two overlapping areas) is drawn as a wall
  RenderInput in;
  in.areas.push_back(area("A", box(0, 0, 4, 3)));
  in.areas.push_back(area("corridor", box(3, 1, 7, 2)));
  Rasterizer ras;
  Grid open_grid = ras.render(in, specFor(in));
  EXPECT_EQ(cellAt(open_grid, 5, 1.5), kCellFree);
  in.passages.push_back(passage("door", Point(5, 1), Point(5, 2), true));
  const Grid closed = ras.render(in, specFor(in));
  EXPECT_FALSE(connected(closed, Point(1, 1.5), Point(6.5, 1.5)));
}

TEST(Rasterizer, PassageBridgesADoubleWallGap)
{
  // A = [0,4]x[0,3], B = [b_x0,8]x[0,3]: unmapped wall between them; the passage lies on A's wall
  const auto apart = [](double b_x0) {
    RenderInput two;
    two.areas.push_back(area("A", box(0, 0, 4, 3)));
    two.areas.push_back(area("B", box(b_x0, 0, 8, 3)));
    return two;
  };
  RenderInput in = apart(4.3);  // 0.3 m
  Rasterizer ras;
  Grid grid = ras.render(in, specFor(in));
  EXPECT_FALSE(connected(grid, Point(2, 1.5), Point(6, 1.5)));
  EXPECT_EQ(cellAt(grid, 4.15, 1.5), kCellUnknown);
  in.passages.push_back(passage("d", Point(4, 1.0), Point(4, 1.9)));
  grid = ras.render(in, specFor(in));
  EXPECT_TRUE(connected(grid, Point(2, 1.5), Point(6, 1.5)));
  ASSERT_EQ(ras.carves().size(), 1u);
  // normal of a = (4, 1) -> b = (4, 1.9) is (-1, 0): "left" is A's side, "right" is B's (0.3 m away)
  EXPECT_TRUE(ras.carves()[0].left_reaches_area);
  EXPECT_TRUE(ras.carves()[0].right_reaches_area);
  EXPECT_GT(ras.carves()[0].depth_right, 0.3);
  EXPECT_EQ(cellAt(grid, 4.15, 1.5), kCellFree) << "the gap is opened";
  EXPECT_EQ(cellAt(grid, 4.15, 0.5), kCellUnknown) << "but only along the passage";
  // a gap wider than max_passage_depth stays shut
  RenderInput far = apart(5.0);
  far.passages.push_back(passage("d", Point(4, 1.0), Point(4, 1.9)));
  grid = ras.render(far, specFor(far));
  EXPECT_FALSE(connected(grid, Point(2, 1.5), Point(6, 1.5)));
  EXPECT_FALSE(ras.carves()[0].right_reaches_area);
}

TEST(Rasterizer, SlantedPassageConnects)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial)
  {
    const double d = -2.5 + 5.0 * U(rng);
    const double r = 0.03 + 0.12 * U(rng);
    RenderInput in = slantedPair(d);
    // a 1 m door in the middle of the shared edge
    const double L = std::hypot(d, 3.0);
    const double t0 = 0.5 - 0.5 / L, t1 = 0.5 + 0.5 / L;
    in.passages.push_back(passage("d", Point(4 + t0 * d, 3 * t0), Point(4 + t1 * d, 3 * t1)));
    Rasterizer ras;
    GridSpec g = specFor(in, r);
    g.origin_x += r * U(rng);
    const Grid grid = ras.render(in, g);
    EXPECT_TRUE(connected(grid, Point(2 + d / 2, 1.5), Point(6 + d / 2, 1.5))) << "trial " << trial;
  }
}
