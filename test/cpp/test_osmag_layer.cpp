// gtest (under rostest: it needs a master for parameters and topics) of osmag_llm::OsmagLayer inside a
// costmap_2d::LayeredCostmap, without move_base: sizing the costmap to the osmAG extent, bounds only after a change,
// updateCosts writing the whole window (walls stay after another layer's bounds), true overwrite vs maximum, level
// and door topics, overlay on a master of another size, a rotated map -> osmag transform, rolling windows, reload
// of a bad file, and no allocation per update cycle (with the timings of updateCosts).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include <boost/make_shared.hpp>
#include <costmap_2d/cost_values.h>
#include <costmap_2d/costmap_layer.h>
#include <costmap_2d/layered_costmap.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>

#include "osmag_llm/ClosedPassages.h"
#include "osmag_llm/map/loader.h"
#include "osmag_llm/osmag_layer.h"
#include "osmag_llm/rasterizer.h"
#include "osmag_llm/render/render_map.h"

// ------------------------------------------- allocation counter (per thread: roscpp's own threads allocate too)
static thread_local long g_allocations = 0;
void* operator new(std::size_t n)
{
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1))
    return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept
{
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept
{
  std::free(p);
}
void* operator new[](std::size_t n)
{
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1))
    return p;
  throw std::bad_alloc();
}
void operator delete[](void* p) noexcept
{
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept
{
  std::free(p);
}

namespace
{
using costmap_2d::FREE_SPACE;
using costmap_2d::LETHAL_OBSTACLE;
using costmap_2d::NO_INFORMATION;

tf2_ros::Buffer* g_tf = nullptr;

/// A layer in front of / behind OsmagLayer: every cycle it reports a fixed box as bounds and marks one cell lethal
/// with max, like an obstacle layer seeing an obstacle (and clearing everything else it reports).
class MarkerLayer : public costmap_2d::CostmapLayer
{
public:
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0, mark_x = 0, mark_y = 0;
  bool overwrite_free = false;  // write FREE over its whole box (a layer that would clear walls if it ran last)
  void onInitialize() override
  {
    current_ = true;
    enabled_ = true;  // Layer() starts disabled; real layers read `enabled`
  }
  void matchSize() override { CostmapLayer::matchSize(); }
  void updateBounds(double, double, double, double* min_x, double* min_y, double* max_x, double* max_y) override
  {
    *min_x = std::min(*min_x, x0);
    *min_y = std::min(*min_y, y0);
    *max_x = std::max(*max_x, x1);
    *max_y = std::max(*max_y, y1);
  }
  void updateCosts(costmap_2d::Costmap2D& master, int min_i, int min_j, int max_i, int max_j) override
  {
    if (overwrite_free)
      for (int j = min_j; j < max_j; ++j)
        for (int i = min_i; i < max_i; ++i)
          master.setCost(i, j, FREE_SPACE);
    unsigned int mx, my;
    if (master.worldToMap(mark_x, mark_y, mx, my))
      master.setCost(mx, my, LETHAL_OBSTACLE);
  }
};

std::string demoMap()
{
  return OSMAG_DEMO_MAP;
}

void setLayerParams(const std::string& name, const std::string& level = "1", bool size_costmap = true)
{
  ros::NodeHandle nh("~/" + name);
  nh.setParam("osmag_file", demoMap());
  if (!level.empty())
    nh.setParam("level", level);
  nh.setParam("size_costmap", size_costmap);
  nh.setParam("closed_passages_topic", std::string(""));
  XmlRpc::XmlRpcValue t;
  t["x"] = 0.0;
  t["y"] = 0.0;
  t["yaw"] = 0.0;
  nh.setParam("map_to_osmag", t);
}

struct Rig
{
  costmap_2d::LayeredCostmap lc;
  boost::shared_ptr<osmag_llm::OsmagLayer> layer;
  explicit Rig(const std::string& name, bool rolling = false) : lc("map", rolling, true)
  {
    layer = boost::make_shared<osmag_llm::OsmagLayer>();
  }
  void init(const std::string& name)
  {
    lc.addPlugin(layer);
    layer->initialize(&lc, name, g_tf);
  }
  costmap_2d::Costmap2D& master() { return *lc.getCostmap(); }
};

osmag::GridSpec specOf(const costmap_2d::Costmap2D& c)
{
  osmag::GridSpec s;
  s.origin_x = c.getOriginX();
  s.origin_y = c.getOriginY();
  s.resolution = c.getResolution();
  s.width = static_cast<int>(c.getSizeInCellsX());
  s.height = static_cast<int>(c.getSizeInCellsY());
  return s;
}

unsigned char costOf(int8_t v)
{
  return v == osmag::kCellLethal ? LETHAL_OBSTACLE : v == osmag::kCellFree ? FREE_SPACE : NO_INFORMATION;
}

/// The costmap equals the rasterizer's render of `level` (transformed by osmag_to_map) over the costmap's grid.
::testing::AssertionResult equalsRender(const costmap_2d::Costmap2D& c, const std::string& level,
                                        const std::vector<std::string>& closed = {},
                                        const osmag::Transform2D& osmag_to_map = osmag::Transform2D())
{
  const osmag::Map m = osmag::loadMap(demoMap());
  osmag::MapRenderOptions mo;
  mo.closed_passages = closed;
  osmag::RenderInput in = osmag::fromMap(m, level, mo);
  in.transform(osmag_to_map);
  osmag::Rasterizer ras;
  const osmag::Grid g = ras.render(in, specOf(c));
  std::size_t differ = 0, first = 0;
  for (std::size_t k = 0; k < g.data.size(); ++k)
  {
    const unsigned int i = static_cast<unsigned int>(k % g.spec.width), j = static_cast<unsigned int>(k / g.spec.width);
    if (c.getCost(i, j) != costOf(g.data[k]))
    {
      if (!differ)
        first = k;
      ++differ;
    }
  }
  if (differ == 0)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << differ << " cells differ from the render of level " << level
                                       << ", first at index " << first;
}

unsigned char costAt(const costmap_2d::Costmap2D& c, double x, double y)
{
  unsigned int mx, my;
  EXPECT_TRUE(c.worldToMap(x, y, mx, my)) << x << "," << y;
  return c.getCost(mx, my);
}

void spinFor(double seconds)
{
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::WallTime::now() < end)
  {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
}
}  // namespace

TEST(OsmagLayer, SizesTheCostmapToTheOsmagExtent)
{
  setLayerParams("size");
  Rig s("size");
  s.lc.resizeMap(10, 10, 0.05, 0.0, 0.0);
  s.init("size");
  const osmag::Map m = osmag::loadMap(demoMap());
  const osmag::GridSpec want = osmag::GridSpec::fit(osmag::mapExtent(m), 0.05, 0.5);
  EXPECT_EQ(s.master().getSizeInCellsX(), static_cast<unsigned int>(want.width));
  EXPECT_EQ(s.master().getSizeInCellsY(), static_cast<unsigned int>(want.height));
  EXPECT_DOUBLE_EQ(s.master().getOriginX(), want.origin_x);
  EXPECT_DOUBLE_EQ(s.master().getOriginY(), want.origin_y);
  EXPECT_TRUE(s.lc.isSizeLocked());
  s.lc.updateMap(10.0, 10.0, 0.0);
  EXPECT_TRUE(equalsRender(s.master(), "1"));
  EXPECT_TRUE(s.layer->isCurrent());
  EXPECT_EQ(costAt(s.master(), 6.0, 6.0), FREE_SPACE) << "lobby";
  EXPECT_EQ(costAt(s.master(), 11.0, 6.0), LETHAL_OBSTACLE) << "lobby / copy room wall";
  EXPECT_EQ(costAt(s.master(), 25.0, 0.0), NO_INFORMATION) << "outside";
}

TEST(OsmagLayer, BoundsGrowOnlyOnTheFirstRunAndAfterAChange)
{
  setLayerParams("bounds");
  Rig s("bounds");
  s.init("bounds");
  auto bounds = [&s](double* b) {
    b[0] = b[1] = 1e30;
    b[2] = b[3] = -1e30;
    s.layer->updateBounds(0, 0, 0, &b[0], &b[1], &b[2], &b[3]);
  };
  double b[4];
  bounds(b);
  EXPECT_LE(b[0], s.master().getOriginX() + 1e-9);
  EXPECT_LE(b[1], s.master().getOriginY() + 1e-9);
  EXPECT_GE(b[2], s.master().getOriginX() + s.master().getSizeInMetersX() - 1e-9);
  EXPECT_GE(b[3], s.master().getOriginY() + s.master().getSizeInMetersY() - 1e-9);
  const std::size_t renders = s.layer->renderCount();
  for (int k = 0; k < 5; ++k)
  {
    bounds(b);
    EXPECT_EQ(b[0], 1e30) << "no change, no bounds";
    EXPECT_EQ(b[2], -1e30);
  }
  EXPECT_EQ(s.layer->renderCount(), renders) << "no change, no render";
  s.layer->requestClosed({"D1-05"});
  bounds(b);
  EXPECT_LT(b[0], 1e29) << "a door changed";
  EXPECT_EQ(s.layer->renderCount(), renders + 1);
  bounds(b);
  EXPECT_EQ(b[0], 1e30);
  s.layer->requestClosed({"D1-05"});  // the same doors again: nothing to do
  bounds(b);
  EXPECT_EQ(b[0], 1e30);
  std::string msg;
  s.layer->requestLevel("2", &msg);
  bounds(b);
  EXPECT_LT(b[0], 1e29) << "the level changed";
  EXPECT_EQ(s.layer->currentLevel(), "2");
}

TEST(OsmagLayer, UpdateCostsWritesTheWholeWindowSoWallsStay)
{
  // order: osmag, then a layer that reports a box over walls and rooms each cycle (an obstacle layer seeing an
  // obstacle); LayeredCostmap resets the master over that box every cycle: the walls in it must come back
  setLayerParams("window");
  Rig s("window");
  s.init("window");
  auto obstacles = boost::make_shared<MarkerLayer>();
  obstacles->x0 = 9.0;
  obstacles->y0 = 4.0;
  obstacles->x1 = 13.0;
  obstacles->y1 = 8.0;  // lobby / copy room wall at x = 11
  obstacles->mark_x = 10.0;
  obstacles->mark_y = 6.0;
  s.lc.addPlugin(obstacles);
  obstacles->initialize(&s.lc, "obstacles", g_tf);
  obstacles->matchSize();
  for (int k = 0; k < 3; ++k)
  {
    s.lc.updateMap(10.0, 6.0, 0.0);
    EXPECT_EQ(costAt(s.master(), 11.0, 6.0), LETHAL_OBSTACLE) << "wall, cycle " << k;
    EXPECT_EQ(costAt(s.master(), 12.0, 6.0), FREE_SPACE) << "copy room, cycle " << k;
    EXPECT_EQ(costAt(s.master(), 10.0, 6.0), LETHAL_OBSTACLE) << "the obstacle, cycle " << k;
  }
  // our layer's own bounds were reported once only: after the first cycle it is the obstacle box that is reset
  unsigned int x0, y0, xn, yn;
  s.lc.getBounds(&x0, &xn, &y0, &yn);
  EXPECT_LT(xn - x0, 100u);
  // directly: reset a window and let the layer fill it
  s.master().resetMap(0, 0, s.master().getSizeInCellsX(), s.master().getSizeInCellsY());
  s.layer->updateCosts(s.master(), 0, 0, static_cast<int>(s.master().getSizeInCellsX()),
                       static_cast<int>(s.master().getSizeInCellsY()));
  EXPECT_TRUE(equalsRender(s.master(), "1"));
}

TEST(OsmagLayer, TrueOverwriteAndMaximum)
{
  for (bool use_max : {false, true})
  {
    const std::string name = use_max ? "merge_max" : "merge_overwrite";
    setLayerParams(name);
    ros::NodeHandle(std::string("~/") + name).setParam("use_maximum", use_max);
    costmap_2d::LayeredCostmap lc("map", false, true);
    // a layer before ours marks a cell in the lobby lethal and writes NO_INFORMATION nowhere
    auto before = boost::make_shared<MarkerLayer>();
    before->x0 = 5.0;
    before->y0 = 5.0;
    before->x1 = 7.0;
    before->y1 = 7.0;
    before->mark_x = 6.0;
    before->mark_y = 6.0;
    lc.addPlugin(before);
    before->initialize(&lc, "before", g_tf);
    auto layer = boost::make_shared<osmag_llm::OsmagLayer>();
    lc.addPlugin(layer);
    layer->initialize(&lc, name, g_tf);
    before->matchSize();
    lc.updateMap(6.0, 6.0, 0.0);
    EXPECT_EQ(costAt(*lc.getCostmap(), 6.0, 6.0), use_max ? LETHAL_OBSTACLE : FREE_SPACE) << name;
    EXPECT_EQ(costAt(*lc.getCostmap(), 11.0, 6.0), LETHAL_OBSTACLE) << name;
  }
}

TEST(OsmagLayer, FollowsTheLevelAndDoorTopics)
{
  ros::NodeHandle nh;
  ros::Publisher level_pub = nh.advertise<std_msgs::String>("osmag/current_level", 1, true);
  ros::Publisher doors_pub = nh.advertise<osmag_llm::ClosedPassages>("test_doors", 1, true);
  setLayerParams("topics", "");
  ros::NodeHandle("~/topics").setParam("closed_passages_topic", std::string("test_doors"));
  Rig s("topics");
  s.init("topics");
  s.lc.updateMap(10, 10, 0);
  EXPECT_EQ(s.layer->currentLevel(), "1") << "the first level until the topic speaks";
  std_msgs::String lv;
  lv.data = "2";
  level_pub.publish(lv);
  osmag_llm::ClosedPassages doors;
  doors.ids.push_back("D2-01");  // by name
  doors_pub.publish(doors);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (ros::WallTime::now() < end && (s.layer->currentLevel() != "2" || s.layer->closedPassages().empty()))
  {
    ros::spinOnce();
    s.lc.updateMap(10, 10, 0);
    ros::WallDuration(0.02).sleep();
  }
  EXPECT_EQ(s.layer->currentLevel(), "2");
  EXPECT_EQ(s.layer->closedPassages().size(), 1u);
  s.lc.updateMap(10, 10, 0);
  EXPECT_TRUE(equalsRender(s.master(), "2", {"D2-01"}));
  // an unknown level is refused, the layer stays
  lv.data = "9";
  level_pub.publish(lv);
  spinFor(0.5);
  s.lc.updateMap(10, 10, 0);
  EXPECT_EQ(s.layer->currentLevel(), "2");
}

TEST(OsmagLayer, WithoutOsmagFileFollowsTheMapServersFile)
{
  ros::NodeHandle nh;
  ros::Publisher doors_pub = nh.advertise<osmag_llm::ClosedPassages>("test_doors_follow", 1, true);
  setLayerParams("follow");
  ros::NodeHandle pnh("~/follow");
  pnh.setParam("osmag_file", std::string(""));
  pnh.setParam("closed_passages_topic", std::string("test_doors_follow"));
  Rig s("follow");
  s.lc.resizeMap(10, 10, 0.05, 0.0, 0.0);
  s.init("follow");
  s.lc.updateMap(10, 10, 0);
  EXPECT_EQ(s.master().getSizeInCellsX(), 10u) << "nothing to render before the announcement";
  osmag_llm::ClosedPassages doors;
  doors.osmag_file = demoMap();
  doors.ids.push_back("D1-05");
  doors_pub.publish(doors);
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (ros::WallTime::now() < end && s.layer->renderCount() == 0)
  {
    ros::spinOnce();
    s.lc.updateMap(10, 10, 0);
    ros::WallDuration(0.02).sleep();
  }
  ASSERT_GT(s.layer->renderCount(), 0u);
  s.lc.updateMap(10, 10, 0);
  EXPECT_GT(s.master().getSizeInCellsX(), 600u) << "sized to the announced map";
  EXPECT_TRUE(equalsRender(s.master(), "1", {"D1-05"}));
}

TEST(OsmagLayer, OverlayKeepsTheMasterSizeAndOrigin)
{
  setLayerParams("overlay", "1", false);
  Rig s("overlay");
  s.lc.resizeMap(400, 300, 0.1, -3.0, -5.0);
  s.init("overlay");
  EXPECT_EQ(s.master().getSizeInCellsX(), 400u);
  EXPECT_EQ(s.master().getSizeInCellsY(), 300u);
  EXPECT_DOUBLE_EQ(s.master().getOriginX(), -3.0);
  s.lc.updateMap(10, 10, 0);
  EXPECT_TRUE(equalsRender(s.master(), "1"));
}

TEST(OsmagLayer, RendersInTheCostmapFrameThroughMapToOsmag)
{
  setLayerParams("rotated");
  XmlRpc::XmlRpcValue t;
  t["x"] = 3.0;
  t["y"] = -2.0;
  t["yaw"] = 0.3;
  ros::NodeHandle("~/rotated").setParam("map_to_osmag", t);
  Rig s("rotated");
  s.init("rotated");
  const osmag::Transform2D map_to_osmag(3.0, -2.0, 0.3);
  const osmag::Transform2D osmag_to_map = map_to_osmag.inverse();
  EXPECT_NEAR(s.layer->osmagToGlobal().yaw, -0.3, 1e-12);
  s.lc.updateMap(0, 0, 0);
  EXPECT_TRUE(equalsRender(s.master(), "1", {}, osmag_to_map));
  const osmag::Point lobby = osmag_to_map.apply(osmag::Point(6.0, 6.0));
  const osmag::Point wall = osmag_to_map.apply(osmag::Point(11.0, 6.0));
  EXPECT_EQ(costAt(s.master(), lobby.x, lobby.y), FREE_SPACE);
  EXPECT_EQ(costAt(s.master(), wall.x, wall.y), LETHAL_OBSTACLE);
}

TEST(OsmagLayer, RollingWindowFollowsTheRobot)
{
  setLayerParams("rolling");
  costmap_2d::LayeredCostmap lc("map", true, true);
  lc.resizeMap(80, 80, 0.05, 0.0, 0.0);  // 4 x 4 m
  auto layer = boost::make_shared<osmag_llm::OsmagLayer>();
  lc.addPlugin(layer);
  layer->initialize(&lc, "rolling", g_tf);
  EXPECT_EQ(lc.getCostmap()->getSizeInCellsX(), 80u) << "a rolling window is not resized";
  lc.updateMap(10.0, 6.0, 0.0);
  EXPECT_TRUE(equalsRender(*lc.getCostmap(), "1"));
  lc.updateMap(20.0, 10.0, 0.0);
  EXPECT_TRUE(equalsRender(*lc.getCostmap(), "1"));
  EXPECT_EQ(costAt(*lc.getCostmap(), 20.0, 10.0), FREE_SPACE) << "corridor";
}

TEST(OsmagLayer, ReloadOfABadFileKeepsTheMap)
{
  setLayerParams("reload");
  Rig s("reload");
  s.init("reload");
  s.lc.updateMap(10, 10, 0);
  std::string msg;
  EXPECT_FALSE(s.layer->requestReload("/nonexistent/map.osm", &msg));
  EXPECT_NE(msg.find("keeps"), std::string::npos) << msg;
  const char* bad = "/tmp/osmag_test_layer_bad.osm";
  std::FILE* f = std::fopen(bad, "w");
  std::fputs("<osm><node id='1' lat='x'", f);
  std::fclose(f);
  EXPECT_FALSE(s.layer->requestReload(bad, &msg));
  s.lc.updateMap(10, 10, 0);
  EXPECT_TRUE(equalsRender(s.master(), "1"));
  EXPECT_TRUE(s.layer->requestReload(demoMap(), &msg)) << msg;
  std::remove(bad);
}

TEST(OsmagLayer, ActivateAgainAndDynamicReconfigure)
{
  setLayerParams("reconf");
  Rig s("reconf");
  s.init("reconf");
  s.lc.updateMap(10, 10, 0);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  s.layer->deactivate();
  s.layer->activate();  // onInitialize() again: no duplicate service / reconfigure server
  s.lc.updateMap(10, 10, 0);
  EXPECT_TRUE(equalsRender(s.master(), "1"));
  const std::string srv = ros::this_node::getName() + "/reconf/set_parameters";
  if (!ros::service::waitForService(srv, 5000))
  {
    spinner.stop();
    GTEST_SKIP() << "no dynamic_reconfigure server (built without dynamic_reconfigure)";
  }
  auto set_bool = [&srv](const std::string& name, bool value) {
    dynamic_reconfigure::Reconfigure r;
    dynamic_reconfigure::BoolParameter b;
    b.name = name;
    b.value = value;
    r.request.config.bools.push_back(b);
    return ros::service::call(srv, r);
  };
  ASSERT_TRUE(set_bool("enabled", false));
  EXPECT_FALSE(s.layer->isEnabled());
  ASSERT_TRUE(set_bool("enabled", true));
  EXPECT_TRUE(s.layer->isEnabled());
  double b[4] = {1e30, 1e30, -1e30, -1e30};
  s.layer->updateBounds(0, 0, 0, &b[0], &b[1], &b[2], &b[3]);
  EXPECT_LT(b[0], 1e29) << "re-enabled: the layer writes everything again";
  dynamic_reconfigure::Reconfigure r;
  dynamic_reconfigure::DoubleParameter d;
  d.name = "wall_thickness";
  d.value = 0.3;
  r.request.config.doubles.push_back(d);
  ASSERT_TRUE(ros::service::call(srv, r));
  spinner.stop();
  const std::size_t renders = s.layer->renderCount();
  s.lc.updateMap(10, 10, 0);
  EXPECT_EQ(s.layer->renderCount(), renders + 1) << "a changed option re-renders";
  EXPECT_EQ(costAt(s.master(), 11.12, 6.0), LETHAL_OBSTACLE) << "0.3 m walls";
  EXPECT_EQ(costAt(s.master(), 11.2, 6.0), FREE_SPACE);
}

TEST(OsmagLayer, NoAllocationPerCycleAndUpdateCostsTimings)
{
  setLayerParams("alloc");
  Rig s("alloc");
  s.init("alloc");
  s.lc.updateMap(10, 10, 0);
  s.lc.updateMap(10, 10, 0);
  costmap_2d::Costmap2D& m = s.master();
  const int w = static_cast<int>(m.getSizeInCellsX()), h = static_cast<int>(m.getSizeInCellsY());
  const int win = static_cast<int>(std::round(4.0 / m.getResolution()));
  const long before = g_allocations;
  double b[4];
  const int cycles = 200;
  auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < cycles; ++k)
  {
    b[0] = b[1] = 1e30;
    b[2] = b[3] = -1e30;
    s.layer->updateBounds(10, 10, 0, &b[0], &b[1], &b[2], &b[3]);
    s.layer->updateCosts(m, 100, 100, 100 + win, 100 + win);
  }
  const double window_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / cycles;
  t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < cycles; ++k)
    s.layer->updateCosts(m, 0, 0, w, h);
  const double full_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / cycles;
  const long allocations = g_allocations - before;
  EXPECT_EQ(allocations, 0) << "allocations in " << cycles << " updateBounds + updateCosts cycles";
  std::printf("[ timing ] OsmagLayer updateBounds + updateCosts of a %dx%d window (4 x 4 m): %.4f ms; "
              "updateCosts of the full %dx%d grid: %.3f ms; %ld allocations in %d cycles\n",
              win, win, window_ms, w, h, full_ms, allocations, cycles);
  EXPECT_LT(window_ms, 2.0);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_osmag_layer");
  ros::NodeHandle nh;
  tf2_ros::Buffer tf(ros::Duration(10.0));
  g_tf = &tf;
  return RUN_ALL_TESTS();
}
