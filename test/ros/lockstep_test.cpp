// rostest (test/ros/lockstep.test): mps_sim_node in lock-step mode on tool_press_2d. The test
// drives the probe through approach, press, hold and release, one PoseStamped at a time, waiting
// for the wrench of each stamp (so no pose is dropped and the run is reproducible).
//
// (b) force: ~0 before contact, clearly up during the hold, ~0 again once the tip is out.
//     Expected scale: the probe is w = 0.04 m wide, its tip d = 0.07 m under the surface during
//     the hold; the hydrostatic force on the tip is rho g d w = 1000 * 9.81 * 0.07 * 0.04 ≈ 27 N/m.
//     The MPS wrench is noisy from step to step (single samples range over 5-100 N/m), so the
//     test asks for the time average over the hold (15 samples) to lie within 0.5-2.5 times that
//     estimate (measured: ~36 N/m; mps_run's tool_wrench probe over the same hold: ~29 N/m).
// (c) determinism: ~reset, then the same poses again: every wrench and the final sim time are
//     bit-identical.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <algorithm>
#include <cmath>

#include "node_client.hpp"

namespace {

using mps_test::NodeClient;
using mps_test::Sample;

constexpr double kRate = 50.0;
constexpr int kPoses = 81;  // 0 .. 1.6 s
constexpr double kX = 0.15;

struct PressRun {
  std::vector<Sample> samples;
  double final_sim_time = -1.0;
};

// Sends the trajectory in lock-step; returns the wrenches and the final status sim time.
PressRun drive(NodeClient& client) {
  PressRun run;
  client.clear_samples();
  for (int k = 0; k < kPoses; ++k) {
    const double t = k / kRate;
    client.publish(t, kX, mps_test::press_y(t));
    // The first pose (t = 0) only anchors the clock: no step, no wrench.
    if (k > 0) {
      EXPECT_TRUE(client.wait_for_wrench_at(t)) << "no wrench for the pose at t = " << t;
      if (::testing::Test::HasFailure()) return run;
    } else {
      ros::WallDuration(0.2).sleep();
      ros::spinOnce();
    }
  }
  const double t_end = (kPoses - 1) / kRate;
  EXPECT_TRUE(client.wait_for(
      [&] {
        return !client.statuses().empty() && client.statuses().back().sim_time >= t_end - 1e-9;
      },
      10.0));
  if (!client.statuses().empty()) run.final_sim_time = client.statuses().back().sim_time;
  run.samples = client.samples();
  return run;
}

double mean_fy(const std::vector<Sample>& s, double t0, double t1, double* max_abs = nullptr) {
  double sum = 0.0, peak = 0.0;
  int n = 0;
  for (const auto& x : s) {
    if (x.t < t0 - 1e-9 || x.t > t1 + 1e-9) continue;
    sum += x.wrench.force.y;
    peak = std::max(peak, std::abs(x.wrench.force.y));
    ++n;
  }
  if (max_abs) *max_abs = peak;
  return n ? sum / n : std::nan("");
}

class Lockstep : public ::testing::Test {
 protected:
  static NodeClient* client_;
  static PressRun first_;
  static void SetUpTestSuite() { client_ = new NodeClient; }
  static void TearDownTestSuite() {
    delete client_;
    client_ = nullptr;
  }
};
NodeClient* Lockstep::client_ = nullptr;
PressRun Lockstep::first_;

TEST_F(Lockstep, PressHoldRelease) {
  ASSERT_TRUE(client_->connect()) << "mps_sim_node did not come up";
  first_ = drive(*client_);
  ASSERT_FALSE(HasFailure());
  const auto& s = first_.samples;
  // Lock-step publishes one wrench per step (adaptive dt <= 0.5 ms: at least 3200 for 1.6 s).
  ASSERT_GE(s.size(), static_cast<std::size_t>(1.6 / 0.0005) - 1) << "one wrench per step";
  for (const auto& x : s) ASSERT_TRUE(mps_test::finite(x.wrench)) << "t = " << x.t;

  // Before contact: the tip (lowest tool particles 0.005 m above it) stays above the water
  // (surface particles' centres at 0.145 m; the tip reaches 0.16 m at 0.3 s).
  double peak_before = 0.0, peak_after = 0.0;
  mean_fy(s, 0.0, 0.3, &peak_before);
  EXPECT_LT(peak_before, 0.5) << "force before contact";

  // Hold (0.7-1.0 s): pushed up by the water.
  double peak_hold = 0.0;
  const double hold = mean_fy(s, 0.7, 1.0, &peak_hold);
  RecordProperty("mean_fy_hold", std::to_string(hold));
  RecordProperty("peak_fy_hold", std::to_string(peak_hold));
  const double hydrostatic = 1000.0 * 9.81 * 0.07 * 0.04;  // rho g d w, N/m
  EXPECT_GT(hold, 0.5 * hydrostatic) << "mean force y during the hold (N/m)";
  EXPECT_LT(hold, 2.5 * hydrostatic) << "mean force y during the hold (N/m)";
  EXPECT_LT(peak_hold, 10.0 * hydrostatic);
  // The press phase also pushes it up on average.
  EXPECT_GT(mean_fy(s, 0.5, 0.7), 2.0);

  // The tip leaves the water at ~1.23 s (0.08 + 0.3 m/s * t = 0.15); from 1.3 s the probe is out.
  const double after = mean_fy(s, 1.3, 1.6, &peak_after);
  EXPECT_LT(std::abs(after), 0.5) << "mean force y after release";
  EXPECT_LT(peak_after, 2.0) << "force after release";
  std::printf(
      "mean fy: hold %.2f N/m (peak %.2f), after release %.3f (peak %.3f), before contact "
      "peak %.3f\n",
      hold, peak_hold, after, peak_after, peak_before);

  // Wrenches come in the probe frame: identity orientation, so torque is about z only (2D).
  for (const auto& x : s) {
    EXPECT_EQ(x.wrench.force.z, 0.0);
    EXPECT_EQ(x.wrench.torque.x, 0.0);
    EXPECT_EQ(x.wrench.torque.y, 0.0);
  }
  EXPECT_NEAR(first_.final_sim_time, 1.6, 1e-9);
}

TEST_F(Lockstep, ResetReplaysBitIdentically) {
  ASSERT_FALSE(first_.samples.empty()) << "needs the run of PressHoldRelease";
  std_srvs::Trigger srv;
  ASSERT_TRUE(ros::service::waitForService("mps_sim/reset", 10000));
  ASSERT_TRUE(ros::service::call("mps_sim/reset", srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  // After the reset the node starts again at sim time 0 and keeps its topic connections: the
  // poses go out at once, without waiting for a reconnection (a pose lost here would shift the
  // clock's anchor and every stamp after it).
  client_->statuses().clear();
  ASSERT_TRUE(client_->wait_for(
      [&] { return !client_->statuses().empty() && client_->statuses().back().sim_time == 0.0; },
      10.0));

  const PressRun second = drive(*client_);
  ASSERT_FALSE(HasFailure());
  ASSERT_EQ(second.samples.size(), first_.samples.size());
  EXPECT_EQ(second.final_sim_time, first_.final_sim_time);
  for (std::size_t k = 0; k < first_.samples.size(); ++k) {
    const auto& a = first_.samples[k];
    const auto& b = second.samples[k];
    ASSERT_EQ(a.t, b.t) << k;
    ASSERT_EQ(a.wrench.force.x, b.wrench.force.x) << "t = " << a.t;
    ASSERT_EQ(a.wrench.force.y, b.wrench.force.y) << "t = " << a.t;
    ASSERT_EQ(a.wrench.torque.z, b.wrench.torque.z) << "t = " << a.t;
  }
  const auto& la = first_.samples.back().wrench;
  const auto& lb = second.samples.back().wrench;
  EXPECT_EQ(la.force.x, lb.force.x);
  EXPECT_EQ(la.force.y, lb.force.y);
  EXPECT_EQ(la.torque.z, lb.torque.z);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "lockstep_test");
  ros::NodeHandle nh;  // keeps the node started while the tests run
  return RUN_ALL_TESTS();
}
