// src/ros/conversions.cpp without a roscore: pose checks and normalisation, the wrench message,
// the layout, counts and values of the three point clouds on the tool_press_2d scene, and the
// display-surface marker (TRIANGLE_LIST) from a surface mesh.
#include <gtest/gtest.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/ros/conversions.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps_sim {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

geometry_msgs::Pose make_pose(double x, double y, double z, double qx, double qy, double qz,
                              double qw) {
  geometry_msgs::Pose m;
  m.position.x = x;
  m.position.y = y;
  m.position.z = z;
  m.orientation.x = qx;
  m.orientation.y = qy;
  m.orientation.z = qz;
  m.orientation.w = qw;
  return m;
}

TEST(ToPose, AcceptsIdentity) {
  mps::Pose out;
  EXPECT_EQ(to_pose(make_pose(0.15, 0.2, 0.0, 0, 0, 0, 1), out), "");
  EXPECT_DOUBLE_EQ(out.position.x(), 0.15);
  EXPECT_DOUBLE_EQ(out.position.y(), 0.2);
  EXPECT_DOUBLE_EQ(out.orientation.w(), 1.0);
}

TEST(ToPose, RejectsNonFinitePosition) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (int axis = 0; axis < 3; ++axis) {
      geometry_msgs::Pose m = make_pose(0.1, 0.2, 0.3, 0, 0, 0, 1);
      (axis == 0 ? m.position.x : axis == 1 ? m.position.y : m.position.z) = bad;
      mps::Pose out;
      out.position = mps::Vec3(7, 8, 9);
      const std::string why = to_pose(m, out);
      EXPECT_NE(why.find("non-finite position"), std::string::npos) << why;
      EXPECT_EQ(out.position, mps::Vec3(7, 8, 9)) << "a rejected pose must leave out untouched";
    }
  }
}

TEST(ToPose, RejectsNonFiniteOrientation) {
  for (double bad : {kNaN, kInf}) {
    for (int c = 0; c < 4; ++c) {
      geometry_msgs::Pose m = make_pose(0, 0, 0, 0, 0, 0, 1);
      double* q[] = {&m.orientation.x, &m.orientation.y, &m.orientation.z, &m.orientation.w};
      *q[c] = bad;
      mps::Pose out;
      const std::string why = to_pose(m, out);
      EXPECT_NE(why.find("non-finite orientation"), std::string::npos) << why;
    }
  }
}

TEST(ToPose, RejectsZeroQuaternion) {
  mps::Pose out;
  EXPECT_EQ(to_pose(make_pose(0, 0, 0, 0, 0, 0, 0), out), "zero quaternion");
  EXPECT_EQ(to_pose(make_pose(0, 0, 0, 1e-12, 0, 0, 1e-12), out), "zero quaternion");
}

TEST(ToPose, NormalisesNonUnitQuaternion) {
  mps::Pose out;
  ASSERT_EQ(to_pose(make_pose(1, 2, 3, 0, 0, 0, 2.5), out), "");
  EXPECT_NEAR(out.orientation.w(), 1.0, 1e-15);
  EXPECT_NEAR(out.orientation.norm(), 1.0, 1e-15);

  // 90 degrees about z, scaled by 3: (0, 0, 3 sin 45, 3 cos 45)
  const double s = 3.0 * std::sqrt(0.5);
  ASSERT_EQ(to_pose(make_pose(0, 0, 0, 0, 0, s, s), out), "");
  EXPECT_NEAR(out.orientation.norm(), 1.0, 1e-15);
  const mps::Vec3 ex = out.orientation * mps::Vec3(1, 0, 0);
  EXPECT_NEAR(ex.x(), 0.0, 1e-12);
  EXPECT_NEAR(ex.y(), 1.0, 1e-12);

  // Round trip through the message.
  const geometry_msgs::Pose back = to_msg(out);
  EXPECT_NEAR(back.orientation.z, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(back.orientation.w, std::sqrt(0.5), 1e-15);
}

TEST(WrenchMsg, CopiesForceAndTorque) {
  mps::Wrench w;
  w.force = mps::Vec3(1.5, -2.25, 3.0);
  w.torque = mps::Vec3(-4.0, 5.5, -6.75);
  const geometry_msgs::Wrench m = to_msg(w);
  EXPECT_EQ(m.force.x, 1.5);
  EXPECT_EQ(m.force.y, -2.25);
  EXPECT_EQ(m.force.z, 3.0);
  EXPECT_EQ(m.torque.x, -4.0);
  EXPECT_EQ(m.torque.y, 5.5);
  EXPECT_EQ(m.torque.z, -6.75);
}

// ---- clouds on tool_press_2d --------------------------------------------------------------------

class Clouds : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = new mps::Scene(mps::load_scene(MPS_SOURCE_DIR "/config/scenes/tool_press_2d.yaml",
                                            mps::EffectRegistry::builtin()));
    // Distinct values per particle, so that the test can tell which particle a point came from.
    auto& p = scene_->world->particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.pressure[i] = 10.0 + static_cast<double>(i);
      p.velocity[i] = mps::Vec3(0.001 * i, -0.002 * i, 0.0);
      p.number_density[i] = 5.0 + 0.01 * i;
    }
  }
  static void TearDownTestSuite() {
    delete scene_;
    scene_ = nullptr;
  }
  static const mps::World& world() { return *scene_->world; }
  static mps::Scene* scene_;
};
mps::Scene* Clouds::scene_ = nullptr;

