// rostest (test/ros/bad_input.test): mps_sim_node (lock-step, tool_press_2d) fed bad poses. Each
// one is refused or handled, named in status.last_warning, and the node keeps running: status keeps
// coming, wrenches and tool positions stay finite, the tool never moves faster than its max_speed.
// Then bad configurations (missing scene file, bad ~mode, no ~scene) make a second node exit
// non-zero with a message naming the file or parameter.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "node_client.hpp"

namespace {

using mps_test::NodeClient;

constexpr double kX = 0.15, kY = 0.20;
constexpr double kMaxSpeed = 2.0;  // tools[probe].max_speed in tool_press_2d.yaml

struct ToolCloud {
  double t;     // stamp - T0
  float min_y;  // lowest tool particle (0.005 m above the tip)
  bool finite;
};

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    cloud_sub_ = client_.nh().subscribe("clouds/tools", 100, &BadInput::on_cloud, this);
  }
  void on_cloud(const sensor_msgs::PointCloud2& c) {
    ToolCloud tc{(c.header.stamp - mps_test::stamp_at(0.0)).toSec(),
                 std::numeric_limits<float>::max(), true};
    for (sensor_msgs::PointCloud2ConstIterator<float> it(c, "x"); it != it.end(); ++it) {
      tc.finite = tc.finite && std::isfinite(it[0]) && std::isfinite(it[1]) && std::isfinite(it[2]);
      tc.min_y = std::min(tc.min_y, it[1]);
    }
    clouds_.push_back(tc);
  }
  // A good pose, in lock-step: waits for its wrench.
  void good(double t, double y = kY) {
    client_.publish(t, kX, y);
    EXPECT_TRUE(client_.wait_for_wrench_at(t)) << "no wrench for the good pose at t = " << t;
  }
  void expect_alive(const char* after) {
    EXPECT_TRUE(client_.wait_for_statuses(3, 10.0)) << "status stopped after " << after;
    for (const auto& s : client_.statuses()) {
      EXPECT_TRUE(std::isfinite(s.sim_time) && std::isfinite(s.max_density_error)) << after;
    }
    for (const auto& x : client_.samples()) {
      EXPECT_TRUE(mps_test::finite(x.wrench)) << "wrench at t = " << x.t << " after " << after;
    }
  }
  std::string last_warning() {
    return client_.statuses().empty() ? "(no status)" : client_.statuses().back().last_warning;
  }

  NodeClient client_;
  ros::Subscriber cloud_sub_;
  std::vector<ToolCloud> clouds_;
};

