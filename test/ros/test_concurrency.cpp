// Several clients at once: six threads, each with clients of its own, call ~reach, ~contact, ~predict and ~workspace
// in their own seeded order, all starting together, and every response must be byte for byte the one the same
// request got alone (time stamps aside). Valid requests, refusals and boundary values are mixed, so that answers that
// take long and answers that take no time overlap. ~contact is called with its step-1 field: from_last_reach answers
// depend on which reach came last, which concurrent clients do not define. A hang (a deadlock in the node) fails the
// test after kHangTimeout instead of holding it to the rostest time limit.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

#include "mscr_planner/Contact.h"
#include "mscr_planner/Predict.h"
#include "mscr_planner/Reach.h"
#include "mscr_planner/Workspace.h"

namespace {

using mscr_planner::Contact;
using mscr_planner::Predict;
using mscr_planner::Reach;
using mscr_planner::Workspace;

const std::string kNode = "/mscr_planner";
const int kClients = 6;
const int kRounds = 3;
const double kMaxField = 0.08; // [T] config/default.yaml
const std::chrono::seconds kHangTimeout(150);

struct Call {
  enum Kind { kReach, kContact, kPredict, kWorkspace } kind;
  double a, b, c; // reach: x, y, z [m]; contact: force [N], B1 [T], psi [rad]; predict: B [T], psi [rad]
  std::string frame;
};

// The stamps are the only part of a response that depends on when it was made.
void clearStamps(nav_msgs::Path &path)
{
  path.header.stamp = ros::Time();
  for (auto &pose : path.poses)
    pose.header.stamp = ros::Time();
}

template <class M> std::vector<uint8_t> bytes(const M &m)
{
  const uint32_t n = ros::serialization::serializationLength(m);
  std::vector<uint8_t> out(n);
  ros::serialization::OStream stream(out.data(), n);
  ros::serialization::serialize(stream, m);
  return out;
}

class Clients {
public:
  explicit Clients(ros::NodeHandle &nh)
      : reach_(nh.serviceClient<Reach>(kNode + "/reach", true)),
        contact_(nh.serviceClient<Contact>(kNode + "/contact", true)),
        predict_(nh.serviceClient<Predict>(kNode + "/predict", true)),
        workspace_(nh.serviceClient<Workspace>(kNode + "/workspace", true))
  {
  }

