#include "mps_sim/ros/conversions.hpp"

#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>

namespace mps_sim {

std::string to_pose(const geometry_msgs::Pose& msg, mps::Pose& out) {
  const auto& p = msg.position;
  const auto& q = msg.orientation;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
    return "non-finite position";
  }
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w)) {
    return "non-finite orientation";
  }
  const double n = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (n < 1e-9) return "zero quaternion";
  out.position = mps::Vec3(p.x, p.y, p.z);
  out.orientation = Eigen::Quaterniond(q.w / n, q.x / n, q.y / n, q.z / n);
  return "";
}

geometry_msgs::Pose to_msg(const mps::Pose& pose) {
  geometry_msgs::Pose m;
  m.position.x = pose.position.x();
  m.position.y = pose.position.y();
  m.position.z = pose.position.z();
  m.orientation.x = pose.orientation.x();
  m.orientation.y = pose.orientation.y();
  m.orientation.z = pose.orientation.z();
  m.orientation.w = pose.orientation.w();
  return m;
}

geometry_msgs::TransformStamped to_transform(const mps::Pose& pose, const std::string& parent,
                                             const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  const geometry_msgs::Pose p = to_msg(pose);
  t.transform.translation.x = p.position.x;
  t.transform.translation.y = p.position.y;
  t.transform.translation.z = p.position.z;
  t.transform.rotation = p.orientation;
  return t;
}

geometry_msgs::Wrench to_msg(const mps::Wrench& w) {
  geometry_msgs::Wrench m;
  m.force.x = w.force.x();
  m.force.y = w.force.y();
  m.force.z = w.force.z();
  m.torque.x = w.torque.x();
  m.torque.y = w.torque.y();
  m.torque.z = w.torque.z();
  return m;
}

namespace {

bool belongs(const mps::World& world, std::size_t i, CloudKind kind,
             const std::vector<double>* tool) {
  const bool is_tool = tool && (*tool)[i] >= 0.0;
  switch (kind) {
    case CloudKind::Fluid:
      return mps::moves_freely(world.particles.kind[i]);
    case CloudKind::Solid:
      return world.particles.kind[i] == mps::ParticleKind::Wall && !is_tool;
    case CloudKind::Elastic:
      return world.particles.kind[i] == mps::ParticleKind::Solid;
    case CloudKind::Tools:
      return is_tool && world.particles.kind[i] != mps::ParticleKind::Dummy;
  }
  return false;
}

}  // namespace

