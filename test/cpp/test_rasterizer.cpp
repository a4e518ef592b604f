// gtest of osmag::Rasterizer on hand-made inputs (no map file): the pixel convention, walls where walls are,
// disconnection without a passage, children's walls under a parent, windows, and the exact rules against a
// cell-by-cell reference (the passages: test_rasterizer_passages.cpp, the same binary).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/grid_io.h"
#include "render_test_utils.h"

using osmag::Grid;
using osmag::GridSpec;
using osmag::Point;
using osmag::Polygon;
using osmag::Rasterizer;
using osmag::RenderArea;
using osmag::RenderAreaKind;
using osmag::RenderInput;
using osmag::RenderOptions;
using osmag::RenderPassage;
using osmag::kCellFree;
using osmag::kCellLethal;
using osmag::kCellUnknown;
using osmag::test::freeComponents;
using osmag::test::labelAt;
using osmag::test::area;
using osmag::test::box;
using osmag::test::cellAt;
using osmag::test::connected;
using osmag::test::passage;
using osmag::test::slantedPair;
using osmag::test::specFor;
using osmag::test::twoRooms;


// ------------------------------------------------------------------------------------------- conventions
TEST(GridSpec, FitAlignsToResolutionAndCoversExtentWithPadding)
{
  osmag::Extent e;
  e.add(Point(1.01, -2.03));
  e.add(Point(7.49, 3.3));
  const GridSpec g = GridSpec::fit(e, 0.05, 0.5);
  EXPECT_NEAR(g.origin_x / 0.05, std::round(g.origin_x / 0.05), 1e-9);
  EXPECT_NEAR(g.origin_y / 0.05, std::round(g.origin_y / 0.05), 1e-9);
  EXPECT_LE(g.origin_x, 1.01 - 0.5 + 1e-9);
  EXPECT_LE(g.origin_y, -2.03 - 0.5 + 1e-9);
  EXPECT_GE(g.origin_x + g.width * 0.05, 7.49 + 0.5 - 1e-9);
  EXPECT_GE(g.origin_y + g.height * 0.05, 3.3 + 0.5 - 1e-9);
  EXPECT_LT(g.origin_x, 1.01 - 0.5 + 0.05 + 1e-9) << "no more than one cell of slack";
  EXPECT_THROW(GridSpec::fit(osmag::Extent(), 0.05, 0.5), std::invalid_argument);
  EXPECT_THROW(GridSpec::fit(e, 0.0, 0.5), std::invalid_argument);
}

TEST(GridSpec, CellCentresAndWorldToCell)
{
  GridSpec g;
  g.origin_x = -1.0;
  g.origin_y = 2.0;
  g.resolution = 0.1;
  g.width = 10;
  g.height = 5;
  EXPECT_DOUBLE_EQ(g.centreX(0), -0.95);
  EXPECT_DOUBLE_EQ(g.centreY(4), 2.45);
  int i, j;
  EXPECT_TRUE(g.worldToCell(-0.95, 2.05, &i, &j));
  EXPECT_EQ(i, 0);
  EXPECT_EQ(j, 0);
  EXPECT_TRUE(g.worldToCell(-0.0001, 2.4999, &i, &j));
  EXPECT_EQ(i, 9);
  EXPECT_EQ(j, 4);
  EXPECT_FALSE(g.worldToCell(0.0, 2.2, &i, &j)) << "x = origin + width * r is outside";
  EXPECT_FALSE(g.worldToCell(-1.2, 2.2, &i, &j));
}

