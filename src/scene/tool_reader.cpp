#include "tool_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "mps_sim/scene/urdf_tool.hpp"
#include "shape_reader.hpp"

namespace mps {

namespace {

// A pose (and, for a keyframe, its time t).
Pose read_pose(const ParamReader& p, int d, double* t = nullptr) {
  PoseKeys k;
  pose_keys().read(p, k, ReadContext{d});
  if (t != nullptr) *t = k.t;
  Pose pose;
  pose.position = k.position;
  if (d == 2) {
    pose.orientation = Eigen::AngleAxisd(k.angle, Vec3::UnitZ());
  } else if (p.has("orientation")) {
    const YAML::Node q = p.node()["orientation"];
    if (!q.IsSequence() || q.size() != 4) p.fail("orientation", "expected [x, y, z, w]");
    double c[4];
    for (int k = 0; k < 4; ++k) {
      try {
        c[k] = q[k].as<double>();
      } catch (const YAML::Exception&) {
        p.fail("orientation", "expected [x, y, z, w] as numbers");
      }
      if (!std::isfinite(c[k])) p.fail("orientation", "must be finite");
    }
    pose.orientation = Eigen::Quaterniond(c[3], c[0], c[1], c[2]);
    if (pose.orientation.norm() < 1e-9) p.fail("orientation", "zero quaternion");
    pose.orientation.normalize();
  }
  return pose;
}

}  // namespace

GeometryBand tool_band(const ToolKeys& k, double l0) {
  return geometry_band(k.shape.offset, k.layers, 2, 0.0, l0);
}

// A tool: a filled shape in the tool frame; its outer `layers` are wall particles, the core deeper
// than that is dummy (it only completes the number density). Its pose comes from `pose` and then
// from `trajectory` (keyframes, interpolated) or, in the ROS node, from tf / PoseStamped.
// The tool's shape: scene shape keys, or `urdf: {file, link}` (file relative to the scene file;
// replaced by the robot_description text when the caller gives one).
std::unique_ptr<Shape> tool_shape(const ParamReader& p, const ToolKeys& k, int d,
                                  const LoadOptions& options, GeometryCache& geometry) {
  if (!p.has("urdf")) {
    bool tube = false;
    return make_shape(p, k.shape, d, tube, geometry, tool_band(k, geometry.spacing()));
  }
  const ParamReader u = p.child("urdf");
  UrdfKeys urdf;
  urdf_keys().read(u, urdf);
  if (!options.robot_description.empty()) {
    return urdf_link_shape(options.robot_description, urdf.link, options.robot_description_source);
  }
  if (!u.has("file")) u.fail("file", "missing required key");
  const std::string file = relative_to_scene(p, urdf.file);
  std::ifstream in(file);
  if (!in) u.fail("file", "cannot open URDF file " + file);
  std::stringstream text;
  text << in.rdbuf();
  try {
    return urdf_link_shape(text.str(), urdf.link, file);
  } catch (const SceneError& e) {
    u.fail("file", e.what());
  }
}

void read_tool(const ParamReader& p, const ToolKeys& k, World& w, const Shape& shape) {
  const int d = w.dimension();
  ToolSet::Tool tool;
  tool.name = k.name;
  if (w.tools.find(tool.name) >= 0) p.fail("name", "tool '" + tool.name + "' is defined twice");
  tool.frame = p.has("frame") ? k.frame : tool.name;
  const std::string mat = p.text("material");
  tool.material = w.material_index(mat);
  if (tool.material < 0) p.fail("material", "unknown material '" + mat + "'");
  if (w.materials[tool.material].behaviour != Behaviour::KinematicTool) {
    p.fail("material", "a tool's material must have behaviour kinematic_tool");
  }
  tool.max_speed = k.max_speed;
  if (p.has("pose")) tool.pose = read_pose(p.child("pose"), d);
  const int layers = k.layers;
  Vec3 lo, hi;
  shape.bounds(lo, hi);
  const double l0 = w.spacing;
  std::vector<Vec3> points;
  std::vector<ParticleKind> kinds;
  std::vector<double> depths;  // distance below the tool's surface
  const double eps = 1e-9 * l0;
  const auto k0 = [&](int a) {
    return static_cast<std::int64_t>(std::floor(lo[a] / l0 - 0.5)) - 1;
  };
  const auto k1 = [&](int a) { return static_cast<std::int64_t>(std::ceil(hi[a] / l0 - 0.5)) + 1; };
  for (std::int64_t k = d == 3 ? k0(2) : 0; k <= (d == 3 ? k1(2) : 0); ++k) {
    for (std::int64_t j = k0(1); j <= k1(1); ++j) {
      for (std::int64_t i = k0(0); i <= k1(0); ++i) {
        const Vec3 x((i + 0.5) * l0, (j + 0.5) * l0, d == 3 ? (k + 0.5) * l0 : 0.0);
        const double sd = shape.signed_distance(x);
        if (sd >= -eps || !shape.admits(x)) continue;
        points.push_back(x);
        kinds.push_back(sd > -layers * l0 ? ParticleKind::Wall : ParticleKind::Dummy);
        depths.push_back(-sd);
      }
    }
  }
  if (points.empty()) p.fail("shape", "the tool shape holds no particle at this spacing");
  // Body particles where the tool starts are removed: the tool displaces them.
  {
    auto& part = w.particles;
    std::vector<bool> keep(part.size(), true);
    bool any = false;
    const Eigen::Quaterniond inv = tool.pose.orientation.conjugate();
    for (std::size_t i = 0; i < part.size(); ++i) {
      const Vec3 local = inv * (part.position[i] - tool.pose.position);
      if (shape.signed_distance(local) < 0.5 * l0) {
        keep[i] = false;
        any = true;
      }
    }
    if (any) part.keep_only(keep);
  }
  const int index = w.tools.add_tool(w, tool, points, kinds);
  {
    auto& depth = w.particles.scalar_field(kWallDistance);
    for (std::size_t n = 0; n < depths.size(); ++n)
      depth[depth.size() - depths.size() + n] = depths[n];
  }
  double last = -1e300;
  for (const auto& kp : p.sequence("trajectory")) {
    if (!kp.has("t")) kp.fail("t", "missing required key");
    double t = 0.0;
    const Pose pose = read_pose(kp, d, &t);
    if (t <= last) kp.fail("t", "keyframe times must increase");
    last = t;
    const std::string why = w.tools.add_pose(index, t, pose);
    if (!why.empty()) kp.fail("t", why);
  }
}

}  // namespace mps