std::vector<std::string> field_names(const sensor_msgs::PointCloud2& c) {
  std::vector<std::string> names;
  for (const auto& f : c.fields) names.push_back(f.name);
  return names;
}

void expect_float32_layout(const sensor_msgs::PointCloud2& c, std::size_t fields) {
  ASSERT_EQ(c.fields.size(), fields);
  for (std::size_t k = 0; k < c.fields.size(); ++k) {
    EXPECT_EQ(c.fields[k].datatype, sensor_msgs::PointField::FLOAT32) << c.fields[k].name;
    EXPECT_EQ(c.fields[k].count, 1u) << c.fields[k].name;
    EXPECT_EQ(c.fields[k].offset, 4 * k) << c.fields[k].name;
  }
  EXPECT_EQ(c.point_step, 4 * fields);
  EXPECT_EQ(c.height, 1u);
  EXPECT_EQ(c.row_step, c.width * c.point_step);
  EXPECT_EQ(c.data.size(), static_cast<std::size_t>(c.row_step));
  EXPECT_FALSE(c.is_bigendian);
  EXPECT_TRUE(c.is_dense);
}

TEST_F(Clouds, SceneIsWhatTheTestExpects) {
  // 0.3 m x 0.15 m of water at l0 = 0.01 m; one tool of 0.04 m x 0.1 m (4 x 10 lattice points).
  EXPECT_EQ(world().count(mps::ParticleKind::Fluid), 450u);
  ASSERT_EQ(world().tools.size(), 1u);
  EXPECT_EQ(world().tools.tool(0).name, "probe");
  EXPECT_EQ(world().tools.tool(0).particles, 40u);
}

TEST_F(Clouds, FluidLayoutCountsAndValues) {
  sensor_msgs::PointCloud2 c;
  fill_cloud(world(), CloudKind::Fluid, c);
  EXPECT_EQ(field_names(c), (std::vector<std::string>{"x", "y", "z", "vx", "vy", "vz", "pressure",
                                                      "number_density", "material", "speed"}));
  expect_float32_layout(c, 10);
  EXPECT_EQ(c.width, 450u);

  // Points come in particle order: the k-th point is the k-th fluid particle.
  const auto& p = world().particles;
  const mps::Index water = world().material_index("water");
  ASSERT_GE(water, 0);
  sensor_msgs::PointCloud2ConstIterator<float> it(c, "x");
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != mps::ParticleKind::Fluid) continue;
    ASSERT_LT(k, c.width);
    const float* v = &it[0];  // x y z vx vy vz pressure number_density material speed
    EXPECT_FLOAT_EQ(v[0], p.position[i].x());
    EXPECT_FLOAT_EQ(v[1], p.position[i].y());
    EXPECT_FLOAT_EQ(v[2], 0.0f);
    EXPECT_FLOAT_EQ(v[3], 0.001 * i);
    EXPECT_FLOAT_EQ(v[4], -0.002 * i);
    EXPECT_FLOAT_EQ(v[5], 0.0f);
    EXPECT_FLOAT_EQ(v[6], 10.0 + i);
    EXPECT_FLOAT_EQ(v[7], 5.0 + 0.01 * i);
    EXPECT_FLOAT_EQ(v[8], static_cast<float>(water));
    EXPECT_FLOAT_EQ(v[9], std::hypot(0.001 * i, 0.002 * i));
    // All water lies in the box [0, 0.3] x [0, 0.15].
    EXPECT_TRUE(v[0] > 0.0f && v[0] < 0.3f && v[1] > 0.0f && v[1] < 0.15f) << v[0] << " " << v[1];
    ++it;
    ++k;
  }
  EXPECT_EQ(k, c.width);
}

