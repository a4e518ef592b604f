// osmag_bench_render: in-process timings of the rasterizer (bench/bench_render.sh runs it, with whole-process
// timings of osmag_render).  For every map given: parse (osmag::loadMap) and, per level, render at the resolution
// (median of --repeat runs, after one warm-up), the same level rendered in a 4 x 4 m window, and the area fill
// compared with OpenCV's cv::fillPoly (8 bits of sub-pixel shift, pixel centres at integer coordinates): time and
// number of cells where fillPoly disagrees with the exact centre rule.  Peak RSS at the end.
//
//   osmag_bench_render [--resolution 0.05] [--repeat 20] MAP...
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "osmag_llm/map/geometry.h"
#include "osmag_llm/map/loader.h"
#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/render_map.h"

namespace
{
using Clock = std::chrono::steady_clock;

double ms(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

template <typename F>
double timeMedian(int repeat, F&& f)
{
  f();  // warm-up
  std::vector<double> t;
  for (int k = 0; k < repeat; ++k)
  {
    const auto a = Clock::now();
    f();
    t.push_back(ms(a, Clock::now()));
  }
  return median(t);
}

std::string stem(const std::string& path)
{
  std::string b = path.substr(path.find_last_of('/') + 1);
  return b.substr(0, b.find_last_of('.'));
}
}  // namespace

int main(int argc, char** argv)
{
  double resolution = 0.05;
  int repeat = 20;
  std::vector<std::string> maps;
  for (int k = 1; k < argc; ++k)
  {
    const std::string a = argv[k];
    if (a == "--resolution" && k + 1 < argc)
      resolution = std::atof(argv[++k]);
    else if (a == "--repeat" && k + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++k]));
    else
      maps.push_back(a);
  }
  if (maps.empty())
  {
    std::fprintf(stderr, "usage: osmag_bench_render [--resolution R] [--repeat N] MAP...\n");
    return 2;
  }
  std::printf("| map | areas | level | grid (cells) | res m | parse ms | render ms | 4x4 m window ms | "
              "areas-only ms (ours, fill + outline / cv::fillPoly, fill) | "
              "cells where fillPoly breaks the centre rule |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const std::string& path : maps)
  {
    osmag::Map m;
    const double parse = timeMedian(std::min(repeat, 10), [&]() { m = osmag::loadMap(path); });
    const osmag::Extent e = osmag::mapExtent(m);
    double r = resolution;
    while ((e.width() + 1.0) * (e.height() + 1.0) / (r * r) > 3e7)
      r *= 2.0;  // cad_small.osm is not to scale
    osmag::Rasterizer ras;
    osmag::Grid grid;
    for (const std::string& level : m.levels())
    {
      const osmag::RenderInput in = osmag::fromMap(m, level);
      const osmag::GridSpec spec = osmag::GridSpec::fit(e, r, 0.5);
      const double render = timeMedian(repeat, [&]() { ras.render(in, spec, &grid); });
      // a 4 x 4 m window around the middle of the level
      osmag::GridSpec win = spec;
      const int wc = static_cast<int>(std::round(4.0 / r));
      win.width = std::min(wc, spec.width);
      win.height = std::min(wc, spec.height);
      win.origin_x = spec.origin_x + ((spec.width - win.width) / 2) * r;
      win.origin_y = spec.origin_y + ((spec.height - win.height) / 2) * r;
      osmag::Grid wgrid;
      const double window = timeMedian(repeat, [&]() { ras.render(in, win, &wgrid); });

      // area fill: our areas-only pass (fill + the 4-connected outline core, wall_thickness 0) vs cv::fillPoly
      osmag::RenderOptions fill_only;
      fill_only.wall_thickness = 0.0;
      osmag::RenderInput areas_only;
      areas_only.areas = in.areas;
      osmag::Grid ours;
      osmag::Rasterizer fr(fill_only);
      const double fill_ours = timeMedian(repeat, [&]() { fr.render(areas_only, spec, &ours); });
      cv::Mat cvm(spec.height, spec.width, CV_8UC1);
      const int shift = 8;
      const double scale = (1 << shift) / r;
      std::vector<std::vector<cv::Point>> polys;
      for (const osmag::RenderArea& a : in.areas)
      {
        std::vector<cv::Point> pts;
        for (const osmag::Point& p : a.polygon)
          pts.emplace_back(static_cast<int>(std::lround((p.x - spec.origin_x) * scale - 0.5 * (1 << shift))),
                           static_cast<int>(std::lround((p.y - spec.origin_y) * scale - 0.5 * (1 << shift))));
        polys.push_back(pts);
      }
      const double fill_cv = timeMedian(repeat, [&]() {
        cvm.setTo(0);
        for (const auto& pts : polys)
        {
          const cv::Point* pp = pts.data();
          const int n = static_cast<int>(pts.size());
          cv::fillPoly(cvm, &pp, &n, 1, cv::Scalar(1), cv::LINE_8, shift);
        }
      });
      // compare with the exact rule (the cell centre inside an area, osmag::pointInPolygon), which our fill follows
      // bit for bit (test_rasterizer.cpp ExactRulesAgainstCellByCellReference)
      std::size_t differ = 0;
      for (int j = 0; j < spec.height; ++j)
        for (int i = 0; i < spec.width; ++i)
        {
          const osmag::Point c(spec.centreX(i), spec.centreY(j));
          bool inside = false;
          for (const osmag::RenderArea& a : in.areas)
            if (osmag::pointInPolygon(c, a.polygon))
            {
              inside = true;
              break;
            }
          differ += inside != (cvm.at<uint8_t>(j, i) != 0);
        }
      std::printf("| %s | %zu | %s | %dx%d (%zu) | %.2f | %.1f | %.2f | %.3f | %.2f / %.2f | %zu |\n",
                  stem(path).c_str(), m.areas().size(), level.c_str(), spec.width, spec.height, spec.size(), r, parse,
                  render, window, fill_ours, fill_cv, differ);
    }
  }
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  std::printf("\npeak RSS %.1f MB\n", ru.ru_maxrss / 1024.0);
  return 0;
}
