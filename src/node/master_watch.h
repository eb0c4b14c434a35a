// Surviving a restart of the ROS master. roscpp registers publishers and services with the master once, when they are
// advertised, and never again: a master that is killed and started anew knows nothing of the node, so new clients
// find no services and new subscribers no latched topics, although the node still serves both. MasterWatch asks the
// master at a fixed period whether it still knows one of the node's services and, when a master answers that does
// not, registers every publisher, subscription and service of the node with it again (the master API's
// registerPublisher, registerSubscriber and registerService, with the node's own URIs), so that publishers started
// after the restart are connected to the node's subscriptions too. The publishers keep their latched messages, and
// connected clients, subscribers and publishers keep their connections: nothing is advertised anew.
#ifndef MSCR_PLANNER_NODE_MASTER_WATCH_H
#define MSCR_PLANNER_NODE_MASTER_WATCH_H

#include <string>
#include <utility>
#include <vector>

#include <ros/ros.h>

namespace mscr_planner {

class MasterWatch {
public:
  // topics: (resolved name, message type) of each publisher to register again; subscriptions: the same of each
  // subscription; services: resolved names. The first service is the one asked about. Starts a wall timer on nh's
  // callback queue with this period.
  MasterWatch(ros::NodeHandle &nh, std::vector<std::pair<std::string, std::string>> topics,
              std::vector<std::pair<std::string, std::string>> subscriptions, std::vector<std::string> services,
              ros::WallDuration period);

  // Times the node registered again with a master that had forgotten it.
  unsigned reRegistrations() const { return re_registrations_; }

private:
  void check(const ros::WallTimerEvent &);
  bool reRegister();

  std::vector<std::pair<std::string, std::string>> topics_;
  std::vector<std::pair<std::string, std::string>> subscriptions_;
  std::vector<std::string> services_;
  ros::WallTimer timer_;
  unsigned re_registrations_ = 0;
};

} // namespace mscr_planner

#endif // MSCR_PLANNER_NODE_MASTER_WATCH_H
