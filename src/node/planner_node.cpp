#include "planner_node.h"

namespace mscr_planner
{

namespace
{

// [s] How often the node asks the ROS master whether it still knows the node (one small XML-RPC call on loopback):
// after a restart of the master, services, latched topics and parameters are found again within this period.
const double kMasterCheckPeriod = 1.0;

// One call for the whole namespace: the master answers with the mapping of every parameter below it (none: invalid).
XmlRpc::XmlRpcValue readValues(ros::NodeHandle& nh)
{
  XmlRpc::XmlRpcValue values;
  if (!nh.getParam(nh.getNamespace(), values)) values = XmlRpc::XmlRpcValue();
  return values;
}

}  // namespace

PlannerNode::PlannerNode(const ros::NodeHandle& private_nh)
    : nh_(private_nh), values_(readValues(nh_)), parameters_(checkParameters(values_))
{
  // The navigation system's files, read before anything is advertised: a bad one stops the node like a bad parameter.
  parameters_.system = loadSystem(parameters_);
  const std::string clicked_point_topic = parameters_.clicked_point_topic;
  const bool command_on_click = parameters_.command_on_click;
  core_.reset(new NodeCore(nh_, registry_, parameters_));
  execute_.reset(new ExecuteService(nh_, registry_, *core_, parameters_));
  reach_target_.reset(new ReachTargetService(nh_, registry_, *core_));
  workspace_.reset(new WorkspaceService(nh_, registry_, *core_, parameters_));
  reach_.reset(new ReachService(nh_, registry_, *core_, *workspace_, parameters_));
  equilibria_.reset(new EquilibriumServices(nh_, registry_, *core_));
  plan_.reset(new PlanService(nh_, registry_, *core_));
  master_watch_.reset(
      new MasterWatch(nh_, registry_, nh_.getNamespace(), values_, ros::WallDuration(kMasterCheckPeriod)));
  const NodeCore& c = *core_;
  std::string clicks = "ignored";
  for (const auto& topic : registry_.subscriptions())
    if (!clicked_point_topic.empty() && topic.first == nh_.resolveName(clicked_point_topic))
      clicks = "on " + topic.first + (command_on_click ? " (commanded)" : " (previewed)");
  ROS_INFO("mscr_planner: %zu voxels, K = %zu (%s scheme), max_field %g T, force band [%g, %g] N, advances [%g, %g] "
           "m%s, frame '%s', clicked points %s, navigation system %s",
           c.design->n_voxels, c.rod->n_elements, mscr_scheme_name(c.rod->scheme), c.design->max_field,
           c.design->force_min, c.design->force_max,
           c.advance_min, c.advance_max, c.shaft.rigid ? " (rigid shaft)" : "", c.frame_id.c_str(),
           clicked_point_topic.empty() ? "ignored" : clicks.c_str(), c.system->describe().c_str());
  // Last, so that nothing can throw once the thread runs (a joinable thread must not be destroyed).
  workspace_->start();
}

}  // namespace mscr_planner
