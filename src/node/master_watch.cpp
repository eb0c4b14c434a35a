#include "master_watch.h"

#include <ros/connection_manager.h>
#include <ros/network.h>
#include <ros/xmlrpc_manager.h>

namespace mscr_planner {

MasterWatch::MasterWatch(ros::NodeHandle &nh, std::vector<std::pair<std::string, std::string>> topics,
                         std::vector<std::pair<std::string, std::string>> subscriptions,
                         std::vector<std::string> services, ros::WallDuration period)
    : topics_(std::move(topics)), subscriptions_(std::move(subscriptions)), services_(std::move(services))
{
  timer_ = nh.createWallTimer(period, &MasterWatch::check, this);
}

void MasterWatch::check(const ros::WallTimerEvent &)
{
  if (services_.empty()) return;
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = services_.front();
  // Fails both when no master answers and when the master does not know the service; only the second is ours to fix.
  if (ros::master::execute("lookupService", args, result, payload, false)) return;
  if (!ros::master::check()) return; // no master yet: ask again at the next period
  if (reRegister()) {
    ++re_registrations_;
    ROS_INFO("mscr_planner: the ROS master at %s did not know this node: registered %zu topics, %zu subscriptions and "
             "%zu services again",
             ros::master::getURI().c_str(), topics_.size(), subscriptions_.size(), services_.size());
  }
}

bool MasterWatch::reRegister()
{
  const std::string caller_api = ros::XMLRPCManager::instance()->getServerURI();
  const std::string service_api =
      "rosrpc://" + ros::network::getHost() + ":" + std::to_string(ros::ConnectionManager::instance()->getTCPPort());
  bool ok = true;
  for (const auto &topic : topics_) {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    args[1] = topic.first;
    args[2] = topic.second;
    args[3] = caller_api;
    ok = ros::master::execute("registerPublisher", args, result, payload, false) && ok;
  }
  // The master answers with the publishers it knows, who were connected before the restart (roscpp keeps their
  // connections); the ones that start later are announced to the node by the master (publisherUpdate).
  for (const auto &topic : subscriptions_) {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    args[1] = topic.first;
    args[2] = topic.second;
    args[3] = caller_api;
    ok = ros::master::execute("registerSubscriber", args, result, payload, false) && ok;
  }
  // The service asked about goes last and only when everything else is registered, so that a master that knows it
  // knows the rest.
  for (size_t i = services_.size(); ok && i-- > 0;) {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    args[1] = services_[i];
    args[2] = service_api;
    args[3] = caller_api;
    ok = ros::master::execute("registerService", args, result, payload, false);
  }
  if (!ok) ROS_WARN("mscr_planner: registering with the ROS master again failed in part; trying again shortly");
  return ok;
}

} // namespace mscr_planner