  // The response as bytes; empty when the service did not answer.
  std::vector<uint8_t> call(const Call &c)
  {
    switch (c.kind) {
    case Call::kReach: {
      Reach srv;
      srv.request.target.header.frame_id = c.frame;
      srv.request.target.point.x = c.a;
      srv.request.target.point.y = c.b;
      srv.request.target.point.z = c.c;
      if (!reach_.call(srv)) return {};
      clearStamps(srv.response.centerline);
      return bytes(srv.response);
    }
    case Call::kContact: {
      Contact srv;
      srv.request.force = c.a;
      srv.request.from_last_reach = false;
      srv.request.field_strength = c.b;
      srv.request.field_angle = c.c;
      if (!contact_.call(srv)) return {};
      clearStamps(srv.response.centerline);
      return bytes(srv.response);
    }
    case Call::kPredict: {
      Predict srv;
      srv.request.field_strength = c.a;
      srv.request.field_angle = c.b;
      if (!predict_.call(srv)) return {};
      clearStamps(srv.response.centerline);
      return bytes(srv.response);
    }
    case Call::kWorkspace: {
      Workspace srv;
      if (!workspace_.call(srv)) return {};
      return bytes(srv.response);
    }
    }
    return {};
  }

private:
  ros::ServiceClient reach_, contact_, predict_, workspace_;
};

std::string describe(const Call &c)
{
  static const char *const names[] = {"reach", "contact", "predict", "workspace"};
  char text[160];
  std::snprintf(text, sizeof text, "~%s(%.9g, %.9g, %.9g%s%s)", names[c.kind], c.a, c.b, c.c,
                c.frame.empty() ? "" : ", ", c.frame.c_str());
  return text;
}

TEST(PlannerConcurrency, ClientsAtOnceGetTheAnswersTheyGetAlone)
{
  for (const char *service : {"/reach", "/contact", "/predict", "/workspace"})
    ASSERT_TRUE(ros::service::waitForService(kNode + service, ros::Duration(60.0))) << service;
  ros::NodeHandle nh;
  Clients alone(nh);
  // The map must be finished: before that, ~reach starts from other first guesses and ~workspace answers NOT_READY.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(120.0);
  for (;;) {
    Workspace w;
    ASSERT_TRUE(ros::service::call(kNode + "/workspace", w));
    if (w.response.status != Workspace::Response::NOT_READY) {
      ASSERT_EQ(w.response.status, Workspace::Response::OK) << w.response.message;
      break;
    }
    ASSERT_LT(ros::WallTime::now(), deadline) << "the map was not finished";
    ros::WallDuration(0.1).sleep();
  }

  // Reach targets on the tips of forward solves, and refusals and limits of every service.
  std::vector<Call> calls;
  const double fields[][2] = {{0.01, 2.6}, {0.03, 2.0}, {0.045, M_PI}, {0.06, -2.0}, {0.075, 1.0}, {0.02, -0.5}};
  for (const auto &f : fields) {
    Predict p;
    p.request.field_strength = f[0];
    p.request.field_angle = f[1];
    ASSERT_TRUE(ros::service::call(kNode + "/predict", p));
    ASSERT_TRUE(p.response.success) << p.response.message;
    calls.push_back({Call::kPredict, f[0], f[1], 0.0, ""});
    calls.push_back({Call::kReach, p.response.tip.x, p.response.tip.y, 0.0, ""});
    calls.push_back({Call::kContact, 0.2, f[0], f[1], ""});
  }
  calls.push_back({Call::kPredict, kMaxField, 1.0, 0.0, ""});
  calls.push_back({Call::kPredict, kMaxField * (1.0 + 1e-12), 1.0, 0.0, ""});
  calls.push_back({Call::kPredict, -0.01, 0.0, 0.0, ""});
  calls.push_back({Call::kPredict, NAN, 0.0, 0.0, ""});
  calls.push_back({Call::kPredict, 0.0, 0.0, 0.0, ""});
  calls.push_back({Call::kReach, 0.06, 0.0, 0.0, ""});           // farther than the rod is long
  calls.push_back({Call::kReach, 0.015, 0.0, 0.0, ""});          // inside the circle, outside the crescent
  calls.push_back({Call::kReach, 0.0192, 0.0212, 0.005, ""});    // out of the plane: the reach in space
  // A frame tf does not know (the launch file's world frame is left out: whether its transform has arrived when the
  // answers alone are taken depends on the start of the transform's publisher).
  calls.push_back({Call::kReach, 0.0192, 0.0212, 0.0, "no_such_frame"});
  calls.push_back({Call::kReach, INFINITY, 0.0, 0.0, ""});
  calls.push_back({Call::kContact, 0.4, kMaxField - 0.002, M_PI - 0.5, ""}); // unattainable
  calls.push_back({Call::kContact, 0.5, 0.01, 2.6, ""});                     // above the band
  calls.push_back({Call::kContact, 0.1, 0.01, 2.6, ""});                     // the band's lower edge
  calls.push_back({Call::kContact, 0.2, 0.0, 0.0, ""});                      // the straight rod
  calls.push_back({Call::kContact, 0.2, kMaxField * 1.5, 1.0, ""});
  calls.push_back({Call::kWorkspace, 0.0, 0.0, 0.0, ""});
  calls.push_back({Call::kWorkspace, 0.0, 0.0, 0.0, ""});

  std::vector<std::vector<uint8_t>> expected;
  for (const Call &c : calls) {
    expected.push_back(alone.call(c));
    ASSERT_FALSE(expected.back().empty()) << describe(c) << " did not answer";
  }

  std::atomic<int> ready(0);
  auto client = [&](int index) {
    ros::NodeHandle own;
    Clients clients(own);
    std::vector<size_t> order(calls.size());
    for (size_t i = 0; i < order.size(); ++i)
      order[i] = i;
    std::mt19937 rng(1000 + index);
    std::vector<std::string> differences;
    ready.fetch_add(1);
    while (ready.load() < kClients)
      std::this_thread::yield(); // all start together
    for (int round = 0; round < kRounds; ++round) {
      std::shuffle(order.begin(), order.end(), rng);
      for (size_t i : order) {
        const std::vector<uint8_t> got = clients.call(calls[i]);
        if (got != expected[i])
          differences.push_back("client " + std::to_string(index) + ": " + describe(calls[i]) +
                                (got.empty() ? " did not answer" : " answered otherwise than alone"));
      }
    }
    return differences;
  };
  std::vector<std::future<std::vector<std::string>>> running;
  const ros::WallTime start = ros::WallTime::now();
  for (int i = 0; i < kClients; ++i)
    running.push_back(std::async(std::launch::async, client, i));
  for (auto &f : running) {
    if (f.wait_until(std::chrono::steady_clock::now() + kHangTimeout) != std::future_status::ready) {
      ADD_FAILURE() << "a client got no answer within " << kHangTimeout.count() << " s: the node hangs";
      std::fflush(nullptr);
      std::_Exit(1); // the hung threads cannot be joined
    }
    for (const std::string &d : f.get())
      ADD_FAILURE() << d;
  }
  std::printf("%d clients x %d rounds x %zu requests answered in %.2f s, as alone\n", kClients, kRounds, calls.size(),
              (ros::WallTime::now() - start).toSec());
}

} // namespace

int main(int argc, char **argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_planner_concurrency");
  return RUN_ALL_TESTS();
}
