/* Fuzz target: the node's parameter check, checkParameters (src/node/parameters.cpp), on the mapping the master would
 * hand over. The input edits the default design file's mapping: each step sets a key (one of the design file's, one of
 * the node's, a misspelt or a nested one) to a value built from the input (a boolean, an integer, a double from a
 * table of edge values or from eight raw bytes, a string holding a number or raw bytes, a list or a mapping of such
 * values) or removes it; a few inputs replace the whole mapping by a single value.
 * Properties: the check either accepts, with a design that mscr_design_check accepts, a rod of design->elements
 * elements, solver parameters and a map spec that their checks accept and a frame id that is neither empty nor
 * absolute, or refuses with a ParameterError whose message is one line beginning "mscr_planner: ". Anything else it
 * throws, a crash, a leak or a hang is a finding. */
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <string>

#include "../ros/default_values.h"
#include "fuzz_common.h"
#include "mscr/mscr_design.h"
#include "parameters.h"

namespace {

const char *const kKeys[] = {"design",
                             "length",
                             "diameter",
                             "matrix_shear_modulus",
                             "particle_magnetization",
                             "elements",
                             "max_field",
                             "force_min",
                             "force_max",
                             "frame_id",
                             "workspace_map",
                             "workspace_field_step",
                             "workspace_angle_step",
                             "lenght",
                             "design/x",
                             ""};
const double kEdges[] = {0.0,
                         -0.0,
                         0.03,
                         0.003,
                         4e5,
                         6.4e5,
                         0.08,
                         0.1,
                         0.4,
                         0.2,
                         1.0,
                         0.5,
                         1e-3,
                         M_PI / 180.0,
                         M_PI / 2.0,
                         2.0,
                         1e-6,
                         1e300,
                         5e-324,
                         -1.0,
                         100.0,
                         105.0,
                         std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity()};
const char *const kTexts[] = {"3e-2", "0.03", "nan", "0x1p-5", "1e999", " 0.03", "", "0.2,0", "/world", "base", "-1"};
const int kInts[] = {
    0, 1, -1, 10, 100, 105, 1000, 2, 20, std::numeric_limits<int>::max(), std::numeric_limits<int>::min()};
const int kMaxDepth = 3;

struct Input {
  const uint8_t *p;
  size_t n;
  uint8_t byte()
  {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  bool done() const { return n == 0; }
};

template <class T, size_t N> const T &pick(Input &in, const T (&table)[N]) { return table[in.byte() % N]; }

XmlRpc::XmlRpcValue value(Input &in, int depth)
{
  switch (in.byte() % 8) {
  case 0:
    return XmlRpc::XmlRpcValue(in.byte() % 2 == 1);
  case 1:
    return XmlRpc::XmlRpcValue(pick(in, kInts));
  case 2:
    return XmlRpc::XmlRpcValue(pick(in, kEdges));
  case 3: {
    uint64_t bits = 0;
    for (int i = 0; i < 8; ++i)
      bits = bits << 8 | in.byte();
    double x;
    std::memcpy(&x, &bits, sizeof x);
    return XmlRpc::XmlRpcValue(x);
  }
  case 4:
    return XmlRpc::XmlRpcValue(std::string(pick(in, kTexts)));
  case 5: {
    std::string text;
    for (size_t i = 0, len = in.byte() % 16; i < len; ++i)
      text += static_cast<char>(in.byte());
    return XmlRpc::XmlRpcValue(text);
  }
  case 6: {
    XmlRpc::XmlRpcValue list;
    list.setSize(0);
    if (depth < kMaxDepth) {
      const int count = in.byte() % 24;
      list.setSize(count);
      for (int i = 0; i < count; ++i)
        list[i] = value(in, depth + 1);
    }
    return list;
  }
  default: {
    XmlRpc::XmlRpcValue mapping;
    if (depth < kMaxDepth)
      for (size_t i = 0, count = in.byte() % 4; i < count; ++i)
        mapping[pick(in, kKeys)] = value(in, depth + 1);
    return mapping;
  }
  }
}

XmlRpc::XmlRpcValue defaults() { return defaultDesignValues(); }

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  Input in{data, size};
  XmlRpc::XmlRpcValue values = defaults();
  if (in.byte() % 32 == 31) {
    values = value(in, kMaxDepth - 1); // not a mapping of parameters at all, or a small one
  } else {
    while (!in.done()) {
      const char *key = pick(in, kKeys);
      if (in.byte() % 4 == 0) {
        XmlRpc::XmlRpcValue kept;
        for (auto &member : values)
          if (member.first != key) kept[member.first] = member.second;
        values = kept;
      } else {
        values[key] = value(in, 0);
      }
    }
  }
  try {
    const mscr_planner::NodeParameters p = mscr_planner::checkParameters(values);
    FUZZ_REQUIRE(p.design && p.rod);
    FUZZ_REQUIRE(mscr_design_check(p.design.get(), nullptr, 0) == MSCR_OK);
    FUZZ_REQUIRE(p.rod->n_elements == p.design->elements && p.params.elements == p.design->elements);
    FUZZ_REQUIRE(mscr_params_check(&p.params, nullptr, 0) == MSCR_OK);
    FUZZ_REQUIRE(mscr_workspace_map_spec_check(&p.map, &p.params, nullptr, 0) == MSCR_OK);
    FUZZ_REQUIRE(p.map.max_field == p.design->max_field && p.map.force_min == p.design->force_min);
    FUZZ_REQUIRE(!p.frame_id.empty() && p.frame_id[0] != '/');
  } catch (const mscr_planner::ParameterError &e) {
    const std::string line = e.what();
    FUZZ_REQUIRE(line.compare(0, 14, "mscr_planner: ") == 0);
    FUZZ_REQUIRE(line.find('\n') == std::string::npos);
  }
  return 0;
}