TEST_F(BadInput, NodeSurvivesAndSaysWhy) {
  ASSERT_TRUE(client_.connect()) << "mps_sim_node did not come up";
  client_.publish(0.0, kX, kY);  // anchors the clock (no step)
  ros::WallDuration(0.2).sleep();
  for (int k = 1; k <= 5; ++k) good(0.02 * k);
  ASSERT_FALSE(HasFailure());

  // NaN position.
  client_.publish(0.12, std::nan(""), kY);
  EXPECT_TRUE(client_.wait_for_warning("non-finite position")) << last_warning();
  expect_alive("a NaN pose");

  // Zero quaternion.
  client_.publish(0.12, kX, kY, "world", 0.0, 0.0);
  EXPECT_TRUE(client_.wait_for_warning("zero quaternion")) << last_warning();
  expect_alive("a zero quaternion");
  good(0.12);

  // Out-of-order stamp (older than the last pose, by less than 1 s).
  client_.publish(0.11, kX, kY);
  EXPECT_TRUE(client_.wait_for_warning("out of order")) << last_warning();
  expect_alive("an out-of-order pose");

  // A pose in another frame, and one with no frame at all: both refused, the warning naming the
  // topic and the frame the node expects.
  client_.publish(0.14, kX, kY, "map");
  EXPECT_TRUE(client_.wait_for_warning("in frame 'map', expected 'world'")) << last_warning();
  EXPECT_NE(last_warning().find("tools/probe/pose"), std::string::npos) << last_warning();
  expect_alive("a pose in frame map");
  client_.publish(0.14, kX, kY, "");
  EXPECT_TRUE(client_.wait_for_warning("in an empty frame_id, expected 'world'"))
      << last_warning();
  EXPECT_NE(last_warning().find("tools/probe/pose"), std::string::npos) << last_warning();
  expect_alive("a pose with an empty frame_id");
  good(0.14);

  // A teleport: 1 m away 1 ms later. The tool moves towards it at max_speed, not at 1000 m/s.
  good(0.141, kY + 1.0);
  EXPECT_TRUE(client_.wait_for_warning("max_speed")) << last_warning();
  for (double t : {0.16, 0.18, 0.20}) good(t, kY + 1.0);
  expect_alive("a teleport");
  ASSERT_TRUE(client_.wait_for([&] { return !clouds_.empty() && clouds_.back().t > 0.15; }, 10.0))
      << "no tool cloud after the teleport";
  const float rest_min_y = static_cast<float>(kY + 0.005);
  for (const auto& c : clouds_) {
    EXPECT_TRUE(c.finite) << "tool cloud at t = " << c.t;
    const double allowed = c.t > 0.14 ? kMaxSpeed * (c.t - 0.14) : 0.0;
    EXPECT_LE(c.min_y, rest_min_y + allowed + 0.002) << "tool too fast: t = " << c.t;
    EXPECT_GE(c.min_y, rest_min_y - 0.002) << "t = " << c.t;
  }
  for (const auto& c : clouds_) {
    std::printf("tool cloud t = %.4f s: lowest particle y = %.4f m\n", c.t, c.min_y);
  }
  // It does move towards the target (held at kY + 1 m) meanwhile.
  EXPECT_GT(clouds_.back().min_y, rest_min_y + 0.5 * kMaxSpeed * (clouds_.back().t - 0.14));

  // The stamps jump back 1.5 s (a looping bag): the node re-anchors and goes on from its sim time.
  const double sim_before = client_.statuses().back().sim_time;
  client_.publish(0.20 - 1.5, kX, kY);
  EXPECT_TRUE(client_.wait_for_warning("time jumped back")) << last_warning();
  for (double t : {-1.28, -1.26}) good(t);
  EXPECT_TRUE(client_.wait_for(
      [&] {
        return !client_.statuses().empty() &&
               client_.statuses().back().sim_time >= sim_before + 0.04 - 1e-9;
      },
      10.0))
      << "sim time did not go on after the jump back";
  expect_alive("a jump back in time");
  std::printf("final sim time %.4f s, last warning: %s\n", client_.statuses().back().sim_time,
              last_warning().c_str());
}

// Runs the node binary as a second node (its own name) on this test's master; returns the exit
// status and the output.
int run_node(const std::string& args, std::string& output) {
  const std::string cmd = "timeout 60 " MPS_SIM_NODE " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), pipe)) output += buf.data();
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(BadConfiguration, MissingSceneFileExitsNonZeroNamingIt) {
  std::string out;
  const int rc = run_node("__name:=bad_scene _scene:=/nonexistent/missing_scene.yaml", out);
  EXPECT_NE(rc, 0) << out;
  EXPECT_NE(rc, 124) << "the node hung instead of exiting: " << out;
  EXPECT_NE(out.find("/nonexistent/missing_scene.yaml"), std::string::npos) << out;
  EXPECT_NE(out.find("cannot open"), std::string::npos) << out;
}

TEST(BadConfiguration, BadModeAndMissingSceneParameterExitNonZero) {
  std::string out;
  int rc = run_node("__name:=bad_mode _scene:=" MPS_SOURCE_DIR
                    "/config/scenes/tool_press_2d.yaml _mode:=fast",
                    out);
  EXPECT_NE(rc, 0) << out;
  EXPECT_NE(rc, 124) << out;
  EXPECT_NE(out.find("/bad_mode/mode"), std::string::npos) << out;
  out.clear();
  rc = run_node("__name:=no_scene", out);
  EXPECT_NE(rc, 0) << out;
  EXPECT_NE(rc, 124) << out;
  EXPECT_NE(out.find("/no_scene/scene"), std::string::npos) << out;
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "bad_input_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