void fill_cloud(const mps::World& world, CloudKind kind, sensor_msgs::PointCloud2& cloud) {
  const auto& p = world.particles;
  const std::vector<double>* tool =
      p.has_field(mps::ToolSet::kToolIndex) ? &p.scalar_field(mps::ToolSet::kToolIndex) : nullptr;
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) n += belongs(world, i, kind, tool) ? 1 : 0;

  sensor_msgs::PointCloud2Modifier mod(cloud);
  using sensor_msgs::PointField;
  if (kind == CloudKind::Fluid) {
    mod.setPointCloud2Fields(10, "x", 1, PointField::FLOAT32, "y", 1, PointField::FLOAT32, "z", 1,
                             PointField::FLOAT32, "vx", 1, PointField::FLOAT32, "vy", 1,
                             PointField::FLOAT32, "vz", 1, PointField::FLOAT32, "pressure", 1,
                             PointField::FLOAT32, "number_density", 1, PointField::FLOAT32,
                             "material", 1, PointField::FLOAT32, "speed", 1, PointField::FLOAT32);
  } else {
    mod.setPointCloud2Fields(5, "x", 1, PointField::FLOAT32, "y", 1, PointField::FLOAT32, "z", 1,
                             PointField::FLOAT32, "pressure", 1, PointField::FLOAT32, "index", 1,
                             PointField::FLOAT32);
  }
  mod.resize(n);
  cloud.height = 1;
  cloud.width = static_cast<uint32_t>(n);
  cloud.is_dense = true;
  if (kind == CloudKind::Elastic) {
    mod.setPointCloud2Fields(9, "x", 1, PointField::FLOAT32, "y", 1, PointField::FLOAT32, "z", 1,
                             PointField::FLOAT32, "pressure", 1, PointField::FLOAT32,
                             "von_mises_stress", 1, PointField::FLOAT32, "equivalent_strain", 1,
                             PointField::FLOAT32, "displacement", 1, PointField::FLOAT32,
                             "material", 1, PointField::FLOAT32, "damage", 1, PointField::FLOAT32);
    mod.resize(n);
  }
  sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  sensor_msgs::PointCloud2Iterator<float> pr(cloud, "pressure");
  if (kind == CloudKind::Elastic) {
    // The elastic bodies (vessel wall): RViz colours them by stress, strain or displacement.
    const auto* stress =
        p.has_field("von_mises_stress") ? &p.scalar_field("von_mises_stress") : nullptr;
    const auto* strain =
        p.has_field("equivalent_strain") ? &p.scalar_field("equivalent_strain") : nullptr;
    const auto* x0 =
        p.has_field(mps::kInitialPosition) ? &p.vector_field(mps::kInitialPosition) : nullptr;
    const auto* damage = p.has_field("damage") ? &p.scalar_field("damage") : nullptr;
    sensor_msgs::PointCloud2Iterator<float> vm(cloud, "von_mises_stress"),
        eq(cloud, "equivalent_strain"), disp(cloud, "displacement"), mat(cloud, "material"),
        dmg(cloud, "damage");
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!belongs(world, i, kind, tool)) continue;
      *x = p.position[i].x();
      *y = p.position[i].y();
      *z = p.position[i].z();
      *pr = p.pressure[i];
      *vm = stress ? (*stress)[i] : 0.0;
      *eq = strain ? (*strain)[i] : 0.0;
      *disp = x0 ? (p.position[i] - (*x0)[i]).norm() : 0.0;
      *mat = p.material[i];
      *dmg = damage ? (*damage)[i] : 0.0;  // share of the reference bonds broken (rupture)
      ++x, ++y, ++z, ++pr, ++vm, ++eq, ++disp, ++mat, ++dmg;
    }
  } else if (kind == CloudKind::Fluid) {
    sensor_msgs::PointCloud2Iterator<float> vx(cloud, "vx"), vy(cloud, "vy"), vz(cloud, "vz");
    sensor_msgs::PointCloud2Iterator<float> nd(cloud, "number_density"), mat(cloud, "material"),
        sp(cloud, "speed");
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!belongs(world, i, kind, tool)) continue;
      *x = p.position[i].x();
      *y = p.position[i].y();
      *z = p.position[i].z();
      *vx = p.velocity[i].x();
      *vy = p.velocity[i].y();
      *vz = p.velocity[i].z();
      *pr = p.pressure[i];
      *nd = p.number_density[i];
      *mat = p.material[i];
      *sp = p.velocity[i].norm();
      ++x;
      ++y;
      ++z;
      ++vx;
      ++vy;
      ++vz;
      ++pr;
      ++nd;
      ++mat;
      ++sp;
    }
  } else {
    sensor_msgs::PointCloud2Iterator<float> idx(cloud, "index");
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!belongs(world, i, kind, tool)) continue;
      *x = p.position[i].x();
      *y = p.position[i].y();
      *z = p.position[i].z();
      *pr = p.pressure[i];
      *idx = kind == CloudKind::Tools ? (*tool)[i] : p.material[i];
      ++x;
      ++y;
      ++z;
      ++pr;
      ++idx;
    }
  }
}

visualization_msgs::Marker to_marker(const mps::SurfaceMesh& mesh, const std_msgs::Header& header,
                                     const std::string& ns, const std_msgs::ColorRGBA& colour) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = 0;
  m.type = visualization_msgs::Marker::TRIANGLE_LIST;
  m.action = mesh.empty() ? visualization_msgs::Marker::DELETE : visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;  // vertices are in the header's frame
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.color = colour;
  m.points.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    for (const int v : t) {
      geometry_msgs::Point p;
      p.x = mesh.vertices[v].x();
      p.y = mesh.vertices[v].y();
      p.z = mesh.vertices[v].z();
      m.points.push_back(p);
    }
  }
  return m;
}

std_msgs::ColorRGBA surface_colour(const mps::Material& material) {
  std_msgs::ColorRGBA c;
  switch (material.behaviour) {
    case mps::Behaviour::Fluid:
      c.r = 0.6f, c.g = 0.02f, c.b = 0.05f, c.a = 1.0f;
      break;
    case mps::Behaviour::ElasticSolid:
      c.r = 0.95f, c.g = 0.65f, c.b = 0.6f, c.a = 0.4f;
      break;
    case mps::Behaviour::FixedWall:
    case mps::Behaviour::KinematicTool:
      c.r = c.g = c.b = 0.6f, c.a = 1.0f;
      break;
  }
  return c;
}

}  // namespace mps_sim