TEST(Rasterizer, RowZeroIsSouthAndIndexIsRowMajor)
{
  // one room in the north-east quarter of the grid only
  RenderInput in;
  in.areas.push_back(area("NE", box(2, 2, 4, 4)));
  GridSpec g;
  g.origin_x = 0;
  g.origin_y = 0;
  g.resolution = 0.5;
  g.width = 8;
  g.height = 8;
  RenderOptions o;
  o.wall_thickness = 0.0;  // only the cells the outline touches
  Rasterizer r(o);
  Grid grid = r.render(in, g);
  ASSERT_EQ(grid.data.size(), 64u);
  // cell (5, 5), centre (2.75, 2.75): inside, not touching the outline
  EXPECT_EQ(grid.data[5 * 8 + 5], kCellFree);
  EXPECT_EQ(grid.at(5, 5), kCellFree);
  // cell (1, 1), centre (0.75, 0.75): south-west, outside
  EXPECT_EQ(grid.at(1, 1), kCellUnknown);
  // the outline x = 2 touches columns 3 and 4 (squares [1.5, 2] and [2, 2.5])
  EXPECT_EQ(grid.at(3, 5), kCellLethal);
  EXPECT_EQ(grid.at(4, 5), kCellLethal);
  EXPECT_EQ(grid.at(2, 5), kCellUnknown);
}

TEST(Rasterizer, OutsidePolicies)
{
  const RenderInput in = twoRooms();
  const GridSpec g = specFor(in);
  for (auto pol : {osmag::OutsidePolicy::Unknown, osmag::OutsidePolicy::Lethal, osmag::OutsidePolicy::Free})
  {
    RenderOptions o;
    o.outside = pol;
    Rasterizer r(o);
    const Grid grid = r.render(in, g);
    const int8_t want = pol == osmag::OutsidePolicy::Unknown  ? kCellUnknown
                        : pol == osmag::OutsidePolicy::Lethal ? kCellLethal
                                                              : kCellFree;
    EXPECT_EQ(cellAt(grid, -0.3, -0.3), want) << osmag::toString(pol);
    EXPECT_EQ(cellAt(grid, 2.0, 1.5), kCellFree);
    EXPECT_EQ(cellAt(grid, 4.0, 1.5), kCellLethal);
  }
  osmag::OutsidePolicy p;
  EXPECT_TRUE(osmag::parseOutsidePolicy("Lethal", &p));
  EXPECT_EQ(p, osmag::OutsidePolicy::Lethal);
  EXPECT_FALSE(osmag::parseOutsidePolicy("wall", &p));
}

// ------------------------------------------------------------------------------------------------ walls
TEST(Rasterizer, WallCellsWhereWallsAre)
{
  const RenderInput in = twoRooms();
  const GridSpec g = specFor(in);  // walls on cell boundaries: exactly two cells (0.10 m) thick
  Rasterizer r;
  const Grid grid = r.render(in, g);
  const double h = 0.05;
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i)
    {
      const double x = g.centreX(i), y = g.centreY(j);
      const bool in_a = x > 0 && x < 4 && y > 0 && y < 3;
      const bool in_b = x > 4 && x < 8 && y > 0 && y < 3;
      // distance to the outlines (x = 0, 4, 8 for y in [0, 3]; y = 0, 3 for x in [0, 8])
      auto segd = [](double px, double py, double ax, double ay, double bx, double by) {
        return osmag::test::refSegDist(Point(px, py), Point(ax, ay), Point(bx, by));
      };
      double d = 1e9;
      for (double wx : {0.0, 4.0, 8.0})
        d = std::min(d, segd(x, y, wx, 0, wx, 3));
      for (double wy : {0.0, 3.0})
        d = std::min(d, segd(x, y, 0, wy, 8, wy));
      const int8_t v = grid.at(i, j);
      if (d < h - 1e-6)
        EXPECT_EQ(v, kCellLethal) << "cell " << i << "," << j;
      else if (d > h + 1e-6)
        EXPECT_EQ(v, (in_a || in_b) ? kCellFree : kCellUnknown) << "cell " << i << "," << j;
    }
  const osmag::GridStats st = osmag::countCells(grid);
  // outline length 2 * 8 + 3 * 3 = 25 m, 2 cells thick, plus the corner cells
  EXPECT_NEAR(static_cast<double>(st.lethal), 25.0 / 0.05 * 2, 40.0);
}

