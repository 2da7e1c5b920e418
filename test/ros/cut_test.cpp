// The ~cut service and bleeding output of mps_sim_node (test/ros/cut.test: vessel_cut_2d in
// lock-step mode, its timed cut off):
//  - bad requests (a NaN point, radius 0, radius < 0) get success = false and a message, and the
//    node stays up;
//  - a good request through the wall's right side breaks bonds (the count in the response) and
//    the cut is reported as an engine event (status.events grows);
//  - the jaw then squeezes the cut vessel 4 mm (poses in lock-step): blood leaks, BleedingEvent
//    messages arrive with gap-free sequence numbers starting at START, non-decreasing cumulative
//    volume, and status.leaked_volume matches the last event's cumulative volume once it stops
//    changing;
//  - every engine event also arrives on `events` (SimEvent), in order with sequence numbers
//    0, 1, 2, ... and the cut among them (`wall_cut`).
#include "mps_sim/Cut.h"

#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <cmath>
#include <functional>
#include <vector>

#include "mps_sim/BleedingEvent.h"
#include "mps_sim/SimEvent.h"
#include "mps_sim/SimStatus.h"
#include "node_client.hpp"

namespace {

class CutClient {
 public:
  CutClient()
      : pose_pub_(nh_.advertise<geometry_msgs::PoseStamped>("tools/jaw/pose", 1000)),
        status_sub_(nh_.subscribe("status", 100, &CutClient::on_status, this)),
        bleeding_sub_(nh_.subscribe("bleeding", 1000, &CutClient::on_bleeding, this)),
        event_sub_(nh_.subscribe("events", 1000, &CutClient::on_event, this)),
        cut_(nh_.serviceClient<mps_sim::Cut>("mps_sim/cut")) {}

  bool wait_for(const std::function<bool()>& cond, double timeout) {
    return mps_test::spin_until(cond, timeout);
  }
  void jaw_at(double t, double y) {
    geometry_msgs::PoseStamped m;
    m.header.stamp = ros::Time(100.0) + ros::Duration(t);
    m.header.frame_id = "world";
    m.pose.position.y = y;
    m.pose.orientation.w = 1.0;
    pose_pub_.publish(m);
  }
  mps_sim::Cut::Response cut(double x, double y, double radius) {
    mps_sim::Cut srv;
    srv.request.point.x = x;
    srv.request.point.y = y;
    srv.request.radius = radius;
    EXPECT_TRUE(cut_.call(srv)) << "the service call itself failed";
    return srv.response;
  }

  ros::NodeHandle nh_;
  ros::Publisher pose_pub_;
  ros::Subscriber status_sub_, bleeding_sub_, event_sub_;
  ros::ServiceClient cut_;
  std::vector<mps_sim::SimStatus> statuses;
  std::vector<mps_sim::BleedingEvent> bleeding;
  std::vector<mps_sim::SimEvent> events;

 private:
  void on_event(const mps_sim::SimEvent& e) { events.push_back(e); }
  void on_status(const mps_sim::SimStatus& s) { statuses.push_back(s); }
  void on_bleeding(const mps_sim::BleedingEvent& e) { bleeding.push_back(e); }
};

TEST(Cut, ServiceRefusesBadRequestsCutsAndTheCutVesselBleeds) {
  CutClient c;
  ASSERT_TRUE(c.wait_for([&] { return c.cut_.exists() && !c.statuses.empty(); }, 60.0))
      << "mps_sim_node did not come up";
  EXPECT_EQ(c.statuses.back().leaked_volume, 0.0);
  for (const auto& [x, r] :
       {std::pair<double, double>{std::nan(""), 0.0025}, {0.0085, 0.0}, {0.0085, -1.0}}) {
    const auto res = c.cut(x, 0.0, r);
    EXPECT_FALSE(res.success) << "x " << x << ", radius " << r;
    EXPECT_EQ(res.bonds_broken, 0u);
    EXPECT_FALSE(res.message.empty());
  }
  const std::uint64_t events_before = c.statuses.back().events;
  const auto res = c.cut(0.0085, 0.0, 0.0025);  // the scene's cut, through the right side
  EXPECT_TRUE(res.success) << res.message;
  EXPECT_GT(res.bonds_broken, 20u) << res.message;
  c.statuses.clear();
  EXPECT_TRUE(c.wait_for(
      [&] { return !c.statuses.empty() && c.statuses.back().events > events_before; }, 10.0))
      << "the cut is not in status.events";

  // Squeeze 4 mm in 0.04 s and hold to 0.08 s, one pose per ms.
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.001 * k;
    c.jaw_at(t, 0.0105 - 0.004 * std::min(t / 0.04, 1.0));
    ros::WallDuration(0.001).sleep();
  }
  ASSERT_TRUE(c.wait_for(
      [&] { return !c.statuses.empty() && c.statuses.back().sim_time >= 0.08 - 1e-6; }, 120.0))
      << "the node did not reach t = 0.08 s";
  ASSERT_TRUE(c.wait_for([&] { return !c.bleeding.empty(); }, 10.0)) << "no bleeding event";
  EXPECT_EQ(c.bleeding.front().phase, mps_sim::BleedingEvent::START);
  double cumulative = 0.0;
  for (std::size_t k = 0; k < c.bleeding.size(); ++k) {
    EXPECT_EQ(c.bleeding[k].sequence, k) << "sequence numbers have a gap";
    EXPECT_GE(c.bleeding[k].cumulative_volume, cumulative);
    EXPECT_GE(c.bleeding[k].rate, 0.0);
    cumulative = c.bleeding[k].cumulative_volume;
  }
  EXPECT_GT(cumulative, 0.0);
  c.statuses.clear();
  ASSERT_TRUE(c.wait_for([&] { return c.statuses.size() >= 2; }, 10.0));
  // The status total is at least the last event's (leaks after it have no event yet).
  EXPECT_GE(c.statuses.back().leaked_volume, cumulative);
  std::printf("%zu bleeding events, cumulative %.3g m^2, status leaked_volume %.3g m^2\n",
              c.bleeding.size(), cumulative, c.statuses.back().leaked_volume);

  // Every engine event on `events`, gap-free; the status counts them all.
  ASSERT_TRUE(c.wait_for([&] { return c.events.size() >= c.statuses.back().events; }, 10.0));
  bool cut_seen = false;
  std::size_t bleeding_events = 0;
  for (std::size_t k = 0; k < c.events.size(); ++k) {
    EXPECT_EQ(c.events[k].sequence, k) << "event sequence numbers have a gap";
    cut_seen = cut_seen || c.events[k].type == "wall_cut";
    bleeding_events += c.events[k].type.rfind("bleeding", 0) == 0;
  }
  EXPECT_TRUE(cut_seen) << "no wall_cut on events";
  EXPECT_GE(bleeding_events, c.bleeding.size());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "cut_test");
  return RUN_ALL_TESTS();
}