TEST_F(Clouds, SolidIsTheTankWithoutDummiesOrTool) {
  sensor_msgs::PointCloud2 c;
  fill_cloud(world(), CloudKind::Solid, c);
  EXPECT_EQ(field_names(c), (std::vector<std::string>{"x", "y", "z", "pressure", "index"}));
  expect_float32_layout(c, 5);
  const auto& p = world().particles;
  const auto& tool_index = p.scalar_field(mps::ToolSet::kToolIndex);
  std::size_t tank_walls = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    tank_walls += p.kind[i] == mps::ParticleKind::Wall && tool_index[i] < 0.0 ? 1 : 0;
  }
  EXPECT_GT(tank_walls, 0u);
  EXPECT_EQ(c.width, tank_walls);
  // Tank walls lie outside the tank's inside (x in [0, 0.3], y >= 0), so none in the water or the
  // tool; index is the material.
  for (sensor_msgs::PointCloud2ConstIterator<float> it(c, "x"); it != it.end(); ++it) {
    const float x = it[0], y = it[1];
    EXPECT_TRUE(x < 0.0f || x > 0.3f || y < 0.0f) << x << " " << y;
    EXPECT_FLOAT_EQ(it[2], 0.0f);
    EXPECT_GE(it[3], 10.0f);  // the pressure set above
    EXPECT_GE(it[4], 0.0f);   // material index
  }
}

TEST_F(Clouds, ToolsHoldTheProbeAtItsScenePose) {
  sensor_msgs::PointCloud2 c;
  fill_cloud(world(), CloudKind::Tools, c);
  EXPECT_EQ(field_names(c), (std::vector<std::string>{"x", "y", "z", "pressure", "index"}));
  expect_float32_layout(c, 5);
  const auto& p = world().particles;
  const auto& tool_index = p.scalar_field(mps::ToolSet::kToolIndex);
  std::size_t tool_walls = 0, tool_all = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (tool_index[i] < 0.0) continue;
    ++tool_all;
    tool_walls += p.kind[i] != mps::ParticleKind::Dummy ? 1 : 0;
  }
  EXPECT_EQ(tool_all, 40u);
  EXPECT_GT(tool_walls, 0u);
  EXPECT_EQ(c.width, tool_walls);
  // The probe box [-0.02, 0.02] x [0, 0.1] in its frame, at (0.15, 0.2): index 0 (the one tool).
  for (sensor_msgs::PointCloud2ConstIterator<float> it(c, "x"); it != it.end(); ++it) {
    EXPECT_GT(it[0], 0.13f);
    EXPECT_LT(it[0], 0.17f);
    EXPECT_GT(it[1], 0.2f);
    EXPECT_LT(it[1], 0.3f);
    EXPECT_FLOAT_EQ(it[4], 0.0f);
  }
}

TEST_F(Clouds, KindsPartitionTheNonDummyParticles) {
  sensor_msgs::PointCloud2 f, s, t;
  fill_cloud(world(), CloudKind::Fluid, f);
  fill_cloud(world(), CloudKind::Solid, s);
  fill_cloud(world(), CloudKind::Tools, t);
  const auto& w = world();
  EXPECT_EQ(f.width + s.width + t.width,
            w.count(mps::ParticleKind::Fluid) + w.count(mps::ParticleKind::Wall));
}

TEST(CloudsNoTools, SceneWithoutToolsHasEmptyToolCloud) {
  mps::Scene scene = mps::load_scene(MPS_SOURCE_DIR "/config/scenes/hydrostatic_2d.yaml",
                                     mps::EffectRegistry::builtin());
  sensor_msgs::PointCloud2 t, s;
  fill_cloud(*scene.world, CloudKind::Tools, t);
  EXPECT_EQ(t.width, 0u);
  EXPECT_TRUE(t.data.empty());
  fill_cloud(*scene.world, CloudKind::Solid, s);
  EXPECT_EQ(s.width, scene.world->count(mps::ParticleKind::Wall));
}

TEST(ElasticCloud, CarriesTheDamageField) {
  // The cut vessel section: after a cut and one step, the vessel cloud's damage field is the
  // particles' damage (share of broken bonds), point by point in particle order.
  mps::Scene scene =
      mps::load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_cut_2d.yaml",
                      mps::EffectRegistry::builtin(), {"effects[0].cuts=[]"});
  mps::World& w = *scene.world;
  mps::Elasticity* elasticity = nullptr;
  for (const auto& e : scene.stepper->pipeline()) {
    if (auto* el = dynamic_cast<mps::Elasticity*>(e.get())) elasticity = el;
  }
  ASSERT_NE(elasticity, nullptr);
  EXPECT_GT(elasticity->cut(w, mps::Vec3(0.0085, 0.0, 0.0), 0.0025), 20);
  scene.stepper->step();
  sensor_msgs::PointCloud2 c;
  fill_cloud(w, CloudKind::Elastic, c);
  ASSERT_EQ(c.fields.back().name, "damage");
  EXPECT_EQ(c.width, w.count(mps::ParticleKind::Solid));
  const auto& damage = w.particles.scalar_field(mps::Elasticity::kDamage);
  sensor_msgs::PointCloud2ConstIterator<float> it(c, "damage");
  int damaged = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if (w.particles.kind[i] != mps::ParticleKind::Solid) continue;
    EXPECT_FLOAT_EQ(*it, static_cast<float>(damage[i]));
    damaged += *it > 0.0f;
    ++it;
  }
  EXPECT_GT(damaged, 10);
}

