// gtest of osmag::LayerReadiness (ROS-free): the OsmagLayer is not current until the grid is in — not before the
// map and the transform, not while the master costmap has no size, not after a failed render, not after a restart
// until it rendered again; the grid of an earlier render stays writable.
#include <gtest/gtest.h>

#include <string>

#include "osmag_llm/render/layer_readiness.h"

using osmag::LayerReadiness;

TEST(LayerReadiness, NotCurrentUntilTheFirstRenderWroteTheGrid)
{
  LayerReadiness r;
  EXPECT_FALSE(r.current());
  EXPECT_FALSE(r.hasGrid());
  EXPECT_EQ(std::string("the map"), r.waitingFor(false, false));
  EXPECT_EQ(std::string("the map"), r.waitingFor(false, true));
  EXPECT_EQ(std::string("the transform to the osmag frame"), r.waitingFor(true, false));
  EXPECT_EQ(std::string("a render of the level into the costmap"), r.waitingFor(true, true));
  r.rendered(false);  // the master had no size yet
  EXPECT_FALSE(r.current());
  EXPECT_FALSE(r.hasGrid());
  r.rendered(true);
  EXPECT_TRUE(r.current());
  EXPECT_TRUE(r.hasGrid());
  EXPECT_EQ(std::string(), r.waitingFor(true, true));
}

TEST(LayerReadiness, AFailedRenderAfterASuccessIsNotCurrentButKeepsTheOldGrid)
{
  LayerReadiness r;
  r.rendered(true);
  r.rendered(false);  // e.g. a new level the rasterizer refused
  EXPECT_FALSE(r.current());
  EXPECT_TRUE(r.hasGrid()) << "the previous level's grid is still in the layer";
  EXPECT_EQ(std::string("a render of the level into the costmap"), r.waitingFor(true, true));
  r.rendered(true);
  EXPECT_TRUE(r.current());
}

TEST(LayerReadiness, RestartIsNotCurrentUntilTheNextRender)
{
  LayerReadiness r;
  r.rendered(true);
  EXPECT_FALSE(r.restart());  // activate() runs onInitialize() again
  EXPECT_FALSE(r.current());
  EXPECT_TRUE(r.hasGrid());
  EXPECT_EQ(std::string("the map"), r.waitingFor(false, true)) << "a map reset shows first";
  r.rendered(true);
  EXPECT_TRUE(r.current());
  LayerReadiness fresh;
  fresh.restart();
  EXPECT_FALSE(fresh.current());
  EXPECT_FALSE(fresh.hasGrid());
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
