// rostest (test/ros/realtime.test): the clouds mps_sim_node publishes in realtime mode, checked
// against its status (layout, counts, frame, finite values), and the display surface of the water
// (surface/water, a TRIANGLE_LIST marker built because this test subscribes) with its cost in the
// node's diagnostics.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <visualization_msgs/Marker.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "mps_sim/SimStatus.h"

namespace {

template <class M>
struct Latest {
  explicit Latest(ros::NodeHandle& nh, const std::string& topic)
      : sub(nh.subscribe(topic, 1, &Latest::cb, this)) {}
  void cb(const typename M::ConstPtr& m) { msg = m; }
  ros::Subscriber sub;
  typename M::ConstPtr msg;
};

bool spin_until(const std::function<bool()>& cond, double timeout) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && !cond() && ros::WallTime::now() < end) {
    ros::spinOnce();
    ros::WallDuration(0.005).sleep();
  }
  return cond();
}

std::vector<std::string> names(const sensor_msgs::PointCloud2& c) {
  std::vector<std::string> n;
  for (const auto& f : c.fields) {
    EXPECT_EQ(f.datatype, sensor_msgs::PointField::FLOAT32) << f.name;
    EXPECT_EQ(f.count, 1u) << f.name;
    n.push_back(f.name);
  }
  return n;
}

void expect_dense(const sensor_msgs::PointCloud2& c, const char* what) {
  EXPECT_EQ(c.header.frame_id, "world") << what;
  EXPECT_EQ(c.height, 1u) << what;
  EXPECT_EQ(c.point_step, 4 * c.fields.size()) << what;
  EXPECT_EQ(c.row_step, c.width * c.point_step) << what;
  EXPECT_EQ(c.data.size(), static_cast<std::size_t>(c.row_step)) << what;
  const auto* f = reinterpret_cast<const float*>(c.data.data());
  for (std::size_t k = 0; k < c.data.size() / 4; ++k) {
    ASSERT_TRUE(std::isfinite(f[k])) << what << ": value " << k << " is not finite";
  }
}

TEST(Realtime, CloudLayoutMatchesStatus) {
  ros::NodeHandle nh;
  Latest<mps_sim::SimStatus> status(nh, "status");
  Latest<sensor_msgs::PointCloud2> fluid(nh, "clouds/fluid"), solid(nh, "clouds/solid"),
      tools(nh, "clouds/tools");
  ASSERT_TRUE(spin_until([&] { return status.msg && fluid.msg && solid.msg && tools.msg; }, 40.0))
      << "status " << bool(status.msg) << ", fluid " << bool(fluid.msg) << ", solid "
      << bool(solid.msg) << ", tools " << bool(tools.msg);
  const auto& s = *status.msg;
  EXPECT_EQ(s.scene, "tool_press_2d");
  EXPECT_EQ(s.mode, "realtime");
  EXPECT_EQ(s.fluid_particles, 450u);
  EXPECT_GT(s.tool_particles, 0u);
  EXPECT_GE(s.sim_time, 0.0);

  const auto& f = *fluid.msg;
  EXPECT_EQ(names(f), (std::vector<std::string>{"x", "y", "z", "vx", "vy", "vz", "pressure",
                                                "number_density", "material", "speed"}));
  EXPECT_EQ(f.width, s.fluid_particles);
  expect_dense(f, "clouds/fluid");
  // The water stays in the tank (x in [0, 0.3]) and in the plane z = 0.
  for (sensor_msgs::PointCloud2ConstIterator<float> it(f, "x"); it != it.end(); ++it) {
    EXPECT_GT(it[0], -0.01f);
    EXPECT_LT(it[0], 0.31f);
    EXPECT_EQ(it[2], 0.0f);
    EXPECT_GE(it[6], 0.0f) << "pressure is clamped at 0";
  }

  const auto& w = *solid.msg;
  EXPECT_EQ(names(w), (std::vector<std::string>{"x", "y", "z", "pressure", "index"}));
  EXPECT_GT(w.width, 0u);
  EXPECT_LE(w.width, s.wall_particles);  // status counts the dummy particles too
  expect_dense(w, "clouds/solid");

  const auto& t = *tools.msg;
  EXPECT_EQ(names(t), (std::vector<std::string>{"x", "y", "z", "pressure", "index"}));
  EXPECT_GT(t.width, 0u);
  EXPECT_LE(t.width, s.tool_particles);
  expect_dense(t, "clouds/tools");
  for (sensor_msgs::PointCloud2ConstIterator<float> it(t, "x"); it != it.end(); ++it) {
    EXPECT_EQ(it[4], 0.0f) << "tool index of the only tool";
    EXPECT_NEAR(it[0], 0.15f, 0.021f) << "the probe holds its scene pose (x = 0.15)";
  }
}

TEST(Realtime, SurfaceMarkerReachesASubscriber) {
  ros::NodeHandle nh;
  Latest<visualization_msgs::Marker> surface(nh, "surface/water");
  Latest<diagnostic_msgs::DiagnosticArray> diagnostics(nh, "/diagnostics");
  const auto surface_cost = [&]() -> std::string {  // "phase surface (s)" once one was built
    if (!diagnostics.msg) return "";
    for (const auto& st : diagnostics.msg->status) {
      std::string seconds, built;
      for (const auto& kv : st.values) {
        if (kv.key == "phase surface (s)") seconds = kv.value;
        if (kv.key == "surfaces built") built = kv.value;
      }
      if (!built.empty() && built != "0") return seconds;
    }
    return "";
  };
  ASSERT_TRUE(spin_until(
      [&] { return surface.msg && !surface.msg->points.empty() && !surface_cost().empty(); }, 40.0))
      << "marker " << bool(surface.msg) << ", diagnostics " << bool(diagnostics.msg);
  const auto& m = *surface.msg;
  EXPECT_EQ(m.header.frame_id, "world");
  EXPECT_EQ(m.ns, "water");
  EXPECT_EQ(m.type, visualization_msgs::Marker::TRIANGLE_LIST);
  EXPECT_EQ(m.action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(m.points.size() % 3, 0u);
  EXPECT_GT(m.points.size(), 300u);
  EXPECT_EQ(m.pose.orientation.w, 1.0);
  EXPECT_EQ(m.scale.x, 1.0);
  EXPECT_GT(m.color.a, 0.0f);
  // The water's surface: in the tank (x in [0, 0.3]) and, the scene being 2D, a slab one spacing
  // (0.01 m) thick around z = 0.
  for (const auto& p : m.points) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    EXPECT_GT(p.x, -0.01);
    EXPECT_LT(p.x, 0.31);
    EXPECT_LE(std::abs(p.z), 0.006);
  }
  EXPECT_GT(std::stod(surface_cost()), 0.0) << "the surface phase in the diagnostics";
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "realtime_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
