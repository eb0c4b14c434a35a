#include "sim_parameters.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "format.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_number.h"
#include "mscr/mscr_status.h"

namespace mscr_sim
{

namespace
{

using mscr_planner::format;
using mscr_planner::ParameterError;

// The planner's keys the simulator shares (besides the design's): the frame of the clamp, the advances and the
// navigation system.
const char* const kSharedKeys[] = {"frame_id",           "advance_min",   "advance_max",
                                   "system_calibration", "system_limits", "system_frame"};
// The simulator's own keys.
const char* const kSimKeys[] = {"stiffness_scale", "magnetization_scale", "field_offset", "tip_noise",
                                "latency",         "seed",                "publish_rate", "tip_frame_id"};
const char* const kDefaultTipFrameId = "mscr_sim_tip";
const double kLatencyMax = 10.0;       // [s] a longer delay is a unit mistake rather than a tracker
const double kPublishRateMax = 1000.0; // [Hz] the tracker's rate: above the command rate of any field controller

std::string bad(const std::string& key, const std::string& why) { return "mscr_sim: bad parameter ~" + key + ": " + why; }

// The planner's readers of a value, so that a number means the same to both.
const char* typeName(const XmlRpc::XmlRpcValue& v) { return mscr_planner::parameterTypeName(v); }
bool toDouble(const XmlRpc::XmlRpcValue& v, double* out) { return mscr_planner::parameterNumber(v, out); }

bool has(XmlRpc::XmlRpcValue& values, const char* key)
{
  return values.getType() == XmlRpc::XmlRpcValue::TypeStruct && values.hasMember(key);
}

// The number under key into *value when given, which must then satisfy ok(*value); otherwise ParameterError with
// `rule` (a sentence with one %g for the value).
template <class Ok>
void readNumber(XmlRpc::XmlRpcValue& values, const char* key, double* value, Ok ok, const std::string& rule)
{
  if (has(values, key) && !toDouble(values[key], value))
    throw ParameterError(bad(key, std::string("must be a number, not ") + typeName(values[key])));
  if (!std::isfinite(*value) || !ok(*value)) throw ParameterError(bad(key, format(rule.c_str(), *value)));
}

// [T] The offset: a list of three numbers, or the text 'X Y Z' of the launch file's argument.
void readOffset(XmlRpc::XmlRpcValue& values, double offset[3])
{
  const char* key = "field_offset";
  if (!has(values, key)) return;
  XmlRpc::XmlRpcValue v = values[key];
  std::vector<double> items;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < v.size(); ++i) {
      double x;
      if (!toDouble(v[i], &x))
        throw ParameterError(bad(key, format("item %d must be a number, not %s", i + 1, typeName(v[i]))));
      items.push_back(x);
    }
  } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    const std::string& text = static_cast<std::string&>(v);
    for (size_t at = text.find_first_not_of(" \t"); at != std::string::npos; at = text.find_first_not_of(" \t", at)) {
      const size_t end = std::min(text.find_first_of(" \t", at), text.size());
      double x;
      if (mscr_number_parse_span(text.data() + at, end - at, &x) != MSCR_OK)
        throw ParameterError(bad(key, "'" + text + "' must be three numbers 'X Y Z' [T]"));
      items.push_back(x);
      at = end;
    }
  } else {
    throw ParameterError(bad(key, std::string("must be a list [X, Y, Z] or the text 'X Y Z' [T], not ") + typeName(v)));
  }
  if (items.size() != 3) throw ParameterError(bad(key, format("must hold three numbers [T], not %zu", items.size())));
  for (int k = 0; k < 3; ++k)
    offset[k] = items[k];
}

}  // namespace

std::string forSim(const std::string& what)
{
  const std::string prefix = "mscr_planner:";
  return what.compare(0, prefix.size(), prefix) == 0 ? "mscr_sim:" + what.substr(prefix.size()) : "mscr_sim: " + what;
}

