// The mscr_planner node: reads and validates its private parameters and puts its rooms together: the core objects
// they share (NodeCore), the service adapters (services.h), and the master watch, which registers again with a
// restarted master everything the rooms advertised. The physics and the planning rules are in the core.
#ifndef MSCR_PLANNER_NODE_PLANNER_NODE_H
#define MSCR_PLANNER_NODE_PLANNER_NODE_H

#include <memory>

#include <ros/ros.h>

#include "execute_service.h"
#include "master_watch.h"
#include "node_core.h"
#include "reach_target_service.h"
#include "services.h"

namespace mscr_planner
{

class PlannerNode
{
public:
  // Reads and validates the parameters (checkParameters), allocates the core objects once, advertises, and starts the
  // workspace map in a background thread. Throws ParameterError. The services may be called from several threads at
  // once.
  explicit PlannerNode(const ros::NodeHandle& private_nh);

  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;

private:
  ros::NodeHandle nh_;
  XmlRpc::XmlRpcValue values_;  // the private parameters as read at startup, put back after a restart of the master
  NodeParameters parameters_;
  Registry registry_;
  // Destroyed in the reverse order: the master watch and the services before the workspace map's thread (which the
  // workspace service cancels and joins) and the core objects that all of them use.
  std::unique_ptr<NodeCore> core_;
  // Destroyed after every service that commands a field or sends it a goal (they call it through core_).
  std::unique_ptr<ExecuteService> execute_;
  std::unique_ptr<ReachTargetService> reach_target_;  // a client of ~execute: destroyed before it
  std::unique_ptr<WorkspaceService> workspace_;
  std::unique_ptr<ReachService> reach_;
  std::unique_ptr<EquilibriumServices> equilibria_;
  std::unique_ptr<PlanService> plan_;
  std::unique_ptr<MasterWatch> master_watch_;
};

}  // namespace mscr_planner

#endif  // MSCR_PLANNER_NODE_PLANNER_NODE_H