TEST(Rasterizer, RoomsWithoutPassageAreDisconnected)
{
  for (double r : {0.05, 0.1, 0.2, 0.37})
  {
    const RenderInput in = twoRooms();
    Rasterizer ras;
    const Grid grid = ras.render(in, specFor(in, r));
    EXPECT_FALSE(connected(grid, Point(2, 1.5), Point(6, 1.5))) << "r " << r;
    EXPECT_EQ(cellAt(grid, 2, 1.5), kCellFree);
    EXPECT_EQ(cellAt(grid, 6, 1.5), kCellFree);
  }
}

TEST(Rasterizer, ThinWallsAtCoarseResolutionStay4Connected)
{
  // wall thickness 0: only the supercover; a slanted shared wall must still separate the rooms (8-connected)
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial)
  {
    const double d = -3.0 + 6.0 * U(rng);
    const double r = 0.03 + 0.3 * U(rng);
    RenderInput in = slantedPair(d);
    RenderOptions o;
    o.wall_thickness = U(rng) < 0.5 ? 0.0 : 0.1;
    Rasterizer ras(o);
    GridSpec g = specFor(in, r);
    g.origin_x += r * U(rng);
    g.origin_y += r * U(rng);
    const Grid grid = ras.render(in, g);
    const std::vector<int> l = freeComponents(grid, true);
    // every free cell whose centre is in A has a label different from every free cell in B
    std::vector<bool> in_a(grid.data.size()), in_b(grid.data.size());
    std::vector<char> seen_a(grid.data.size() + 1, 0);
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i)
      {
        const std::size_t k = static_cast<std::size_t>(j) * g.width + i;
        if (l[k] < 0)
          continue;
        const Point c(g.centreX(i), g.centreY(j));
        if (osmag::test::refInPolygon(c, in.areas[0].polygon))
          seen_a[l[k]] = 1;
      }
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i)
      {
        const std::size_t k = static_cast<std::size_t>(j) * g.width + i;
        if (l[k] < 0)
          continue;
        const Point c(g.centreX(i), g.centreY(j));
        if (osmag::test::refInPolygon(c, in.areas[1].polygon))
          ASSERT_FALSE(seen_a[l[k]]) << "trial " << trial << " d " << d << " r " << r;
      }
  }
}

TEST(Rasterizer, ExactRulesAgainstCellByCellReference)
{
  // random star polygons, no passages: lethal iff a centre within h of an edge or a square touching an edge;
  // else free iff the centre is inside (pointInPolygon); else unknown
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::size_t checked = 0;
  for (int trial = 0; trial < 60; ++trial)
  {
    RenderInput in;
    const int n_polys = 1 + static_cast<int>(U(rng) * 3);
    for (int k = 0; k < n_polys; ++k)
    {
      const int n = 3 + static_cast<int>(U(rng) * 10);
      const double cx = 5 * U(rng), cy = 5 * U(rng);
      Polygon poly;
      for (int v = 0; v < n; ++v)
      {
        const double ang = 2 * M_PI * (v + 0.8 * U(rng)) / n;
        const double rad = 0.5 + 3 * U(rng);
        poly.emplace_back(cx + rad * std::cos(ang), cy + rad * std::sin(ang));
      }
      in.areas.push_back(area("P" + std::to_string(k), poly));
    }
    RenderOptions o;
    o.wall_thickness = 0.3 * U(rng);
    const double h = 0.5 * o.wall_thickness;
    Rasterizer ras(o);
    GridSpec g = specFor(in, 0.02 + 0.2 * U(rng));
    g.origin_x += 0.013;
    const Grid grid = ras.render(in, g);
    const double rr = g.resolution;
    for (int j = 0; j < g.height; ++j)
      for (int i = 0; i < g.width; ++i)
      {
        const Point c(g.centreX(i), g.centreY(j));
        const double x0 = g.origin_x + i * rr, y0 = g.origin_y + j * rr;
        bool wall = false, near_boundary = false, inside = false;
        for (const RenderArea& a : in.areas)
        {
          inside = inside || osmag::test::refInPolygon(c, a.polygon);
          for (std::size_t v = 0; v < a.polygon.size(); ++v)
          {
            const Point& p = a.polygon[v];
            const Point& q = a.polygon[(v + 1) % a.polygon.size()];
            const double d = osmag::test::refSegDist(c, p, q);
            wall = wall || d <= h || osmag::test::refSegTouchesBox(p, q, x0, y0, x0 + rr, y0 + rr);
            near_boundary = near_boundary || std::fabs(d - h) < 1e-7 ||
                            osmag::test::refSegTouchesBox(p, q, x0 - 1e-7, y0 - 1e-7, x0 + rr + 1e-7,
                                                          y0 + rr + 1e-7) !=
                                osmag::test::refSegTouchesBox(p, q, x0 + 1e-7, y0 + 1e-7, x0 + rr - 1e-7,
                                                              y0 + rr - 1e-7);
          }
        }
        if (near_boundary)
          continue;  // a float tie: either answer is right
        const int8_t want = wall ? kCellLethal : inside ? kCellFree : kCellUnknown;
        ASSERT_EQ(grid.at(i, j), want) << "trial " << trial << " cell " << i << "," << j;
        ++checked;
      }
  }
  EXPECT_GT(checked, 100000u);
}