SimParameters checkSimParameters(const XmlRpc::XmlRpcValue& given)
{
  XmlRpc::XmlRpcValue values = given;
  if (values.getType() != XmlRpc::XmlRpcValue::TypeInvalid && values.getType() != XmlRpc::XmlRpcValue::TypeStruct)
    throw ParameterError(std::string("mscr_sim: the private parameters must be a mapping, not ") + typeName(values));
  // The design's keys and the shared ones go to the planner's check, the rest must be the simulator's.
  XmlRpc::XmlRpcValue planner;
  planner["workspace_map"] = false;  // the simulator computes no map: only the rod's bounds are checked
  if (values.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
    for (auto& member : values) {
      const std::string& key = member.first;
      bool shared = mscr_design_key_find(key.data(), key.size()) != nullptr;
      for (const char* k : kSharedKeys)
        shared = shared || key == k;
      bool own = false;
      for (const char* k : kSimKeys)
        own = own || key == k;
      if (shared) {
        planner[key] = member.second;
      } else if (!own) {
        std::string list;
        for (const mscr_design_key& k : mscr_design_keys)
          list += (list.empty() ? "" : ", ") + std::string(k.name);
        for (const char* k : kSharedKeys)
          list += std::string(", ") + k;
        for (const char* k : kSimKeys)
          list += std::string(", ") + k;
        throw ParameterError("mscr_sim: unknown parameter ~" + key + " (known: " + list + ")");
      }
    }
  }
  SimParameters out;
  try {
    out.design = mscr_planner::checkParameters(planner);
  } catch (const ParameterError& e) {
    throw ParameterError(forSim(e.what()));
  }
  const mscr_design& design = *out.design.design;

  readNumber(values, "stiffness_scale", &out.model.stiffness_scale, [](double x) { return x > 0.0; },
             "must be a positive finite factor on every EI (got %g)");
  readNumber(values, "magnetization_scale", &out.model.magnetization_scale, [](double x) { return x > 0.0; },
             "must be a positive finite factor on every A M (got %g)");
  readOffset(values, out.model.field_offset);
  const double* o = out.model.field_offset;
  const double offset = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
  if (!std::isfinite(offset) || offset > design.max_field)
    throw ParameterError(bad("field_offset", format("(%g, %g, %g) T must be finite and at most ~max_field %g T long "
                                                    "(a field in tesla, not millitesla)",
                                                    o[0], o[1], o[2], design.max_field)));
  const double length = design.material.length;
  readNumber(values, "tip_noise", &out.tip_noise, [length](double x) { return x >= 0.0 && x <= length; },
             format("must be a standard deviation in [0, %g] m, the catheter's length (got %%g m)", length));
  readNumber(values, "latency", &out.latency, [](double x) { return x >= 0.0 && x <= kLatencyMax; },
             format("must be in [0, %g] s (got %%g s)", kLatencyMax));
  readNumber(values, "publish_rate", &out.publish_rate, [](double x) { return x > 0.0 && x <= kPublishRateMax; },
             format("must be a rate in (0, %g] Hz (got %%g Hz)", kPublishRateMax));
  if (has(values, "seed")) {
    XmlRpc::XmlRpcValue v = values["seed"];
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt || static_cast<int>(v) < 0)
      throw ParameterError(bad("seed", std::string("must be an integer >= 0, not ") +
                                           (v.getType() == XmlRpc::XmlRpcValue::TypeInt
                                                ? format("%d", static_cast<int>(v))
                                                : std::string(typeName(v)))));
    out.seed = static_cast<unsigned long>(static_cast<int>(v));
  }
  out.tip_frame_id = kDefaultTipFrameId;
  if (has(values, "tip_frame_id")) {
    XmlRpc::XmlRpcValue v = values["tip_frame_id"];
    if (v.getType() != XmlRpc::XmlRpcValue::TypeString)
      throw ParameterError(bad("tip_frame_id", std::string("must be a string, not ") + typeName(v)));
    out.tip_frame_id = static_cast<std::string&>(v);
  }
  if (out.tip_frame_id.empty() || out.tip_frame_id[0] == '/' || out.tip_frame_id == out.design.frame_id)
    throw ParameterError(bad("tip_frame_id", "must be a frame name without a leading '/', other than ~frame_id (got '" +
                                                 out.tip_frame_id + "')"));
  return out;
}

}  // namespace mscr_sim
