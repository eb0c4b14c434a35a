// The node's private parameters, checked before anything is advertised. The check works on the parameters as one
// XmlRpc mapping (what the master holds under the node's namespace, fetched by the node in one call), so that it needs
// neither a running master nor roscpp, only xmlrpcpp, and can be fed any value, as its fuzz target does.
#ifndef MSCR_PLANNER_NODE_PARAMETERS_H
#define MSCR_PLANNER_NODE_PARAMETERS_H

#include <memory>
#include <stdexcept>
#include <string>

#include <xmlrpcpp/XmlRpcValue.h>

#include "mscr/mscr_catheter.h"
#include "mscr/mscr_design.h"
#include "mscr/mscr_params.h"
#include "mscr/mscr_path.h"
#include "mscr/mscr_rod.h"
#include "mscr/mscr_scratch.h"
#include "mscr/mscr_space.h"
#include "mscr/mscr_state.h"
#include "mscr/mscr_system.h"
#include "mscr/mscr_workspace_map.h"

namespace mscr_planner {

// A private parameter that cannot be used; what() is the one line the node prints before it exits. A value quoted in
// it may hold control characters (a newline in a string parameter): they are written as \xNN, so that it stays one
// line.
class ParameterError : public std::runtime_error {
public:
  explicit ParameterError(const std::string &what) : std::runtime_error(oneLine(what)) {}

private:
  static std::string oneLine(const std::string &text)
  {
    static const char digits[] = "0123456789abcdef";
    std::string out;
    for (const char c : text) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7f)
        out += std::string("\\x") + digits[u >> 4] + digits[u & 15];
      else
        out += c;
    }
    return out;
  }
};

// Owners of the core objects, so that each is freed exactly once whatever path the constructor takes.
struct CoreDeleter {
  void operator()(mscr_catheter *c) const { mscr_catheter_free(c); }
  void operator()(mscr_design *d) const { mscr_design_free(d); }
  void operator()(mscr_rod *r) const { mscr_rod_free(r); }
  void operator()(mscr_scratch *w) const { mscr_scratch_free(w); }
  void operator()(mscr_state *s) const { mscr_state_free(s); }
  void operator()(mscr_workspace_map *m) const { mscr_workspace_map_free(m); }
  void operator()(mscr_space_map *m) const { mscr_space_map_free(m); }
  void operator()(mscr_path_plan *p) const { mscr_path_plan_free(p); }
  void operator()(mscr_path_track *t) const { mscr_path_track_free(t); }
  void operator()(mscr_system *s) const { mscr_system_free(s); }
  void operator()(mscr_field_limit *l) const { mscr_field_limit_free(l); }
};
using CatheterPtr = std::unique_ptr<mscr_catheter, CoreDeleter>;
using DesignPtr = std::unique_ptr<mscr_design, CoreDeleter>;
using RodPtr = std::unique_ptr<mscr_rod, CoreDeleter>;
using ScratchPtr = std::unique_ptr<mscr_scratch, CoreDeleter>;
using StatePtr = std::unique_ptr<mscr_state, CoreDeleter>;
using PlanPtr = std::unique_ptr<mscr_path_plan, CoreDeleter>;
using TrackPtr = std::unique_ptr<mscr_path_track, CoreDeleter>;
using SystemPtr = std::unique_ptr<mscr_system, CoreDeleter>;
using FieldLimitPtr = std::unique_ptr<mscr_field_limit, CoreDeleter>;

// Everything the parameters decide, checked.
struct NodeParameters {
  DesignPtr design;            // the design file's keys, as mscr_design_check accepts them
  RodPtr rod;                  // built from design with params
  mscr_params params;          // the core's defaults with the design's elements and max_field
  std::string frame_id;        // ~frame_id, default "mscr_base"
  bool workspace_map = true;   // ~workspace_map
  mscr_workspace_map_spec map; // the core's defaults with the design's max_field and force_min and the ~workspace_*
                               // steps; checked even when the map is off
  mscr_shaft shaft;            // the design's shaft (~shaft_*), its defaults resolved against the material
  mscr_space_map_spec section; // the map in space the map's thread computes: map's grid over [advance_min,
                               // advance_max] on shaft; within the core's work bounds when the map is on
  double advance_min = 0.0;    // [m] ~advance_min: the advances the node may plan with (default: the design's advance)
  double advance_max = 0.0;    // [m] ~advance_max (default: the design's advance)
  double transform_timeout = 0.2;  // [s] ~transform_timeout: longest wait for a target's transform
  std::string clicked_point_topic; // ~clicked_point_topic, default "/clicked_point"; empty: no subscription
  double click_press_force = 0.0;  // [N] ~click_press_force: the press force of a clicked target (0: none)
  bool command_on_click = false;   // ~command_on_click: a clicked target also publishes ~field_command
  mscr_path_spec path;             // the core's defaults with the shaft and ~max_field_rate [T/s], ~max_turn_rate
                                   // [rad/s], ~max_advance_rate [m/s]
  double command_rate = 100.0;     // [Hz] ~command_rate: the rate ~execute streams ~field_command at
  std::string system_calibration;  // ~system_calibration: the navigation system's calibration file (empty: ideal)
  std::string system_limits;       // ~system_limits: its limits file (empty: no limits; needs system_calibration)
  std::string system_frame;        // ~system_frame, default "mns": the frame of the calibration
  double uniform_tolerance = 5e-4; // [m] ~uniform_tolerance: the uniform model's tip error that /diagnostics warns
                                   // beyond, with a system of coils (uniform_check.h)
  bool uniform_model = false;      // ~uniform_model: with a system of coils, ~reach and ~contact answer with the
                                   // uniform-field model of the field at the clamp instead of the 3-D rod in the
                                   // coils' field (reach3_service.h), for comparison
  SystemPtr system;                // the system those files make, or the ideal one (loadSystem, system.h); not set
                                   // by checkParameters, which reads no file
};

// Check the private parameters given as a mapping from key to value (the keys of a design file: design is required,
// the others default as in mscr_design_alloc; then the node's own keys; unknown keys are refused), so that the node
// accepts what `mscr --design-file` accepts. Throws ParameterError naming the bad parameter, std::bad_alloc when
// memory runs out; never needs a master.
NodeParameters checkParameters(const XmlRpc::XmlRpcValue &values);

// How the parameters' values are read, for the simulator's own keys too: "a number", "a list", ... for the refusals,
// and a number from an integer, a double, or a string in the project's strict grammar (mscr_number.h: rosparam reads
// 3e-2 as a string); false for anything else.
const char *parameterTypeName(const XmlRpc::XmlRpcValue &value);
bool parameterNumber(const XmlRpc::XmlRpcValue &value, double *out);

} // namespace mscr_planner

#endif // MSCR_PLANNER_NODE_PARAMETERS_H