// ------------------------------------------------------------------------------------------- hierarchy
TEST(Rasterizer, ChildWallsSurviveTheParentOutline)
{
  // the authors' renderer fills parents after children and loses the interior walls: here the order is irrelevant
  RenderInput children_first = twoRooms();
  children_first.areas.push_back(area("floor", box(0, 0, 8, 3), RenderAreaKind::Structure));
  children_first.areas.push_back(area("building", box(-0.0, -0.0, 8, 3), RenderAreaKind::Structure));
  RenderInput parents_first;
  parents_first.areas.push_back(children_first.areas[3]);
  parents_first.areas.push_back(children_first.areas[2]);
  parents_first.areas.push_back(children_first.areas[0]);
  parents_first.areas.push_back(children_first.areas[1]);
  Rasterizer ras;
  const GridSpec g = specFor(children_first);
  const Grid a = ras.render(children_first, g);
  const Grid b = ras.render(parents_first, g);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(cellAt(a, 3.99, 1.5), kCellLethal);
  EXPECT_EQ(cellAt(a, 4.01, 1.5), kCellLethal);
  EXPECT_FALSE(connected(a, Point(2, 1.5), Point(6, 1.5)));
}

TEST(Rasterizer, RoomInsideAFloorWithAnUnmappedCorridor)
{
  // a floor structure whose corridor is not an area of its own; the room's door opens onto the floor's space
  RenderInput in;
  in.areas.push_back(area("floor", box(0, 0, 10, 6), RenderAreaKind::Structure));
  in.areas.push_back(area("room", box(1, 3, 5, 6)));
  in.areas.push_back(area("other", box(5, 3, 9, 6)));
  Rasterizer ras;
  Grid grid = ras.render(in, specFor(in));
  EXPECT_FALSE(connected(grid, Point(3, 4.5), Point(5, 1.5)));
  in.passages.push_back(passage("door", Point(2, 3), Point(3, 3)));
  grid = ras.render(in, specFor(in));
  EXPECT_TRUE(connected(grid, Point(3, 4.5), Point(5, 1.5)));
  EXPECT_FALSE(connected(grid, Point(3, 4.5), Point(7, 4.5)));
}

