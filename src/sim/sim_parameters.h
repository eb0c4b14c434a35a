// The simulator's private parameters, checked before anything is advertised. Like the planner's, the check works on
// the parameters as one XmlRpc mapping, so that it needs no master. The design's keys and the advances are checked by
// the planner's own check (src/node/parameters.h), so that the simulator accepts exactly the design files the
// planner accepts; the simulator's own keys are checked here.
#ifndef MSCR_PLANNER_SIM_SIM_PARAMETERS_H
#define MSCR_PLANNER_SIM_SIM_PARAMETERS_H

#include <string>

#include <xmlrpcpp/XmlRpcValue.h>

#include "parameters.h"
#include "sim_catheter.h"

namespace mscr_sim
{

struct SimParameters {
  mscr_planner::NodeParameters design;  // the design, its rod (unscaled), solver parameters, path spec, advances, and
                                        // ~frame_id (default mscr_base), as the planner reads them
  SimModel model;                       // ~stiffness_scale, ~magnetization_scale, ~field_offset
  double tip_noise = 0.0;               // [m] ~tip_noise: sigma of the Gaussian noise on each coordinate of the tip
  double latency = 0.0;                 // [s] ~latency: a state is measured this long after it was reached
  unsigned long seed = 0;               // ~seed: of the noise's generator
  double publish_rate = 50.0;           // [Hz] ~publish_rate: how often the measured tip is published
  std::string tip_frame_id;             // ~tip_frame_id, default "mscr_sim_tip": the tf frame of the measured tip
};

// Check the private parameters: the keys of a design file, ~frame_id, ~advance_min, ~advance_max and the navigation
// system's ~system_calibration, ~system_limits and ~system_frame as the planner reads them (its files are read by the
// node), and the simulator's own keys; unknown keys are refused. Throws mscr_planner::ParameterError with the one line
// "mscr_sim: ..." that names the bad parameter, std::bad_alloc when memory runs out.
SimParameters checkSimParameters(const XmlRpc::XmlRpcValue& values);

// A refusal of the planner's check ("mscr_planner: ...") in the simulator's name ("mscr_sim: ...").
std::string forSim(const std::string& planner_refusal);

}  // namespace mscr_sim

#endif  // MSCR_PLANNER_SIM_SIM_PARAMETERS_H
