// The node's parameter check without a master: checkParameters is given the mapping the master would hold under the
// node's namespace. The default design file's values are accepted and give the core's design, rod and map spec;
// each kind of bad value is refused with a ParameterError naming the key. The same files through a running node are
// test/ros/bad_parameters.py's.
#include <cmath>
#include <string>

#include <gsl/gsl_errno.h>
#include <gtest/gtest.h>

#include "default_values.h"
#include "mscr/mscr_design.h"
#include "parameters.h"
#include "system.h"

namespace {

using mscr_planner::checkParameters;
using mscr_planner::NodeParameters;
using mscr_planner::ParameterError;

XmlRpc::XmlRpcValue defaults() { return defaultDesignValues(); }

// The one line of the refusal, or "" when the values are accepted.
std::string refusal(const XmlRpc::XmlRpcValue &values)
{
  try {
    checkParameters(values);
  } catch (const ParameterError &e) {
    return e.what();
  }
  return "";
}

TEST(NodeParameters, TheDefaultFileIsAccepted)
{
  const NodeParameters p = checkParameters(defaults());
  ASSERT_TRUE(p.design && p.rod);
  ASSERT_EQ(p.design->n_voxels, static_cast<size_t>(MSCR_DESIGN_DEFAULT_VOXELS));
  for (size_t i = 0; i < p.design->n_voxels; ++i)
    EXPECT_EQ(p.design->phi[i], mscr_design_default_phi[i]);
  EXPECT_EQ(p.design->material.length, 0.03);
  EXPECT_EQ(p.design->elements, 100u);
  EXPECT_EQ(p.rod->n_elements, 100u);
  EXPECT_EQ(p.params.max_field, 0.08);
  EXPECT_EQ(p.frame_id, "mscr_base");
  EXPECT_TRUE(p.workspace_map);
  mscr_workspace_map_spec spec;
  mscr_workspace_map_spec_default(&spec);
  EXPECT_EQ(p.map.field_step, spec.field_step);
  EXPECT_EQ(p.map.max_field, 0.08);
  EXPECT_EQ(p.map.force_min, 0.1);
}

TEST(NodeParameters, TheNodesOwnKeysAndTextNumbers)
{
  XmlRpc::XmlRpcValue v = defaults();
  v["frame_id"] = std::string("base");
  v["workspace_map"] = false;
  v["workspace_field_step"] = std::string("2e-3"); // YAML 1.1 reads an exponent without a point as text
  v["workspace_angle_step"] = 0.05;
  v["length"] = std::string("3e-2");
  const NodeParameters p = checkParameters(v);
  EXPECT_EQ(p.frame_id, "base");
  EXPECT_FALSE(p.workspace_map);
  EXPECT_EQ(p.map.field_step, 2e-3);
  EXPECT_EQ(p.map.angle_step, 0.05);
  EXPECT_EQ(p.design->material.length, 0.03);
}

// The shaft and the range of advances: the design's advance is the range unless ~advance_min and ~advance_max say
// otherwise; the shaft's defaults are the design's (mscr_design_shaft); an inverted range is refused.
TEST(NodeParameters, AdvancesAndShaft)
{
  XmlRpc::XmlRpcValue v = defaults();
  NodeParameters p = checkParameters(v);
  EXPECT_EQ(p.advance_min, 0.0);
  EXPECT_EQ(p.advance_max, 0.0);
  EXPECT_EQ(p.shaft.shear_modulus, 400000.0);
  EXPECT_EQ(p.shaft.diameter, 0.003);
  EXPECT_EQ(p.shaft.rigid, 0);
  EXPECT_EQ(p.transform_timeout, 0.2);
  EXPECT_EQ(p.clicked_point_topic, "/clicked_point");
  EXPECT_EQ(p.click_press_force, 0.0);
  EXPECT_FALSE(p.command_on_click);
  // The rate limits of ~plan: the core's defaults, 20 mT/s, 45 deg/s, 5 mm/s.
  EXPECT_EQ(p.path.max_field_rate, 0.02);
  EXPECT_DOUBLE_EQ(p.path.max_turn_rate, std::atan(1.0));
  EXPECT_EQ(p.path.max_advance_rate, 0.005);
  EXPECT_TRUE(std::isinf(p.path.max_current_rate));  // no slew limit on the coils unless given
  EXPECT_EQ(p.command_rate, 100.0);  // ~execute's stream

  v["advance"] = 0.005;
  v["shaft_diameter"] = 0.002;
  v["shaft_rigid"] = true;
  p = checkParameters(v);
  EXPECT_EQ(p.advance_min, 0.005);
  EXPECT_EQ(p.advance_max, 0.005);
  EXPECT_EQ(p.shaft.diameter, 0.002);
  EXPECT_EQ(p.shaft.rigid, 1);
  EXPECT_EQ(p.rod->advance, 0.0); // the node's rod is the plain one; it advances it per request

  v = defaults();
  v["advance_max"] = std::string("2e-2");
  v["transform_timeout"] = 1;
  v["clicked_point_topic"] = std::string("");
  v["click_press_force"] = 0.2;
  v["command_on_click"] = true;
  v["max_field_rate"] = 0.05;
  v["max_turn_rate"] = 1;
  v["max_advance_rate"] = std::string("2e-3");
  v["command_rate"] = 250;
  v["max_current_rate"] = 40;
  p = checkParameters(v);
  EXPECT_EQ(p.path.max_current_rate, 40.0);
  EXPECT_EQ(p.command_rate, 250.0);
  EXPECT_EQ(p.path.max_field_rate, 0.05);
  EXPECT_EQ(p.path.max_turn_rate, 1.0);
  EXPECT_EQ(p.path.max_advance_rate, 0.002);
  EXPECT_EQ(p.advance_min, 0.0);
  EXPECT_EQ(p.advance_max, 0.02);
  EXPECT_EQ(p.transform_timeout, 1.0);
  EXPECT_EQ(p.clicked_point_topic, "");
  EXPECT_EQ(p.click_press_force, 0.2);
  EXPECT_TRUE(p.command_on_click);

  v["advance_min"] = 0.03;
  const std::string line = refusal(v);
  EXPECT_NE(line.find("advance_max"), std::string::npos) << line;
  EXPECT_NE(line.find("below"), std::string::npos) << line;
}

TEST(NodeParameters, BadValuesAreRefusedNamingTheKey)
{
  struct Case {
    const char *key;
    XmlRpc::XmlRpcValue value;
    const char *word; // the refusal must contain this
  };
  XmlRpc::XmlRpcValue empty_list;
  empty_list.setSize(0);
  XmlRpc::XmlRpcValue not_allowed = defaults()["design"];
  not_allowed[0] = 0.5;
  const Case cases[] = {
      {"length", XmlRpc::XmlRpcValue(-0.03), "length"},
      {"length", XmlRpc::XmlRpcValue(std::string("nan")), "length"},
      {"length", XmlRpc::XmlRpcValue(true), "length"},
      {"design", XmlRpc::XmlRpcValue(0.2), "design"},
      {"design", empty_list, "design"},
      {"design", not_allowed, "0.5"},
      {"elements", XmlRpc::XmlRpcValue(100.0), "elements"},
      {"elements", XmlRpc::XmlRpcValue(105), "elements"},
      {"force_min", XmlRpc::XmlRpcValue(0.5), "force_min"},
      {"max_field", XmlRpc::XmlRpcValue(0.0), "max_field"},
      {"lenght", XmlRpc::XmlRpcValue(0.03), "unknown parameter ~lenght"},
      {"frame_id", XmlRpc::XmlRpcValue(std::string("/world")), "frame_id"},
      {"frame_id", XmlRpc::XmlRpcValue(3), "frame_id"},
      {"workspace_map", XmlRpc::XmlRpcValue(1), "workspace_map"},
      {"workspace_field_step", XmlRpc::XmlRpcValue(-0.001), "workspace_field_step"},
      {"workspace_angle_step", XmlRpc::XmlRpcValue(2.0), "workspace_angle_step"},
      {"workspace_field_step", XmlRpc::XmlRpcValue(1e-6), "1000000"},
      {"advance", XmlRpc::XmlRpcValue(-0.01), "advance"},
      {"shaft_diameter", XmlRpc::XmlRpcValue(-0.002), "shaft_diameter"},
      {"shaft_shear_modulus", XmlRpc::XmlRpcValue(std::string("inf")), "shaft_shear_modulus"},
      {"shaft_rigid", XmlRpc::XmlRpcValue(2), "shaft_rigid"},
      {"advance_min", XmlRpc::XmlRpcValue(-0.01), "advance_min"},
      {"advance_max", XmlRpc::XmlRpcValue(std::string("nan")), "advance_max"},
      {"advance_max", XmlRpc::XmlRpcValue(true), "advance_max"},
      {"advance_max", XmlRpc::XmlRpcValue(3.5), "advance_max"}, // above 100 rod lengths
      {"transform_timeout", XmlRpc::XmlRpcValue(-0.1), "transform_timeout"},
      {"transform_timeout", XmlRpc::XmlRpcValue(1e9), "transform_timeout"},
      {"click_press_force", XmlRpc::XmlRpcValue(0.5), "click_press_force"},
      {"click_press_force", XmlRpc::XmlRpcValue(-0.2), "click_press_force"},
      {"command_on_click", XmlRpc::XmlRpcValue(1), "command_on_click"},
      {"clicked_point_topic", XmlRpc::XmlRpcValue(3), "clicked_point_topic"},
      {"max_field_rate", XmlRpc::XmlRpcValue(0.0), "max_field_rate"},
      {"max_field_rate", XmlRpc::XmlRpcValue(std::string("inf")), "max_field_rate"},
      {"max_turn_rate", XmlRpc::XmlRpcValue(-0.5), "max_turn_rate"},
      {"max_turn_rate", XmlRpc::XmlRpcValue(std::string("x")), "max_turn_rate"},
      {"max_advance_rate", XmlRpc::XmlRpcValue(std::nan("")), "max_advance_rate"},
      {"max_advance_rate", XmlRpc::XmlRpcValue(0), "max_advance_rate"},
      {"max_current_rate", XmlRpc::XmlRpcValue(-1.0), "max_current_rate"},
      {"max_current_rate", XmlRpc::XmlRpcValue(std::nan("")), "max_current_rate"},
      {"command_rate", XmlRpc::XmlRpcValue(0.5), "command_rate"},
      {"command_rate", XmlRpc::XmlRpcValue(1001.0), "command_rate"},
      {"command_rate", XmlRpc::XmlRpcValue(std::nan("")), "command_rate"},
      {"command_rate", XmlRpc::XmlRpcValue(std::string("fast")), "command_rate"},
  };
  for (const Case &c : cases) {
    XmlRpc::XmlRpcValue v = defaults();
    v[c.key] = c.value;
    const std::string line = refusal(v);
    EXPECT_NE(line.find(c.word), std::string::npos) << c.key << ": '" << line << "'";
    EXPECT_EQ(line.find('\n'), std::string::npos) << line;
    EXPECT_EQ(line.compare(0, 13, "mscr_planner:"), 0) << line;
  }
}

// The work bounds: a rod of more than MSCR_ELEMENTS_MAX elements, and a map whose work (elements x grid samples) is
// above MSCR_WORKSPACE_MAP_WORK_MAX; the same map is accepted with the map off, and the longest rod within the bound
// with the default grid.
TEST(NodeParameters, WorkBeyondTheBoundsIsRefused)
{
  XmlRpc::XmlRpcValue v = defaults();
  v["advance_max"] = 3.0;  // 10,000 shaft elements of 0.3 mm and the rod's 100
  std::string line = refusal(v);
  EXPECT_NE(line.find("~advance_max"), std::string::npos) << line;
  EXPECT_NE(line.find("2000"), std::string::npos) << line;
  EXPECT_NE(line.find("10100"), std::string::npos) << line;
  v["advance_max"] = 0.56;  // 1,867 + 100 elements: within the bound
  EXPECT_EQ(refusal(v), "");
  v["advance_max"] = 0.5;  // 1,767 elements
  v["workspace_field_step"] = 0.0005;  // 161 x 361 samples: a work of 1.03e8
  line = refusal(v);
  EXPECT_NE(line.find("~advance_max"), std::string::npos) << line;
  EXPECT_NE(line.find("workspace map"), std::string::npos) << line;
  EXPECT_NE(line.find("1767 elements"), std::string::npos) << line;
  v["workspace_map"] = false;
  EXPECT_EQ(refusal(v), "");
}

// The navigation system's parameters: file names and a frame, read here; the files are read by loadSystem.
TEST(NodeParameters, TheNavigationSystemsFilesAndFrame)
{
  XmlRpc::XmlRpcValue v = defaults();
  NodeParameters p = checkParameters(v);
  EXPECT_EQ(p.system_calibration, "");
  EXPECT_EQ(p.system_limits, "");
  EXPECT_EQ(p.system_frame, "mns");
  EXPECT_EQ(p.uniform_tolerance, 5e-4);  // /diagnostics warns beyond half a millimetre
  EXPECT_FALSE(p.system);  // checkParameters reads no file
  v["system_calibration"] = std::string("/no/such/calibration.yaml");
  v["system_limits"] = std::string("/no/such/limits.yaml");
  v["system_frame"] = std::string("octomag");
  v["uniform_tolerance"] = std::string("1e-3");  // rosparam's string of an exponent without a point
  p = checkParameters(v);
  EXPECT_EQ(p.uniform_tolerance, 1e-3);
  EXPECT_EQ(p.system_calibration, "/no/such/calibration.yaml");
  EXPECT_EQ(p.system_limits, "/no/such/limits.yaml");
  EXPECT_EQ(p.system_frame, "octomag");

  struct Case {
    const char *key;
    XmlRpc::XmlRpcValue value;
    const char *word;
  };
  const Case cases[] = {
      {"system_calibration", XmlRpc::XmlRpcValue(3), "~system_calibration: must be a string"},
      {"system_limits", XmlRpc::XmlRpcValue(true), "~system_limits: must be a string"},
      {"system_frame", XmlRpc::XmlRpcValue(std::string("")), "~system_frame"},
      {"system_frame", XmlRpc::XmlRpcValue(std::string("/mns")), "~system_frame"},
      {"uniform_tolerance", XmlRpc::XmlRpcValue(0.0), "~uniform_tolerance: must be a positive finite distance"},
      {"uniform_tolerance", XmlRpc::XmlRpcValue(-5e-4), "(got -0.0005 m)"},
      {"uniform_tolerance", XmlRpc::XmlRpcValue(std::string("inf")), "~uniform_tolerance"},
      {"uniform_tolerance", XmlRpc::XmlRpcValue(std::string("half a mm")), "~uniform_tolerance: must be a number"},
      {"uniform_tolerance", XmlRpc::XmlRpcValue(true), "~uniform_tolerance: must be a number"},
  };
  for (const Case &c : cases) {
    XmlRpc::XmlRpcValue bad = defaults();
    bad[c.key] = c.value;
    const std::string line = refusal(bad);
    EXPECT_NE(line.find(c.word), std::string::npos) << c.key << ": '" << line << "'";
  }
  // Limits without the coils they limit.
  XmlRpc::XmlRpcValue limits_alone = defaults();
  limits_alone["system_limits"] = std::string("limits.yaml");
  const std::string line = refusal(limits_alone);
  EXPECT_NE(line.find("~system_limits"), std::string::npos) << line;
  EXPECT_NE(line.find("~system_calibration"), std::string::npos) << line;
}

// ~uniform_model: false unless given, a boolean only (the ideal system checks it too).
TEST(NodeParameters, UniformModel)
{
  XmlRpc::XmlRpcValue v = defaults();
  EXPECT_FALSE(checkParameters(v).uniform_model);
  v["uniform_model"] = true;
  EXPECT_TRUE(checkParameters(v).uniform_model);
  v["uniform_model"] = false;
  EXPECT_FALSE(checkParameters(v).uniform_model);
  for (const XmlRpc::XmlRpcValue &value :
       {XmlRpc::XmlRpcValue(1), XmlRpc::XmlRpcValue(std::string("true")), XmlRpc::XmlRpcValue(0.0)}) {
    XmlRpc::XmlRpcValue bad = defaults();
    bad["uniform_model"] = value;
    const std::string line = refusal(bad);
    EXPECT_NE(line.find("~uniform_model: must be true or false"), std::string::npos) << line;
  }
}

// loadSystem: no calibration is the ideal system of the design's max_field; a file that cannot be read stops the
// node with the core's sentence, which names the file, under the parameter that named it.
TEST(NodeParameters, LoadSystem)
{
  XmlRpc::XmlRpcValue v = defaults();
  NodeParameters p = checkParameters(v);
  mscr_planner::SystemPtr ideal = mscr_planner::loadSystem(p);
  ASSERT_TRUE(ideal);
  EXPECT_TRUE(mscr_system_is_ideal(ideal.get()));
  EXPECT_EQ(mscr_system_ideal_max_field(ideal.get()), 0.08);

  v["system_calibration"] = std::string("/no/such/calibration.yaml");
  p = checkParameters(v);
  std::string line;
  try {
    mscr_planner::loadSystem(p);
  } catch (const ParameterError &e) {
    line = e.what();
  }
  EXPECT_EQ(line.compare(0, 42, "mscr_planner: bad parameter ~system_calibr"), 0) << line;
  EXPECT_NE(line.find("/no/such/calibration.yaml"), std::string::npos) << line;
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
}

// A newline in a string parameter quoted by the refusal is written as \x0a: the refusal stays one line.
TEST(NodeParameters, TheRefusalStaysOneLine)
{
  XmlRpc::XmlRpcValue v = defaults();
  v["frame_id"] = std::string("/a\nb");
  const std::string line = refusal(v);
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  EXPECT_NE(line.find("/a\\x0ab"), std::string::npos) << line;
}

TEST(NodeParameters, NoParametersOrNoMapping)
{
  EXPECT_NE(refusal(XmlRpc::XmlRpcValue()).find("missing parameter ~design"), std::string::npos);
  XmlRpc::XmlRpcValue v = defaults();
  XmlRpc::XmlRpcValue without;
  for (const auto &member : v)
    if (member.first != "design") without[member.first] = member.second;
  EXPECT_NE(refusal(without).find("missing parameter ~design"), std::string::npos);
  EXPECT_NE(refusal(XmlRpc::XmlRpcValue(3)).find("mapping"), std::string::npos);
}

} // namespace

int main(int argc, char **argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  gsl_set_error_handler_off();
  return RUN_ALL_TESTS();
}