// ------------------------------------------------------------------------------------------- furniture
TEST(Rasterizer, FurnitureLethalOrIgnored)
{
  RenderInput in = twoRooms();
  osmag::RenderFurniture table;
  table.id = "t";
  table.polygon = box(1, 1, 2, 2);
  in.furniture.push_back(table);
  osmag::RenderFurniture rod;
  rod.id = "rod";
  rod.closed_ring = false;
  rod.polygon = Polygon{Point(5, 0.5), Point(7, 0.5)};
  in.furniture.push_back(rod);
  RenderOptions o;
  Rasterizer ras(o);
  Grid grid = ras.render(in, specFor(in));
  EXPECT_EQ(cellAt(grid, 1.5, 1.5), kCellLethal);
  EXPECT_EQ(cellAt(grid, 6.0, 0.51), kCellLethal);
  EXPECT_EQ(cellAt(grid, 6.0, 0.8), kCellFree);
  o.furniture_lethal = false;
  ras.setOptions(o);
  grid = ras.render(in, specFor(in));
  EXPECT_EQ(cellAt(grid, 1.5, 1.5), kCellFree);
  EXPECT_EQ(cellAt(grid, 6.0, 0.51), kCellFree);
}

// ------------------------------------------------------------------------------------- windows, frames
TEST(Rasterizer, WindowEqualsCropOfFullRender)
{
  RenderInput in = twoRooms();
  in.passages.push_back(passage("d", Point(4, 1.0), Point(4, 1.9)));
  in.passages.push_back(passage("closed", Point(6, 3), Point(7, 3), true));
  osmag::RenderFurniture table;
  table.polygon = box(1.22, 1.13, 2.01, 2.07);
  in.furniture.push_back(table);
  Rasterizer ras;
  const GridSpec full = specFor(in);
  const Grid all = ras.render(in, full);
  for (int ox : {0, 17, 80, 150})
    for (int oy : {0, 9, 40})
    {
      GridSpec w;
      w.resolution = full.resolution;
      w.origin_x = full.origin_x + ox * full.resolution;
      w.origin_y = full.origin_y + oy * full.resolution;
      w.width = 40;
      w.height = 30;
      const Grid win = ras.render(in, w);
      for (int j = 0; j < w.height; ++j)
        for (int i = 0; i < w.width; ++i)
        {
          const int fi = i + ox, fj = j + oy;
          if (fi >= full.width || fj >= full.height)
            continue;
          ASSERT_EQ(win.at(i, j), all.at(fi, fj)) << "window " << ox << "," << oy << " cell " << i << "," << j;
        }
    }
}

TEST(Rasterizer, ReRenderingTheSameSizeAllocatesNothing)
{
  RenderInput in = twoRooms();
  in.passages.push_back(passage("d", Point(4, 1.0), Point(4, 1.9)));
  Rasterizer ras;
  const GridSpec g = specFor(in);
  Grid grid;
  ras.render(in, g, &grid);
  const int8_t* data = grid.data.data();
  const std::size_t cap = grid.data.capacity();
  for (int k = 0; k < 5; ++k)
  {
    in.passages[0].closed = (k % 2) == 0;
    ras.render(in, g, &grid);
    EXPECT_EQ(grid.data.data(), data);
    EXPECT_EQ(grid.data.capacity(), cap);
  }
}

TEST(Rasterizer, MaxCellsAndBadSpecsAreRefused)
{
  RenderInput in = twoRooms();
  RenderOptions o;
  o.max_cells = 1000;
  Rasterizer ras(o);
  EXPECT_THROW(ras.render(in, specFor(in)), std::length_error);
  GridSpec bad = specFor(in);
  bad.resolution = 0.0;
  EXPECT_THROW(Rasterizer().render(in, bad), std::invalid_argument);
  bad = specFor(in);
  bad.width = -3;
  EXPECT_THROW(Rasterizer().render(in, bad), std::invalid_argument);
  // an empty input renders to the outside value
  Grid g = Rasterizer().render(RenderInput(), specFor(in));
  EXPECT_EQ(osmag::countCells(g).unknown, g.data.size());
}

