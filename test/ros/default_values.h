// config/default.yaml as rosparam uploads it, for the parameter checks tested without a master (the planner's and
// the simulator's).
#ifndef MSCR_TEST_ROS_DEFAULT_VALUES_H
#define MSCR_TEST_ROS_DEFAULT_VALUES_H

#include <cmath>

#include <xmlrpcpp/XmlRpcValue.h>

#include "mscr/mscr_design.h"

inline XmlRpc::XmlRpcValue defaultDesignValues()
{
  XmlRpc::XmlRpcValue v;
  XmlRpc::XmlRpcValue phi;
  phi.setSize(MSCR_DESIGN_DEFAULT_VOXELS);
  for (int i = 0; i < MSCR_DESIGN_DEFAULT_VOXELS; ++i) {
    const double x = mscr_design_default_phi[i];
    if (x == std::floor(x))
      phi[i] = static_cast<int>(x); // YAML's 0 and 1 are integers
    else
      phi[i] = x;
  }
  v["design"] = phi;
  v["length"] = 0.03;
  v["diameter"] = 0.003;
  v["matrix_shear_modulus"] = 400000.0;
  v["particle_magnetization"] = 640000.0;
  v["elements"] = 100;
  v["max_field"] = 0.08;
  v["force_min"] = 0.1;
  v["force_max"] = 0.4;
  return v;
}

#endif
