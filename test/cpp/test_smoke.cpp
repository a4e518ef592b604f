// Build-system smoke test: the generated C++ message / service / action headers compile,
// carry the right type names and survive a serialization round trip.
#include <gtest/gtest.h>

#include <ros/serialization.h>

#include <osmag_llm/DetectObjectAction.h>
#include <osmag_llm/ResponseNode.h>
#include <osmag_llm/RetrieveNodes.h>

#include <string>
#include <vector>

namespace
{
template <typename M>
M roundTrip(const M& in)
{
  namespace ser = ros::serialization;
  const uint32_t size = ser::serializationLength(in);
  std::vector<uint8_t> buffer(size);
  ser::OStream out(buffer.data(), size);
  ser::serialize(out, in);
  EXPECT_EQ(0u, out.getLength());  // every byte written
  M result;
  ser::IStream is(buffer.data(), size);
  ser::deserialize(is, result);
  return result;
}
}  // namespace

TEST(GeneratedTypes, TypeNames)
{
  EXPECT_EQ(std::string("osmag_llm/ResponseNode"), ros::message_traits::datatype<osmag_llm::ResponseNode>());
  EXPECT_EQ(std::string("osmag_llm/RetrieveNodes"), ros::service_traits::datatype<osmag_llm::RetrieveNodes>());
  EXPECT_EQ(std::string("osmag_llm/DetectObjectAction"),
            ros::message_traits::datatype<osmag_llm::DetectObjectAction>());
  EXPECT_EQ(32u, std::string(ros::message_traits::md5sum<osmag_llm::ResponseNode>()).size());
}

TEST(GeneratedTypes, ResponseNodeRoundTrip)
{
  osmag_llm::ResponseNode node;
  node.node_id = "kitchen/cup";
  node.position.header.frame_id = "osmag";
  node.position.point.x = 1.5;
  node.position.point.y = -2.25;
  const osmag_llm::ResponseNode copy = roundTrip(node);
  EXPECT_EQ("kitchen/cup", copy.node_id);
  EXPECT_EQ("osmag", copy.position.header.frame_id);
  EXPECT_DOUBLE_EQ(1.5, copy.position.point.x);
  EXPECT_DOUBLE_EQ(-2.25, copy.position.point.y);
}

TEST(GeneratedTypes, ServiceResponseWithNodes)
{
  osmag_llm::RetrieveNodes::Response res;
  res.nodes.resize(2);
  res.nodes[1].node_id = "b";
  res.message = "ok";
  const osmag_llm::RetrieveNodes::Response copy = roundTrip(res);
  ASSERT_EQ(2u, copy.nodes.size());
  EXPECT_EQ("b", copy.nodes[1].node_id);
  EXPECT_EQ("ok", copy.message);
}

TEST(GeneratedTypes, ActionGoal)
{
  osmag_llm::DetectObjectGoal goal;
  goal.object = "measuring cup";
  EXPECT_EQ("measuring cup", roundTrip(goal).object);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