TEST(Transform2D, InverseAndCompose)
{
  const osmag::Transform2D t(1.5, -2.0, 0.3, 1.2);
  const Point p(3.0, 4.0);
  const Point q = t.apply(p);
  const Point back = t.inverse().apply(q);
  EXPECT_NEAR(back.x, p.x, 1e-12);
  EXPECT_NEAR(back.y, p.y, 1e-12);
  const osmag::Transform2D id = t.compose(t.inverse());
  EXPECT_TRUE(id.isIdentity(1e-12));
  // same convention as src/osmag_llm/align.py: p_osmag = s R p_map + t
  const osmag::Transform2D r90(1.0, 0.0, M_PI / 2);
  EXPECT_NEAR(r90.apply(Point(1, 0)).x, 1.0, 1e-12);
  EXPECT_NEAR(r90.apply(Point(1, 0)).y, 1.0, 1e-12);
}

TEST(Rasterizer, TransformedInputRendersInTheTargetFrame)
{
  // the costmap layer renders osmag geometry in the costmap's frame: rotate the two rooms by 90 degrees
  RenderInput in = twoRooms();
  in.passages.push_back(passage("d", Point(4, 1.0), Point(4, 1.9)));
  const osmag::Transform2D osmag_to_map = osmag::Transform2D(0.0, 0.0, 0.0).compose(
      osmag::Transform2D(10.0, 0.0, M_PI / 2));  // (x, y) -> (10 - y, x)
  in.transform(osmag_to_map);
  Rasterizer ras;
  const Grid grid = ras.render(in, specFor(in));
  // room A centre (2, 1.5) -> (8.5, 2); room B centre (6, 1.5) -> (8.5, 6); the wall x = 4 -> y = 4
  EXPECT_EQ(cellAt(grid, 8.5, 2), kCellFree);
  EXPECT_EQ(cellAt(grid, 9.5, 4.0), kCellLethal);
  EXPECT_TRUE(connected(grid, Point(8.5, 2), Point(8.5, 6)));
}

// ---------------------------------------------------------------------------------------------- grid io
TEST(GridIo, MapServerFilesRoundTripNorthUp)
{
  RenderInput in = twoRooms();
  in.passages.push_back(passage("d", Point(4, 1.0), Point(4, 1.9)));
  Rasterizer ras;
  const Grid grid = ras.render(in, specFor(in, 0.1));
  const std::string prefix = ::testing::TempDir() + "osmag_test_render_io";
  const osmag::MapServerFiles f = osmag::writeMapServer(grid, prefix);
  const Grid back = osmag::readMapServer(f.yaml);
  EXPECT_EQ(back.spec.width, grid.spec.width);
  EXPECT_EQ(back.spec.height, grid.spec.height);
  EXPECT_NEAR(back.spec.origin_x, grid.spec.origin_x, 1e-9);
  EXPECT_NEAR(back.spec.origin_y, grid.spec.origin_y, 1e-9);
  EXPECT_DOUBLE_EQ(back.spec.resolution, grid.spec.resolution);
  EXPECT_EQ(back.data, grid.data);
  // the first pixel row of the PGM is the north edge (max y): here the padding, unknown (205)
  std::FILE* fp = std::fopen(f.pgm.c_str(), "rb");
  ASSERT_TRUE(fp);
  std::string header;
  int newlines = 0, ch;
  while (newlines < 4 && (ch = std::fgetc(fp)) != EOF)
    newlines += ch == '\n';
  std::vector<unsigned char> row(static_cast<std::size_t>(grid.spec.width));
  ASSERT_EQ(std::fread(row.data(), 1, row.size(), fp), row.size());
  std::fclose(fp);
  EXPECT_EQ(row[row.size() / 2], 205);
  EXPECT_EQ(osmag::pgmValue(kCellFree), 254);
  EXPECT_EQ(osmag::pgmValue(kCellLethal), 0);
  EXPECT_EQ(osmag::pgmValue(kCellUnknown), 205);
  osmag::writePng(grid, prefix + ".png");
  std::remove(f.pgm.c_str());
  std::remove(f.yaml.c_str());
  std::remove((prefix + ".png").c_str());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
