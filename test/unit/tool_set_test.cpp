// Kinematic tools: pose validation, interpolation between stamps, the teleport guard, and tool
// geometry from URDF collision shapes.
#include "mps_sim/core/tool_set.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/reference_density.hpp"
#include "mps_sim/scene/scene.hpp"
#include "mps_sim/scene/scene_error.hpp"
#include "mps_sim/scene/urdf_tool.hpp"

namespace mps {
namespace {

// A world with one fluid particle far away and a one-particle tool at the origin.
World one_tool_world(double max_speed) {
  World w;
  w.domain.dimension = 3;
  w.spacing = 0.01;
  update_reference_density(w);
  w.materials.push_back({"steel", Behaviour::KinematicTool, 1000.0, 0.0, Vec3::Zero()});
  ToolSet::Tool tool;
  tool.name = "probe";
  tool.material = 0;
  tool.max_speed = max_speed;
  w.tools.add_tool(w, tool, {Vec3(0.0, 0.0, 0.0)}, {ParticleKind::Wall});
  return w;
}

Pose at(double x, double y, double z) {
  Pose p;
  p.position = Vec3(x, y, z);
  return p;
}

TEST(ToolSet, RejectsBadPosesAndNormalisesQuaternions) {
  World w = one_tool_world(10.0);
  Pose nan_pose = at(std::nan(""), 0, 0);
  EXPECT_EQ(w.tools.add_pose(0, 0.1, nan_pose), "non-finite position");
  Pose zero_q = at(0, 0, 0);
  zero_q.orientation.coeffs().setZero();
  EXPECT_EQ(w.tools.add_pose(0, 0.1, zero_q), "zero quaternion");
  Pose inf_q = at(0, 0, 0);
  inf_q.orientation.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(w.tools.add_pose(0, 0.1, inf_q), "non-finite orientation");
  Pose scaled = at(0, 0, 0);
  scaled.orientation.coeffs() *= 3.0;
  EXPECT_EQ(w.tools.add_pose(0, 0.1, scaled), "");
  EXPECT_NE(w.tools.add_pose(0, 0.05, at(0, 0, 0)).find("not after"), std::string::npos);
  EXPECT_EQ(w.tools.add_pose(0, std::nan(""), at(0, 0, 0)), "non-finite stamp");
}

TEST(ToolSet, FollowsInterpolatedPoses) {
  World w = one_tool_world(10.0);
  EventLog events;
  ASSERT_EQ(w.tools.add_pose(0, 1.0, at(0.1, 0.0, 0.0)), "");
  // Step 0 -> 0.25 s: a quarter of the way, so velocity 0.1 m/s and the particle lands at 0.025.
  w.tools.prepare_step(w, 0.25, events);
  EXPECT_NEAR(w.particles.velocity[0].x(), 0.1, 1e-12);
  w.particles.position[0] += w.particles.velocity[0] * 0.25;  // what the stepper does
  w.time = 0.25;
  EXPECT_NEAR(w.tools.tool(0).pose.position.x(), 0.025, 1e-12);
  // Past the last stamp the tool holds the last pose.
  w.tools.prepare_step(w, 1.0, events);
  EXPECT_NEAR(w.tools.tool(0).pose.position.x(), 0.1, 1e-12);
  EXPECT_TRUE(events.all().empty());
}

TEST(ToolSet, TeleportIsClampedToMaxSpeedAndReported) {
  World w = one_tool_world(2.0);
  EventLog events;
  ASSERT_EQ(w.tools.add_pose(0, 0.001, at(1.0, 0.0, 0.0)), "");  // 1 m in 1 ms
  w.tools.prepare_step(w, 0.001, events);
  EXPECT_NEAR(w.particles.velocity[0].norm(), 2.0, 1e-9);
  ASSERT_EQ(events.all().size(), 1u);
  EXPECT_EQ(events.all()[0].type, "tool_clamped");
}

TEST(ToolSet, PlaceResetsPoseAndVelocity) {
  World w = one_tool_world(2.0);
  EventLog events;
  ASSERT_EQ(w.tools.add_pose(0, 1.0, at(0.5, 0, 0)), "");
  w.tools.prepare_step(w, 0.1, events);
  w.tools.place(w, 0, at(0.0, 0.2, 0.0));
  EXPECT_NEAR(w.particles.position[0].y(), 0.2, 1e-12);
  EXPECT_EQ(w.particles.velocity[0].norm(), 0.0);
  w.tools.prepare_step(w, 0.1, events);  // the queued pose was dropped: the tool stays
  EXPECT_EQ(w.particles.velocity[0].norm(), 0.0);
}

TEST(UrdfTool, CollisionShapesBecomeOneShapeInTheLinkFrame) {
  const std::string urdf = R"(<robot name="r"><link name="tip">
    <collision><origin xyz="0 0 0.01" rpy="0 0 0"/><geometry><sphere radius="0.005"/></geometry></collision>
    <collision><origin xyz="0.1 0 0" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.002" length="0.04"/></geometry></collision>
    <collision><origin xyz="0 0.1 0" rpy="0 0 0"/><geometry><box size="0.02 0.04 0.06"/></geometry></collision>
  </link></robot>)";
  const auto shape = urdf_link_shape(urdf, "tip", "test.urdf");
  EXPECT_NEAR(shape->signed_distance(Vec3(0, 0, 0.01)), -0.005, 1e-12);  // sphere centre
  EXPECT_LT(shape->signed_distance(Vec3(0.118, 0, 0)), 0.0);             // cylinder turned to x
  EXPECT_GT(shape->signed_distance(Vec3(0.1, 0, 0.018)), 0.0);           // not along z any more
  EXPECT_NEAR(shape->signed_distance(Vec3(0, 0.1, 0)), -0.01, 1e-12);    // box centre (half x)
  EXPECT_GT(shape->signed_distance(Vec3(0.05, 0.05, 0.05)), 0.0);
}

TEST(UrdfTool, ErrorsNameTheSourceAndLink) {
  try {
    urdf_link_shape("<robot name='r'><link name='a'/></robot>", "b", "tools.urdf");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("tools.urdf: no link 'b'"), std::string::npos);
  }
  EXPECT_THROW(urdf_link_shape("not xml", "a", "x.urdf"), SceneError);
  EXPECT_THROW(urdf_link_shape("<robot name='r'><link name='a'/></robot>", "a", "x.urdf"),
               SceneError);  // no collision
}

TEST(UrdfTool, ShippedToolsLoadIntoTheThreeDimensionalScene) {
  const auto registry = EffectRegistry::builtin();
  const Scene scene =
      load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/tool_press_3d.yaml", registry);
  ASSERT_EQ(scene.world->tools.size(), 1u);
  // Ball r = 5 mm plus a 3 mm x 80 mm shaft at l0 = 4 mm: some tens of particles.
  EXPECT_GT(scene.world->tools.tool(0).particles, 10u);
}

}  // namespace
}  // namespace mps
