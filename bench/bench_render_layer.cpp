// osmag_bench_render_layer: OsmagLayer in a LayeredCostmap (no move_base), per map given (on --level, default the
// map's first level; a map without that level is reported and skipped, exit status 1): time of the first render
// (initialize + first updateMap), of updateBounds + updateCosts of a 4 x 4 m
// window and of the full grid (median of --repeat cycles), and the layer's buffers (its costmap_2d grid + the render
// grid, 2 bytes per cell).  Needs a ROS master (bench/bench_render_layer.sh starts one).
//
//   osmag_bench_render_layer [--repeat 200] [--level L] MAP...
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <boost/make_shared.hpp>
#include <costmap_2d/layered_costmap.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>

#include "osmag_llm/map/loader.h"
#include "osmag_llm/osmag_layer.h"
#include "osmag_llm/render/render_map.h"
#include "osmag_llm/ros/map_helpers.h"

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
double rssMb()
{
  rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}
std::string stem(const std::string& path)
{
  std::string b = path.substr(path.find_last_of('/') + 1);
  return b.substr(0, b.find_last_of('.'));
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "osmag_bench_render_layer", ros::init_options::AnonymousName);
  int repeat = 200;
  std::string want_level;  // "" = each map's first level
  std::vector<std::string> maps;
  for (int k = 1; k < argc; ++k)
  {
    const std::string a = argv[k];
    if (a == "--repeat" && k + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++k]));
    else if (a == "--level" && k + 1 < argc)
      want_level = argv[++k];
    else if (a == "--help" || a == "-h" || (!a.empty() && a[0] == '-'))
    {
      std::fprintf(a == "--help" || a == "-h" ? stdout : stderr,
                   "usage: osmag_bench_render_layer [--repeat N] [--level L] MAP...\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
    else
      maps.push_back(a);
  }
  int skipped = 0;
  tf2_ros::Buffer tf(ros::Duration(10.0));
  std::printf("| map | level | costmap (cells) | res m | first render ms | "
              "4x4 m window: updateBounds + updateCosts ms | full grid updateCosts ms | layer buffers MB |\n"
              "|---|---|---|---|---|---|---|---|\n");
  int n = 0;
  for (const std::string& path : maps)
  {
    const osmag::Map m = osmag::loadMap(path);
    const std::vector<std::string> levels = m.levels();
    const std::string level = !want_level.empty() ? osmag::ros_helpers::matchLevel(m, want_level)
                              : levels.empty()      ? std::string()
                                                    : levels.front();
    if (level.empty())
    {
      std::string have;
      for (const std::string& l : levels)
        have += (have.empty() ? "" : ", ") + l;
      std::fprintf(stderr, "osmag_bench_render_layer: %s: no level %s (levels: %s): skipped\n", path.c_str(),
                   want_level.empty() ? "at all" : want_level.c_str(), have.empty() ? "none" : have.c_str());
      ++skipped;
      continue;
    }
    const osmag::Extent e = osmag::mapExtent(m);
    double r = 0.05;
    while ((e.width() + 1.0) * (e.height() + 1.0) / (r * r) > 3e7)
      r *= 2.0;
    const std::string name = "bench" + std::to_string(n++);
    ros::NodeHandle nh("~/" + name);
    nh.setParam("osmag_file", path);
    nh.setParam("level", level);
    nh.setParam("resolution", r);
    nh.setParam("closed_passages_topic", std::string(""));
    XmlRpc::XmlRpcValue t;
    t["x"] = 0.0;
    t["y"] = 0.0;
    t["yaw"] = 0.0;
    nh.setParam("map_to_osmag", t);
    costmap_2d::LayeredCostmap lc("map", false, true);
    lc.resizeMap(10, 10, r, 0.0, 0.0);
    auto layer = boost::make_shared<osmag_llm::OsmagLayer>();
    const auto t0 = Clock::now();
    lc.addPlugin(layer);
    layer->initialize(&lc, name, &tf);
    lc.updateMap(0, 0, 0);
    const double first = ms(t0, Clock::now());
    costmap_2d::Costmap2D& c = *lc.getCostmap();
    const int w = static_cast<int>(c.getSizeInCellsX()), h = static_cast<int>(c.getSizeInCellsY());
    const int win = std::min(std::min(w, h), static_cast<int>(std::round(4.0 / r)));
    std::vector<double> tw, tf_;
    double b[4];
    for (int k = 0; k < repeat; ++k)
    {
      const auto a = Clock::now();
      b[0] = b[1] = 1e30;
      b[2] = b[3] = -1e30;
      layer->updateBounds(0, 0, 0, &b[0], &b[1], &b[2], &b[3]);
      layer->updateCosts(c, (w - win) / 2, (h - win) / 2, (w - win) / 2 + win, (h - win) / 2 + win);
      tw.push_back(ms(a, Clock::now()));
    }
    for (int k = 0; k < std::max(1, repeat / 10); ++k)
    {
      const auto a = Clock::now();
      layer->updateCosts(c, 0, 0, w, h);
      tf_.push_back(ms(a, Clock::now()));
    }
    std::printf("| %s | %s | %dx%d (%d) | %.2f | %.1f | %.4f | %.3f | %.1f |\n", stem(path).c_str(), level.c_str(), w,
                h, w * h, r, first, median(tw), median(tf_), 2.0 * w * h / (1024.0 * 1024.0));
  }
  std::printf("\nlayer buffers: its own costmap_2d grid (1 byte per cell) + the render grid it reuses (1 byte per "
              "cell); peak RSS of this process %.1f MB\n", rssMb());
  return skipped ? 1 : 0;
}
