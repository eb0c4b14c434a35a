// The simulator's parameter check without a master: checkSimParameters is given the mapping the master would hold
// under its namespace. The default design file with no more keys is the planner's model, the simulator's keys are read
// (the offset as a list and as the launch file's text), and every refusal is one line that starts "mscr_sim:" and
// names its key, the design's keys refused by the planner's check included. The same through a running simulator
// are sim.test's.
#include <cmath>
#include <string>

#include <gsl/gsl_errno.h>
#include <gtest/gtest.h>

#include "default_values.h"
#include "mscr/mscr_design.h"
#include "sim_parameters.h"

namespace
{

using mscr_planner::ParameterError;
using mscr_sim::checkSimParameters;
using mscr_sim::SimParameters;

XmlRpc::XmlRpcValue defaults() { return defaultDesignValues(); }

std::string refusal(const XmlRpc::XmlRpcValue& values)
{
  try {
    checkSimParameters(values);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(SimParameters, TheDefaultFileIsThePlannersModel)
{
  const SimParameters p = checkSimParameters(defaults());
  ASSERT_TRUE(p.design.design && p.design.rod);
  EXPECT_EQ(p.design.rod->n_elements, 100u);
  EXPECT_EQ(p.design.frame_id, "mscr_base");
  EXPECT_EQ(p.model.stiffness_scale, 1.0);
  EXPECT_EQ(p.model.magnetization_scale, 1.0);
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(p.model.field_offset[k], 0.0);
  EXPECT_EQ(p.tip_noise, 0.0);
  EXPECT_EQ(p.latency, 0.0);
  EXPECT_EQ(p.seed, 0u);
  EXPECT_EQ(p.publish_rate, 50.0);
  EXPECT_EQ(p.tip_frame_id, "mscr_sim_tip");
  EXPECT_FALSE(p.design.workspace_map);  // the simulator computes no map
}

TEST(SimParameters, ItsOwnKeysAreRead)
{
  XmlRpc::XmlRpcValue v = defaults();
  v["stiffness_scale"] = 1.2;
  v["magnetization_scale"] = "9e-1";  // rosparam's string of an exponent without a point
  v["field_offset"] = "0.001 -2e-3  0";
  v["tip_noise"] = 1e-4;
  v["latency"] = 1;
  v["seed"] = 42;
  v["publish_rate"] = 200.0;
  v["tip_frame_id"] = "tip";
  v["advance_max"] = 0.02;
  const SimParameters p = checkSimParameters(v);
  EXPECT_EQ(p.model.stiffness_scale, 1.2);
  EXPECT_EQ(p.model.magnetization_scale, 0.9);
  EXPECT_EQ(p.model.field_offset[0], 0.001);
  EXPECT_EQ(p.model.field_offset[1], -0.002);
  EXPECT_EQ(p.model.field_offset[2], 0.0);
  EXPECT_EQ(p.tip_noise, 1e-4);
  EXPECT_EQ(p.latency, 1.0);
  EXPECT_EQ(p.seed, 42u);
  EXPECT_EQ(p.publish_rate, 200.0);
  EXPECT_EQ(p.tip_frame_id, "tip");
  EXPECT_EQ(p.design.advance_max, 0.02);
  XmlRpc::XmlRpcValue list;
  list[0] = 0.0;
  list[1] = 0;
  list[2] = -0.0005;
  v["field_offset"] = list;
  EXPECT_EQ(checkSimParameters(v).model.field_offset[2], -0.0005);
}

TEST(SimParameters, EachBadValueIsOneLineNamingItsKey)
{
  XmlRpc::XmlRpcValue two;
  two[0] = 0.0;
  two[1] = 0.0;
  XmlRpc::XmlRpcValue word;
  word[0] = 0.0;
  word[1] = "x";
  word[2] = 0.0;
  const struct {
    const char* key;
    XmlRpc::XmlRpcValue value;
    const char* word;  // besides the key
  } cases[] = {
      {"stiffness_scale", XmlRpc::XmlRpcValue(0.0), "positive"},
      {"stiffness_scale", XmlRpc::XmlRpcValue(-1.0), "positive"},
      {"stiffness_scale", XmlRpc::XmlRpcValue("nan"), "number"},
      {"magnetization_scale", XmlRpc::XmlRpcValue(true), "boolean"},
      {"field_offset", XmlRpc::XmlRpcValue("0.001 0"), "three"},
      {"field_offset", XmlRpc::XmlRpcValue("0.001 0 zero"), "three numbers"},
      {"field_offset", two, "three"},
      {"field_offset", word, "item 2"},
      {"field_offset", XmlRpc::XmlRpcValue("0.1 0 0"), "max_field"},
      {"field_offset", XmlRpc::XmlRpcValue(0.001), "a number"},
      {"tip_noise", XmlRpc::XmlRpcValue(-1e-6), "standard deviation"},
      {"tip_noise", XmlRpc::XmlRpcValue(0.031), "0.03"},
      {"latency", XmlRpc::XmlRpcValue(-0.1), "[0, 10] s"},
      {"latency", XmlRpc::XmlRpcValue(10.5), "[0, 10] s"},
      {"seed", XmlRpc::XmlRpcValue(-1), "-1"},
      {"seed", XmlRpc::XmlRpcValue(1.5), "a number"},
      {"publish_rate", XmlRpc::XmlRpcValue(0.0), "(0, 1000] Hz"},
      {"publish_rate", XmlRpc::XmlRpcValue(2000), "(0, 1000] Hz"},
      {"tip_frame_id", XmlRpc::XmlRpcValue("mscr_base"), "other than ~frame_id"},
      {"tip_frame_id", XmlRpc::XmlRpcValue("/tip"), "leading"},
      {"tip_frame_id", XmlRpc::XmlRpcValue(3), "string"},
      // The design's and the shared keys, refused by the planner's check under the simulator's name.
      {"length", XmlRpc::XmlRpcValue(-0.03), "length"},
      {"elements", XmlRpc::XmlRpcValue(33), "elements"},
      {"frame_id", XmlRpc::XmlRpcValue(""), "frame"},
      {"advance_min", XmlRpc::XmlRpcValue(0.01), "advance_max"},
      {"lenght", XmlRpc::XmlRpcValue(0.03), "unknown parameter"},
      {"workspace_map", XmlRpc::XmlRpcValue(true), "unknown parameter"},
  };
  for (const auto& c : cases) {
    XmlRpc::XmlRpcValue v = defaults();
    v[c.key] = c.value;
    const std::string why = refusal(v);
    EXPECT_EQ(why.rfind("mscr_sim: ", 0), 0u) << c.key << ": " << why;
    EXPECT_NE(why.find(c.key), std::string::npos) << c.key << ": " << why;
    EXPECT_NE(why.find(c.word), std::string::npos) << c.key << ": " << why;
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  }
  // No design at all, and not a mapping.
  EXPECT_NE(refusal(XmlRpc::XmlRpcValue()).find("mscr_sim: missing parameter ~design"), std::string::npos);
  EXPECT_NE(refusal(XmlRpc::XmlRpcValue(3)).find("mscr_sim: the private parameters must be a mapping"),
            std::string::npos);
}

}  // namespace

int main(int argc, char** argv)
{
  gsl_set_error_handler_off();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
