#include "parameters.h"

#include <cmath>
#include <new>
#include <vector>

#include "format.h"
#include "mscr/mscr_number.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_status.h"

namespace mscr_planner {

namespace {

// The node's own keys; those of the design are the core's table, mscr_design_keys, shared with the design files.
const char *const kNodeKeys[] = {
    "frame_id",       "workspace_map",     "workspace_field_step", "workspace_angle_step", "advance_min",
    "advance_max",    "transform_timeout", "clicked_point_topic",  "click_press_force",    "command_on_click",
    "max_field_rate", "max_turn_rate",     "max_advance_rate",
    "system_calibration", "system_limits", "system_frame", "command_rate", "max_current_rate",
    "uniform_tolerance", "uniform_model"};
const char *const kDefaultFrameId = "mscr_base";
const char *const kDefaultClickedPointTopic = "/clicked_point";
const char *const kDefaultSystemFrame = "mns";
// [s] The longest wait for a transform the node accepts: a request waits this long at most, while other requests are
// served beside it.
const double kTransformTimeoutMax = 10.0;
// [Hz] The rates ~execute may stream at: at least one command a second, and at most one a millisecond, which the
// stream's wall-clock deadlines keep (docs/node.md, "Executing a trajectory").
const double kCommandRateMin = 1.0, kCommandRateMax = 1000.0;

const char *typeName(const XmlRpc::XmlRpcValue &v)
{
  static const struct {
    XmlRpc::XmlRpcValue::Type type;
    const char *name;
  } names[] = {{XmlRpc::XmlRpcValue::TypeBoolean, "a boolean"}, {XmlRpc::XmlRpcValue::TypeInt, "an integer"},
               {XmlRpc::XmlRpcValue::TypeDouble, "a number"},   {XmlRpc::XmlRpcValue::TypeString, "a string"},
               {XmlRpc::XmlRpcValue::TypeArray, "a list"},      {XmlRpc::XmlRpcValue::TypeStruct, "a mapping"}};
  for (const auto &n : names)
    if (n.type == v.getType()) return n.name;
  return "an unsupported value";
}

// A number from an integer, a double, or a string: YAML 1.1 (rosparam) reads an exponent without a decimal point
// such as 3e-2 as a string, while the design file loader reads it as a number. The string is read in the loader's
// grammar (mscr_number.h), so that text such as "nan" or "0x1p-5" is refused here as it is there.
bool toDouble(XmlRpc::XmlRpcValue v, double *out)
{
  switch (v.getType()) {
  case XmlRpc::XmlRpcValue::TypeInt:
    *out = static_cast<int>(v);
    return true;
  case XmlRpc::XmlRpcValue::TypeDouble:
    *out = static_cast<double>(v);
    return true;
  case XmlRpc::XmlRpcValue::TypeString: {
    const std::string &text = static_cast<std::string &>(v);
    return mscr_number_parse_span(text.data(), text.size(), out) == MSCR_OK;
  }
  default:
    return false;
  }
}

std::string badParameter(const std::string &key, const std::string &why)
{
  return "mscr_planner: bad parameter ~" + key + ": " + why;
}

// The parameters as a mapping, read-only: XmlRpcValue gives members only through a non-const operator[].
class Values {
public:
  explicit Values(const XmlRpc::XmlRpcValue &values) : values_(values)
  {
    if (values_.getType() == XmlRpc::XmlRpcValue::TypeInvalid) return; // none at all
    if (values_.getType() != XmlRpc::XmlRpcValue::TypeStruct)
      throw ParameterError(std::string("mscr_planner: the private parameters must be a mapping, not ") +
                           typeName(values_));
  }
  const XmlRpc::XmlRpcValue *find(const std::string &key)
  {
    if (values_.getType() != XmlRpc::XmlRpcValue::TypeStruct || !values_.hasMember(key)) return nullptr;
    return &values_[key];
  }
  std::vector<std::string> keys() const
  {
    std::vector<std::string> out;
    if (values_.getType() == XmlRpc::XmlRpcValue::TypeStruct)
      for (const auto &member : values_)
        out.push_back(member.first);
    return out;
  }

private:
  XmlRpc::XmlRpcValue values_;
};

void readNumber(Values &values, const char *key, double *value)
{
  const XmlRpc::XmlRpcValue *v = values.find(key);
  if (!v) return; // keep the default
  if (!toDouble(*v, value))
    throw ParameterError(badParameter(key, std::string("must be a number, not ") + typeName(*v)));
}

// A string parameter, when given.
void readString(Values &values, const char *key, std::string *value)
{
  const XmlRpc::XmlRpcValue *v = values.find(key);
  if (!v) return;
  if (v->getType() != XmlRpc::XmlRpcValue::TypeString)
    throw ParameterError(badParameter(key, std::string("must be a string, not ") + typeName(*v)));
  XmlRpc::XmlRpcValue text = *v;
  *value = static_cast<std::string &>(text);
}

// A boolean parameter, when given.
void readBool(Values &values, const char *key, bool *value)
{
  const XmlRpc::XmlRpcValue *v = values.find(key);
  if (!v) return;
  if (v->getType() != XmlRpc::XmlRpcValue::TypeBoolean)
    throw ParameterError(badParameter(key, std::string("must be true or false, not ") + typeName(*v)));
  XmlRpc::XmlRpcValue flag = *v;
  *value = static_cast<bool>(flag);
}

void checkKnownKeys(const Values &values)
{
  for (const std::string &key : values.keys()) {
    bool known = false;
    std::string list;
    auto consider = [&](const char *k) {
      known = known || key == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    };
    for (const mscr_design_key &k : mscr_design_keys)
      consider(k.name);
    for (const char *k : kNodeKeys)
      consider(k);
    if (!known) throw ParameterError("mscr_planner: unknown parameter ~" + key + " (known: " + list + ")");
  }
}

// Replace each occurrence of from in text by to.
std::string replaceAll(std::string text, const std::string &from, const std::string &to)
{
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// The design's volume fractions (key, of kind MSCR_DESIGN_KEY_PHI_LIST) into a new design of that many voxels.
DesignPtr readPhiList(Values &values, const mscr_design_key &key)
{
  const XmlRpc::XmlRpcValue *found = values.find(key.name);
  if (!found) {
    // Required, as in a design file: a node started without its design file must not run on a default.
    throw ParameterError(std::string("mscr_planner: missing parameter ~") + key.name +
                         ": load a design file (planner.launch design:=FILE)");
  }
  XmlRpc::XmlRpcValue phi = *found;
  if (phi.getType() != XmlRpc::XmlRpcValue::TypeArray)
    throw ParameterError(
        badParameter(key.name, std::string("must be a list of volume fractions, not ") + typeName(phi)));
  if (phi.size() == 0) throw ParameterError(badParameter(key.name, "must list at least one volume fraction"));
  DesignPtr design(mscr_design_alloc(static_cast<size_t>(phi.size())));
  if (!design) throw std::bad_alloc();
  for (int i = 0; i < phi.size(); ++i)
    if (!toDouble(phi[i], &design->phi[i]))
      throw ParameterError(badParameter(key.name, format("item %d must be a number, not %s", i + 1, typeName(phi[i]))));
  return design;
}

// One number or count key into design, when given (otherwise it keeps its default, as in a design file).
void readDesignValue(Values &values, const mscr_design_key &key, mscr_design *design)
{
  const XmlRpc::XmlRpcValue *found = values.find(key.name);
  if (!found) return;
  XmlRpc::XmlRpcValue v = *found;
  char why[256];
  mscr_status st;
  if (key.kind == MSCR_DESIGN_KEY_COUNT) {
    // A design file takes digits only: 100.0 is not a count there, nor here.
    if (v.getType() != XmlRpc::XmlRpcValue::TypeInt)
      throw ParameterError(badParameter(key.name, std::string("must be an integer, not ") + typeName(v)));
    st = mscr_design_set_number(design, key.name, static_cast<int>(v), why, sizeof why);
  } else if (key.kind == MSCR_DESIGN_KEY_SWITCH && v.getType() == XmlRpc::XmlRpcValue::TypeBoolean) {
    // A design file's true or false, which rosparam hands over as a boolean.
    st = mscr_design_set_number(design, key.name, static_cast<bool>(v) ? 1.0 : 0.0, why, sizeof why);
  } else if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
    const std::string &text = static_cast<std::string &>(v);
    st = mscr_design_set_text(design, key.name, text.data(), text.size(), why, sizeof why);
  } else {
    double x;
    if (!toDouble(v, &x))
      throw ParameterError(badParameter(key.name, std::string("must be a number, not ") + typeName(v)));
    st = mscr_design_set_number(design, key.name, x, why, sizeof why);
  }
  if (st != MSCR_OK) throw ParameterError(badParameter(key.name, why));
}

DesignPtr readDesign(Values &values)
{
  checkKnownKeys(values);
  // The volume fractions first: their number is the voxel count of the design that the other keys fill.
  DesignPtr design;
  for (const mscr_design_key &key : mscr_design_keys)
    if (key.kind == MSCR_DESIGN_KEY_PHI_LIST) design = readPhiList(values, key);
  for (const mscr_design_key &key : mscr_design_keys)
    if (key.kind != MSCR_DESIGN_KEY_PHI_LIST) readDesignValue(values, key, design.get());
  char why[256];
  if (mscr_design_check(design.get(), why, sizeof why) != MSCR_OK)
    throw ParameterError(std::string("mscr_planner: bad design parameters: ") + why);
  return design;
}

} // namespace

const char *parameterTypeName(const XmlRpc::XmlRpcValue &value) { return typeName(value); }

bool parameterNumber(const XmlRpc::XmlRpcValue &value, double *out) { return toDouble(value, out); }

NodeParameters checkParameters(const XmlRpc::XmlRpcValue &given)
{
  Values values(given);
  NodeParameters out;
  out.design = readDesign(values);
  const mscr_design &design = *out.design;

  out.frame_id = kDefaultFrameId;
  readString(values, "frame_id", &out.frame_id);
  if (out.frame_id.empty() || out.frame_id[0] == '/')
    throw ParameterError(
        badParameter("frame_id", "must be a non-empty frame name without a leading '/' (got '" + out.frame_id + "')"));
  out.clicked_point_topic = kDefaultClickedPointTopic;
  readString(values, "clicked_point_topic", &out.clicked_point_topic);
  readBool(values, "command_on_click", &out.command_on_click);
  readNumber(values, "transform_timeout", &out.transform_timeout);
  if (!(out.transform_timeout >= 0.0 && out.transform_timeout <= kTransformTimeoutMax))
    throw ParameterError(badParameter(
        "transform_timeout", format("must be in [0, %g] s (got %g s)", kTransformTimeoutMax, out.transform_timeout)));
  readNumber(values, "click_press_force", &out.click_press_force);
  if (!(out.click_press_force == 0.0 ||
        (out.click_press_force >= design.force_min && out.click_press_force <= design.force_max)))
    throw ParameterError(
        badParameter("click_press_force", format("must be 0 (no press) or in the force band [%g, "
                                                 "%g] N (got %g N)",
                                                 design.force_min, design.force_max, out.click_press_force)));

  mscr_params_default(&out.params);
  out.params.elements = design.elements;
  // The design's key scheme (which is also ~scheme), else the navigation answers' default.
  out.params.scheme = mscr_design_scheme(&design, MSCR_SCHEME_NAVIGATION);
  out.params.max_field = design.max_field;
  char why[256];
  if (mscr_params_check(&out.params, why, sizeof why) != MSCR_OK)
    throw ParameterError(std::string("mscr_planner: bad solver parameters: ") + why);

  readBool(values, "workspace_map", &out.workspace_map);
  mscr_workspace_map_spec_default(&out.map);
  out.map.max_field = design.max_field;
  out.map.force_min = design.force_min;
  readNumber(values, "workspace_field_step", &out.map.field_step);
  readNumber(values, "workspace_angle_step", &out.map.angle_step);
  // Checked even when the map is off, so that a bad value is found when it is written, not when the map is turned on.
  if (mscr_workspace_map_spec_check(&out.map, &out.params, why, sizeof why) != MSCR_OK) {
    std::string text =
        replaceAll(replaceAll(why, "field_step", "~workspace_field_step"), "angle_step", "~workspace_angle_step");
    if (text.find("~workspace_") == std::string::npos)
      text +=
          format(" (~workspace_field_step %g T, ~workspace_angle_step %g rad)", out.map.field_step, out.map.angle_step);
    throw ParameterError("mscr_planner: bad workspace map parameters: " + text);
  }

  mscr_rod *rod = nullptr;
  if (mscr_rod_from_design(&design.material, design.phi, design.n_voxels, &out.params, &rod, why, sizeof why) !=
      MSCR_OK)
    throw ParameterError(std::string("mscr_planner: bad design parameters: ") + why);
  out.rod.reset(rod);

  // The range of advances: the design's advance unless given. The shaft was checked with the design
  // (mscr_design_check, as for a design file); the longest advance must be one that mscr_rod_advance builds.
  mscr_design_shaft(&design, &out.shaft);
  out.advance_min = out.advance_max = design.advance;
  readNumber(values, "advance_min", &out.advance_min);
  readNumber(values, "advance_max", &out.advance_max);
  for (const char *key : {"advance_min", "advance_max"}) {
    const double a = std::string(key) == "advance_min" ? out.advance_min : out.advance_max;
    if (!(std::isfinite(a) && a >= 0.0))
      throw ParameterError(badParameter(key, format("must be a finite length >= 0 (got %g m)", a)));
  }
  if (out.advance_max < out.advance_min)
    throw ParameterError(
        badParameter("advance_max", format("%g m is below ~advance_min %g m", out.advance_max, out.advance_min)));
  // The kit refuses a rod of more than MSCR_ELEMENTS_MAX elements, with the count and the bound.
  if (mscr_catheter_check(out.rod.get(), &out.shaft, out.advance_max, why, sizeof why) != MSCR_OK)
    throw ParameterError(badParameter("advance_max", why));
  // The map's work grows with the rod's elements: the maps of the section in space up to advance_max must stay
  // within the core's bounds, checked here rather than found failing in the map's thread.
  mscr_space_map_spec_default(&out.section, &design.material);
  out.section.map = out.map;
  out.section.advance_min = out.advance_min;
  out.section.advance_max = out.advance_max;
  out.section.shaft = out.shaft;
  if (out.workspace_map) {
    if (mscr_space_map_work_check(&out.section, out.rod.get(), why, sizeof why) != MSCR_OK)
      throw ParameterError(badParameter(
          "advance_max", format("%g m makes the workspace map too large: %s; shorten ~advance_max, coarsen "
                                "~workspace_field_step or ~workspace_angle_step, or set ~workspace_map false",
                                out.advance_max, why)));
  }

  // The rate limits of the field system, for ~plan: the core's defaults unless given.
  mscr_path_spec_default(&out.path, &design.material);
  out.path.shaft = out.shaft;
  const struct {
    const char *key;
    double *value;
    const char *unit;
  } rates[] = {{"max_field_rate", &out.path.max_field_rate, "T/s"},
               {"max_turn_rate", &out.path.max_turn_rate, "rad/s"},
               {"max_advance_rate", &out.path.max_advance_rate, "m/s"}};
  for (const auto &rate : rates) {
    readNumber(values, rate.key, rate.value);
    if (!(std::isfinite(*rate.value) && *rate.value > 0.0))
      throw ParameterError(
          badParameter(rate.key, format("must be a positive finite rate (got %g %s)", *rate.value, rate.unit)));
  }
  // The coils' slew [A/s], for ~plan with a navigation system of coils: none unless given.
  readNumber(values, "max_current_rate", &out.path.max_current_rate);
  if (!(out.path.max_current_rate > 0.0) || std::isnan(out.path.max_current_rate))
    throw ParameterError(badParameter(
        "max_current_rate", format("must be a positive rate (got %g A/s)", out.path.max_current_rate)));
  if (mscr_path_spec_check(&out.path, why, sizeof why) != MSCR_OK)
    throw ParameterError(std::string("mscr_planner: bad path parameters: ") + why);
  readNumber(values, "command_rate", &out.command_rate);
  if (!(out.command_rate >= kCommandRateMin && out.command_rate <= kCommandRateMax))
    throw ParameterError(badParameter("command_rate", format("must be in [%g, %g] Hz (got %g Hz)", kCommandRateMin,
                                                             kCommandRateMax, out.command_rate)));

  // The navigation system's files, read by loadSystem (system.h); here only their names and its frame.
  readString(values, "system_calibration", &out.system_calibration);
  readString(values, "system_limits", &out.system_limits);
  if (out.system_calibration.empty() && !out.system_limits.empty())
    throw ParameterError(badParameter("system_limits", "'" + out.system_limits +
                                                           "' needs ~system_calibration, the calibration of the coils "
                                                           "it limits (empty: the ideal system, which has no coils)"));
  out.system_frame = kDefaultSystemFrame;
  readString(values, "system_frame", &out.system_frame);
  if (out.system_frame.empty() || out.system_frame[0] == '/')
    throw ParameterError(badParameter(
        "system_frame", "must be a non-empty frame name without a leading '/' (got '" + out.system_frame + "')"));
  // Checked with the ideal system too, which has no use for it, so that a bad value is found when it is written.
  readNumber(values, "uniform_tolerance", &out.uniform_tolerance);
  if (!(std::isfinite(out.uniform_tolerance) && out.uniform_tolerance > 0.0))
    throw ParameterError(badParameter(
        "uniform_tolerance", format("must be a positive finite distance (got %g m)", out.uniform_tolerance)));
  // Checked with the ideal system too, whose answers are uniform whatever it says.
  readBool(values, "uniform_model", &out.uniform_model);
  return out;
}

} // namespace mscr_planner
