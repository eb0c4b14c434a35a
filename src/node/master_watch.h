// Surviving a restart of the ROS master. roscpp registers publishers and services with the master once, when they are
// advertised, and never again, and a new master holds no parameters: a master that is killed and started anew knows
// nothing of the node, so new clients find no services, new subscribers no latched topics and `rosparam get` no
// private parameters, although the node still serves with them. MasterWatch asks the master at a fixed period whether
// it still knows one of the node's services and, when a master answers that does not, puts the node's private
// parameters back (as the node read them at startup) and registers every publisher, subscription and service of the
// node with it again (the master API's setParam, registerPublisher, registerSubscriber and registerService, with the
// node's own URIs), so that publishers started after the restart are connected to the node's subscriptions too. The
// publishers keep their latched messages, and connected clients, subscribers and publishers keep their connections:
// nothing is advertised anew.
//
// What is registered again is what the node advertised through a Registry: every publisher, subscription and service
// goes through it, so the list cannot fall behind the node.
#ifndef MSCR_PLANNER_NODE_MASTER_WATCH_H
#define MSCR_PLANNER_NODE_MASTER_WATCH_H

#include <string>
#include <utility>
#include <vector>

#include <ros/ros.h>

namespace mscr_planner {

// Advertises and subscribes on behalf of the node and records each (resolved name, message type), for MasterWatch.
class Registry {
public:
  using Topic = std::pair<std::string, std::string>;

  template <class M>
  ros::Publisher advertise(ros::NodeHandle &nh, const std::string &topic, uint32_t queue_size, bool latch)
  {
    ros::Publisher p = nh.advertise<M>(topic, queue_size, latch);
    publishers_.push_back({p.getTopic(), ros::message_traits::datatype<M>()});
    return p;
  }
  // A service server already advertised (nh.advertiseService), recorded.
  ros::ServiceServer service(ros::ServiceServer s)
  {
    services_.push_back(s.getService());
    return s;
  }
  // A subscription of messages M already made (nh.subscribe), recorded.
  template <class M> ros::Subscriber subscription(ros::Subscriber s)
  {
    subscriptions_.push_back({s.getTopic(), ros::message_traits::datatype<M>()});
    return s;
  }

  // A publisher (publisher true) or subscription that a library made by itself (actionlib's server), recorded by its
  // resolved topic and message type.
  void record(bool publisher, const std::string &topic, const std::string &type)
  {
    (publisher ? publishers_ : subscriptions_).push_back({topic, type});
  }

  const std::vector<Topic> &publishers() const { return publishers_; }
  const std::vector<Topic> &subscriptions() const { return subscriptions_; }
  const std::vector<std::string> &services() const { return services_; }

private:
  std::vector<Topic> publishers_, subscriptions_;
  std::vector<std::string> services_;
};

class MasterWatch {
public:
  // Everything registry recorded (the first service is the one asked about), roscpp's own services and /rosout, and
  // the private parameters `parameters` (a mapping) under parameter_namespace. Starts a wall timer on nh's callback
  // queue with this period.
  MasterWatch(ros::NodeHandle &nh, const Registry &registry, std::string parameter_namespace,
              XmlRpc::XmlRpcValue parameters, ros::WallDuration period);

  // Times the node registered again with a master that had forgotten it.
  unsigned reRegistrations() const { return re_registrations_; }

private:
  void check(const ros::WallTimerEvent &);
  bool reRegister();
  // registerPublisher or registerSubscriber (method) of every (topic, type); false when one failed.
  static bool registerTopics(const char *method, const std::vector<Registry::Topic> &topics,
                             const std::string &caller_api);

  std::vector<Registry::Topic> topics_;
  std::vector<Registry::Topic> subscriptions_;
  std::vector<std::string> services_;
  std::string parameter_namespace_;
  XmlRpc::XmlRpcValue parameters_;
  ros::WallTimer timer_;
  unsigned re_registrations_ = 0;
};

} // namespace mscr_planner

#endif // MSCR_PLANNER_NODE_MASTER_WATCH_H