// ---- display surface ---------------------------------------------------------------------------

TEST(SurfaceMarker, ThreePointsPerTriangleInOrderColourFrameScaleOnePoseIdentity) {
  mps::SurfaceMesh mesh;  // a tetrahedron, outward winding
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  ASSERT_GT(mesh.enclosed_volume(), 0.0);
  std_msgs::Header header;
  header.frame_id = "world";
  header.stamp = ros::Time(12.5);
  std_msgs::ColorRGBA colour;
  colour.r = 0.25f, colour.g = 0.5f, colour.b = 0.75f, colour.a = 0.8f;
  const auto m = to_marker(mesh, header, "blood", colour);
  EXPECT_EQ(m.header.frame_id, "world");
  EXPECT_EQ(m.header.stamp, ros::Time(12.5));
  EXPECT_EQ(m.ns, "blood");
  EXPECT_EQ(m.id, 0);
  EXPECT_EQ(m.type, visualization_msgs::Marker::TRIANGLE_LIST);
  EXPECT_EQ(m.action, visualization_msgs::Marker::ADD);
  ASSERT_EQ(m.points.size(), 3 * mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto& p = m.points[3 * t + k];
      const auto& v = mesh.vertices[mesh.triangles[t][k]];
      EXPECT_EQ(p.x, v.x());
      EXPECT_EQ(p.y, v.y());
      EXPECT_EQ(p.z, v.z());
    }
  }
  EXPECT_TRUE(m.colors.empty()) << "one colour for the whole surface";
  EXPECT_FLOAT_EQ(m.color.r, 0.25f);
  EXPECT_FLOAT_EQ(m.color.g, 0.5f);
  EXPECT_FLOAT_EQ(m.color.b, 0.75f);
  EXPECT_FLOAT_EQ(m.color.a, 0.8f);
  EXPECT_EQ(m.scale.x, 1.0);
  EXPECT_EQ(m.scale.y, 1.0);
  EXPECT_EQ(m.scale.z, 1.0);
  EXPECT_EQ(m.pose.position.x, 0.0);
  EXPECT_EQ(m.pose.position.y, 0.0);
  EXPECT_EQ(m.pose.position.z, 0.0);
  EXPECT_EQ(m.pose.orientation.x, 0.0);
  EXPECT_EQ(m.pose.orientation.y, 0.0);
  EXPECT_EQ(m.pose.orientation.z, 0.0);
  EXPECT_EQ(m.pose.orientation.w, 1.0);
}

TEST(SurfaceMarker, EmptyMeshDeletesTheMarker) {
  std_msgs::Header header;
  header.frame_id = "world";
  const auto m = to_marker(mps::SurfaceMesh{}, header, "blood", std_msgs::ColorRGBA{});
  EXPECT_EQ(m.action, visualization_msgs::Marker::DELETE);
  EXPECT_TRUE(m.points.empty());
  EXPECT_EQ(m.ns, "blood");
}

TEST(SurfaceMarker, SurfaceOfTheScenesFluid) {
  // The surface of tool_press_2d's water (a 2D scene: a slab l0 thick) as a marker.
  mps::Scene scene = mps::load_scene(MPS_SOURCE_DIR "/config/scenes/tool_press_2d.yaml",
                                     mps::EffectRegistry::builtin());
  const auto& w = *scene.world;
  ASSERT_EQ(scene.output.surface.materials, std::vector<std::string>{"water"});
  mps::ParticleSurface surface(scene.output.surface, w.spacing);
  const mps::Index water = w.material_index("water");
  const auto mesh = surface.build(w, water);
  ASSERT_FALSE(mesh.empty());
  std_msgs::Header header;
  header.frame_id = "world";
  const auto m = to_marker(mesh, header, "water",
                           surface_colour(w.materials[static_cast<std::size_t>(water)]));
  EXPECT_EQ(m.points.size(), 3 * mesh.triangles.size());
  EXPECT_EQ(m.color.a, 1.0f);
  EXPECT_GT(m.color.r, m.color.b) << "fluids are shown red";
  for (const auto& p : m.points) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    EXPECT_LE(std::abs(p.z), 0.6 * w.spacing);
  }
}

}  // namespace
}  // namespace mps_sim
