#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <unordered_set>

#include "mps_sim/mps/reference_density.hpp"
#include "mps_sim/scene/image_geometry.hpp"
#include "mps_sim/scene/level_set_shape.hpp"
#include "mps_sim/scene/mesh_geometry.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/scene/probe_reader.hpp"
#include "mps_sim/scene/scene.hpp"
#include "mps_sim/scene/shapes.hpp"
#include "mps_sim/scene/urdf_tool.hpp"

namespace mps {

namespace {

// ---- --set overrides --------------------------------------------------------------------------

// Applies "a.b[2].c=value" and returns the key in the dotted form errors use ("a.b[2].c").
std::string apply_override(YAML::Node root, const std::string& file,
                           const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw SceneError(file + ": --set " + assignment + ": expected key=value");
  }
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw SceneError(file + ": --set " + path + ": bad value: " + e.msg);
  }
  std::vector<std::string> parts;
  std::string part;
  for (char c : path) {
    if (c == '.' || c == '[' || c == ']') {
      if (!part.empty()) parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  if (!part.empty()) parts.push_back(part);
  if (parts.empty()) throw SceneError(file + ": --set " + assignment + ": expected key=value");
  // A list is indexed by a number, and only maps and lists have items.
  const auto index_in = [&](const YAML::Node& list, const std::string& item) {
    if (item.empty() || item.size() > 9 || !std::all_of(item.begin(), item.end(), ::isdigit)) {
      throw SceneError(file + ": --set " + path + ": '" + item +
                       "' is not an item number, and the node there is a list");
    }
    const std::size_t idx = std::stoul(item);
    if (idx >= list.size()) throw SceneError(file + ": --set " + path + ": no item " + item);
    return idx;
  };
  const auto check_container = [&](const YAML::Node& node, const std::string& item) {
    if (node.IsScalar()) {
      throw SceneError(file + ": --set " + path + ": '" + item + "' is inside a value, not a map");
    }
  };
  // yaml-cpp nodes are handles: walk down by reassigning, then assign the leaf.
  std::vector<YAML::Node> chain{root};
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    YAML::Node cur = chain.back();
    check_container(cur, parts[k]);
    YAML::Node next;
    if (cur.IsSequence()) {
      next = cur[index_in(cur, parts[k])];
    } else {
      if (!cur[parts[k]])
        cur[parts[k]] = YAML::Node(YAML::NodeType::Map);  // e.g. --set collision.enabled=false
      next = cur[parts[k]];
    }
    chain.push_back(next);
  }
  YAML::Node parent = chain.back();
  check_container(parent, parts.back());
  if (parent.IsSequence()) {
    parent[index_in(parent, parts.back())] = value;
  } else {
    parent[parts.back()] = value;
  }
  std::string dotted;
  for (const auto& part : parts) {
    const bool index = !part.empty() && std::all_of(part.begin(), part.end(), ::isdigit);
    dotted += index ? "[" + part + "]" : (dotted.empty() ? part : "." + part);
  }
  return dotted;
}

// ---- settings blocks --------------------------------------------------------------------------

TimeStepSettings read_time_step(const ParamReader& r) {
  TimeStepSettings ts;
  if (!r.has("time_step")) return ts;
  const ParamReader p = r.child("time_step");
  p.expect_keys({"mode", "dt", "max_dt", "courant", "min_dt"});
  const std::string mode = p.text("mode", "fixed");
  if (mode != "fixed" && mode != "adaptive") p.fail("mode", "expected fixed or adaptive");
  ts.adaptive = mode == "adaptive";
  ts.dt = ts.adaptive ? p.positive("max_dt", p.positive("dt", ts.dt)) : p.positive("dt");
  ts.courant = p.positive("courant", ts.courant);
  ts.min_dt = p.positive("min_dt", ts.min_dt);
  if (ts.courant > 2.0) p.fail("courant", "must be <= 2 for the explicit part to make sense");
  return ts;
}

PressureSettings read_pressure(const ParamReader& r) {
  PressureSettings s;
  if (!r.has("pressure")) return s;
  const ParamReader p = r.child("pressure");
  p.expect_keys({"solver", "preconditioner", "tolerance", "max_iterations", "surface_threshold",
                 "surface_detector", "surface_occupancy", "relaxation", "compressibility",
                 "clamp_negative", "minimum_pressure_gradient", "source", "relaxation_time",
                 "multiphase_gradient"});
  s.solver = p.text("solver", s.solver);
  if (s.solver != "cg" && s.solver != "cholmod") p.fail("solver", "expected cholmod or cg");
  s.preconditioner = p.text("preconditioner", s.preconditioner);
  if (s.preconditioner != "jacobi" && s.preconditioner != "incomplete_cholesky" &&
      s.preconditioner != "amg") {
    p.fail("preconditioner", "expected jacobi, incomplete_cholesky or amg");
  }
  s.tolerance = p.positive("tolerance", s.tolerance);
  s.max_iterations = p.integer("max_iterations", s.max_iterations);
  if (s.max_iterations < 1) p.fail("max_iterations", "must be >= 1");
  s.surface_threshold = p.positive("surface_threshold", s.surface_threshold);
  if (s.surface_threshold >= 1.0) p.fail("surface_threshold", "must be < 1");
  s.surface_detector = p.text("surface_detector", s.surface_detector);
  if (s.surface_detector != "number_density" && s.surface_detector != "occupancy") {
    p.fail("surface_detector", "expected number_density or occupancy");
  }
  s.surface_occupancy = p.positive("surface_occupancy", s.surface_occupancy);
  if (s.surface_occupancy >= 1.0) p.fail("surface_occupancy", "must be < 1");
  s.relaxation = p.positive("relaxation", s.relaxation);
  s.relaxation_time = p.number("relaxation_time", s.relaxation_time);
  if (s.relaxation_time < 0.0) p.fail("relaxation_time", "must be >= 0 (0: off)");
  s.multiphase_gradient = p.text("multiphase_gradient", s.multiphase_gradient);
  if (s.multiphase_gradient != "smoothed" && s.multiphase_gradient != "pairwise") {
    p.fail("multiphase_gradient", "expected smoothed or pairwise");
  }
  s.source = p.text("source", s.source);
  if (s.source != "density" && s.source != "mixed") p.fail("source", "expected density or mixed");
  s.compressibility = p.number("compressibility", s.compressibility);
  if (s.compressibility < 0.0) p.fail("compressibility", "must be >= 0");
  s.clamp_negative = p.flag("clamp_negative", s.clamp_negative);
  s.minimum_pressure_gradient = p.flag("minimum_pressure_gradient", s.minimum_pressure_gradient);
  return s;
}

CollisionSettings read_collision(const ParamReader& r) {
  CollisionSettings c;
  if (!r.has("collision")) return c;
  const ParamReader p = r.child("collision");
  p.expect_keys(
      {"enabled", "distance", "solid_distance", "light_distance", "restitution", "wall_push_out"});
  c.enabled = p.flag("enabled", c.enabled);
  c.distance = p.positive("distance", c.distance);
  c.solid_distance = p.positive("solid_distance", c.solid_distance);
  c.light_distance = p.number("light_distance", c.light_distance);
  if (c.light_distance < 0.0) p.fail("light_distance", "must be >= 0 (0: distance)");
  c.restitution = p.number("restitution", c.restitution);
  if (c.restitution < 0.0 || c.restitution > 1.0) p.fail("restitution", "must be in [0, 1]");
  c.wall_push_out = p.flag("wall_push_out", c.wall_push_out);
  return c;
}

// shifting: {method: none | fickian, coefficient: A, max_shift: l0, free_surface: true,
// fields: [...]} (particle_shifting.hpp). Without `fields` the shift carries the effects' own
// state (Effect::carried_fields: the polymer stress, or its log conformation).
ShiftingSettings read_shifting(const ParamReader& r) {
  ShiftingSettings s;
  if (!r.has("shifting")) return s;
  const ParamReader p = r.child("shifting");
  p.expect_keys({"method", "coefficient", "max_shift", "free_surface", "fields"});
  s.method = p.text("method", s.method);
  if (s.method != "none" && s.method != "fickian") p.fail("method", "expected none or fickian");
  s.coefficient = p.positive("coefficient", s.coefficient);
  if (s.coefficient > 0.5) p.fail("coefficient", "must be <= 0.5 (larger overshoots the lattice)");
  s.max_shift = p.positive("max_shift", s.max_shift);
  if (s.max_shift > 0.5) p.fail("max_shift", "must be <= 0.5 (in units of spacing)");
  s.free_surface = p.flag("free_surface", s.free_surface);
  if (p.has("fields")) s.fields = p.names("fields"), s.fields_from_effects = false;
  return s;
}

NeighborSettings read_neighbors(const ParamReader& r) {
  NeighborSettings s;
  if (!r.has("neighbors")) return s;
  const ParamReader p = r.child("neighbors");
  p.expect_keys({"skin", "reorder_interval"});
  s.skin = p.number("skin", s.skin);
  if (s.skin < 0.0) p.fail("skin", "must be >= 0");
  s.reorder_interval = p.integer("reorder_interval", s.reorder_interval);
  return s;
}

StabilitySettings read_stability(const ParamReader& r) {
  StabilitySettings s;
  if (!r.has("stability")) return s;
  const ParamReader p = r.child("stability");
  p.expect_keys({"max_courant", "max_speed", "max_rollbacks"});
  s.max_courant = p.positive("max_courant", s.max_courant);
  s.max_speed = p.positive("max_speed", s.max_speed);
  s.max_rollbacks = p.integer("max_rollbacks", s.max_rollbacks);
  return s;
}

KernelRadii read_kernel(const ParamReader& r) {
  KernelRadii k;
  if (!r.has("kernel")) return k;
  const ParamReader p = r.child("kernel");
  p.expect_keys({"number_density_radius", "gradient_radius", "laplacian_radius"});
  k.number_density = p.positive("number_density_radius", k.number_density);
  k.gradient = p.positive("gradient_radius", k.gradient);
  k.laplacian = p.positive("laplacian_radius", k.laplacian);
  for (const char* key : {"number_density_radius", "gradient_radius", "laplacian_radius"}) {
    if (p.has(key) && p.number(key) <= 1.0) p.fail(key, "must be > 1 (in units of spacing)");
  }
  return k;
}

// The materials meshed unless output.surface.materials says: the fluids (the blood), else the
// elastic solids.
std::vector<std::string> default_surface_materials(const std::vector<Material>& materials) {
  std::vector<std::string> names;
  for (const Behaviour b : {Behaviour::Fluid, Behaviour::ElasticSolid}) {
    for (const auto& m : materials) {
      if (m.behaviour == b) names.push_back(m.name);
    }
    if (!names.empty()) break;
  }
  return names;
}

// output.surface: `true`/`false`, or a mapping (then enabled unless it says enabled: false).
SurfaceSettings read_surface(const ParamReader& out, const std::vector<Material>& materials) {
  SurfaceSettings s;
  if (out.has("surface") && out.node()["surface"].IsScalar()) {
    s.enabled = out.flag("surface", false);
  } else if (out.has("surface")) {
    const ParamReader p = out.child("surface");
    p.expect_keys(
        {"enabled", "materials", "voxel_size", "radius", "smoothing", "offset", "adaptivity"});
    s.enabled = p.flag("enabled", true);
    if (p.has("materials")) {
      s.materials = p.names("materials");
      if (s.materials.empty()) p.fail("materials", "list at least one material");
      for (std::size_t k = 0; k < s.materials.size(); ++k) {
        const std::string& m = s.materials[k];
        if (std::find(s.materials.begin(), s.materials.begin() + k, m) != s.materials.begin() + k) {
          p.fail("materials", "material '" + m + "' is listed twice");
        }
        if (std::none_of(materials.begin(), materials.end(),
                         [&](const Material& x) { return x.name == m; })) {
          std::string known;
          for (const auto& x : materials) known += (known.empty() ? "" : ", ") + x.name;
          p.fail("materials", "unknown material '" + m + "' (materials: " + known + ")");
        }
      }
    }
    s.voxel_size = p.number("voxel_size", s.voxel_size);
    s.radius = p.number("radius", s.radius);
    s.smoothing = p.integer("smoothing", s.smoothing);
    s.offset = p.number("offset", s.offset);
    s.adaptivity = p.number("adaptivity", s.adaptivity);
    const std::string bad = ParticleSurface::check(s);
    if (!bad.empty()) {
      const auto colon = bad.find(':');
      p.fail(bad.substr(0, colon), bad.substr(colon + 2));
    }
  }
  if (s.materials.empty()) s.materials = default_surface_materials(materials);
  return s;
}

OutputSettings read_output(const ParamReader& r, const std::vector<Material>& materials) {
  OutputSettings o;
  if (!r.has("output")) {
    o.surface.materials = default_surface_materials(materials);
    return o;
  }
  const ParamReader p = r.child("output");
  p.expect_keys({"frame_interval", "vtu", "probe_every", "surface"});
  o.frame_interval = p.positive("frame_interval", o.frame_interval);
  o.vtu = p.flag("vtu", o.vtu);
  o.probe_every = p.integer("probe_every", o.probe_every);
  if (o.probe_every < 1) p.fail("probe_every", "must be >= 1");
  o.surface = read_surface(p, materials);
  return o;
}

std::vector<Material> read_materials(const ParamReader& r, int dim) {
  std::vector<Material> out;
  const ParamReader mats = r.child("materials");
  for (const auto& kv : mats.node()) {
    if (!kv.first.IsScalar()) mats.fail("", "material names must be words");
    Material m;
    m.name = kv.first.as<std::string>();
    const ParamReader p = mats.child(m.name);
    p.expect_keys(
        {"behaviour", "density", "viscosity", "wall_velocity", "youngs_modulus", "poisson_ratio"});
    const std::string b = p.text("behaviour");
    if (b == "fluid") {
      m.behaviour = Behaviour::Fluid;
    } else if (b == "fixed_wall") {
      m.behaviour = Behaviour::FixedWall;
    } else if (b == "kinematic_tool") {
      m.behaviour = Behaviour::KinematicTool;
    } else if (b == "elastic_solid") {
      m.behaviour = Behaviour::ElasticSolid;
      m.youngs_modulus = p.positive("youngs_modulus");
      m.poisson_ratio = p.number("poisson_ratio");
      if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5)) {
        p.fail("poisson_ratio", "must lie in (-1, 0.5) (got " + std::to_string(m.poisson_ratio) +
                                    "; 0.5 is incompressible and has no finite Lame lambda)");
      }
    } else {
      p.fail("behaviour", "unknown behaviour '" + b +
                              "' (expected fluid, elastic_solid, fixed_wall or kinematic_tool)");
    }
    const bool has_mass = m.behaviour == Behaviour::Fluid || m.behaviour == Behaviour::ElasticSolid;
    m.density = has_mass ? p.positive("density") : p.positive("density", 1000.0);
    m.viscosity = p.number("viscosity", 0.0);
    if (m.viscosity < 0.0) p.fail("viscosity", "must be >= 0");
    m.wall_velocity = p.vector("wall_velocity", dim, Vec3::Zero());
    out.push_back(m);
  }
  if (out.empty()) mats.fail("", "at least one material is needed");
  return out;
}

// ---- bodies -----------------------------------------------------------------------------------

struct BodySpec {
  std::unique_ptr<Shape> shape;
  Index material = 0;
  bool wall = false;
  bool solid = false;  // an elastic solid (particles of kind Solid)
  bool block = false;  // a wall body filling its shape (fill: block)
  int wall_layers = 2, dummy_layers = 2;
  bool hollow = false;
  double thickness = 0.0;
  Vec3 velocity = Vec3::Zero();
  double jitter = 0.0;  // random displacement of each particle, at most this (l0) per axis
  std::uint64_t jitter_seed = 0;  // which random displacements (0: the default set)
  Vec3 lo, hi;                    // lattice bounds to scan
};

std::array<bool, 6> read_open_faces(const ParamReader& p, int dim) {
  std::array<bool, 6> open{};
  if (!p.has("open")) return open;
  const YAML::Node n = p.node()["open"];
  if (!n.IsSequence()) p.fail("open", "expected a list of faces such as [+y]");
  for (const auto& f : n) {
    if (!f.IsScalar()) p.fail("open", "expected a list of faces such as [+y]");
    const std::string s = f.as<std::string>();
    bool ok = s.size() == 2 && (s[0] == '+' || s[0] == '-');
    const int axis = ok ? s[1] - 'x' : -1;
    ok = ok && axis >= 0 && axis < dim;
    if (!ok)
      p.fail("open",
             "unknown face '" + s + "' (expected -x, +x, -y, +y" + (dim == 3 ? ", -z, +z)" : ")"));
    open[2 * axis + (s[0] == '+' ? 1 : 0)] = true;
  }
  return open;
}

// ---- patient geometry: shape image (a NIfTI label volume) or mesh (STL/OBJ/PLY) -------------

// The keys of the two geometry shapes (the other shapes reject them).
constexpr const char* kImageOnlyKeys[] = {"label", "voxel_size"};
constexpr const char* kGeometryKeys[] = {"file", "scale", "offset", "clip", "position"};

bool is_geometry_shape(const std::string& shape) {
  return shape == "image" || shape == "mesh";
}

// A file relative to the scene file's folder (as URDF tool files are).
std::string relative_to_scene(const ParamReader& p, const std::string& file) {
  if (file.empty() || file[0] == '/') return file;
  return (std::filesystem::path(p.file()).parent_path() / file).string();
}

// A geometry file relative to the scene file, "a/b/../c" written "a/c" (for messages and the
// cache, which then sees one file however it is named).
std::string geometry_file(const ParamReader& p, const std::string& file) {
  if (file.empty()) return file;
  return std::filesystem::path(relative_to_scene(p, file)).lexically_normal().string();
}

// What a geometry file is converted with: one conversion per distinct source in a scene load.
struct GeometrySource {
  std::string kind, file;
  ImageGeometryOptions image;  // label, scale (0: the file's units), voxel_size
  double mesh_scale = 1.0;
  std::string key() const {
    std::ostringstream k;
    k.precision(17);
    k << kind << '\n'
      << file << '\n'
      << (image.label ? std::to_string(*image.label) : std::string("any")) << '\n'
      << image.scale << '\n'
      << image.voxel_size << '\n'
      << mesh_scale;
    return k.str();
  }
};

GeometrySource read_geometry_source(const ParamReader& p) {
  GeometrySource s;
  s.kind = p.text("shape");
  s.file = geometry_file(p, p.text("file"));
  if (s.file.empty()) p.fail("file", "must name a file");
  if (s.kind == "image") {
    if (p.has("label")) {
      s.image.label = p.integer("label", 0);
      if (*s.image.label == 0)
        p.fail("label", "label 0 is the background (give the shape's label)");
    }
    s.image.scale = p.positive("scale", 0.0);
    s.image.voxel_size = p.positive("voxel_size", 0.0);
  } else {
    for (const char* key : kImageOnlyKeys) {
      if (p.has(key)) p.fail(key, std::string("only for shape: image"));
    }
    s.mesh_scale = p.positive("scale", 1.0);
  }
  return s;
}

// The distances (m) from the file's surface, outside and inside, over which a body or tool needs
// the level set exact: its own surface lies at the offset, walls reach (layers + dummy_layers) l0
// outside it (a tool's displacement check l0 more), a hollow body its thickness inside, a block or
// a tool its layers inside. Beyond these only the sign matters.
struct GeometryBand {
  double exterior = 0.0, interior = 0.0;
};
GeometryBand geometry_band(const ParamReader& p, double l0) {
  const double offset = p.number("offset", 0.0);
  const int layers = std::max(1, p.integer("layers", 2));
  const int dummy = std::max(0, p.integer("dummy_layers", 2));
  const double thickness = p.has("thickness") ? std::abs(p.number("thickness")) : 0.0;
  const double outside = (layers + dummy + 1) * l0;
  const double inside = std::max(thickness, layers * l0) + l0;
  return {std::max(0.0, offset + outside), std::max(0.0, inside - offset)};
}

// Level sets by source for one scene load. Before any body is built, note() gathers the widest
// band each source is needed over (a vessel wall and its blood share one file), so each file is
// read and converted once.
class GeometryCache {
 public:
  explicit GeometryCache(double spacing) : spacing_(spacing) {}
  double spacing() const { return spacing_; }
  // The level-set voxel: half the spacing. Trilinear sampling of a distance field is exact on
  // planes; on a surface of curvature radius R it errs by about voxel^2 / (8 R).
  double voxel() const { return 0.5 * spacing_; }

  // Called before each conversion with the lattice points the body may take and the level set's
  // bytes (it throws when the scene would be too large).
  void set_budget(std::function<void(double lattice_points, double bytes)> budget) {
    budget_ = std::move(budget);
  }

  void note(const ParamReader& p) {
    if (!p.has("shape") || !is_geometry_shape(p.text("shape")) || !p.has("file")) return;
    widen(bands_[read_geometry_source(p).key()], geometry_band(p, spacing_));
  }

  std::unique_ptr<Shape> shape(const ParamReader& p) {
    const GeometrySource src = read_geometry_source(p);
    const Vec3 position = p.vector("position", 3, Vec3::Zero());
    const double offset = p.number("offset", 0.0);
    std::optional<ClipBox> clip;
    if (p.has("clip")) {
      const ParamReader c = p.child("clip");
      c.expect_keys({"min", "max"});
      clip = ClipBox{c.vector("min", 3), c.vector("max", 3)};
      for (int a = 0; a < 3; ++a) {
        if (!(clip->max[a] > clip->min[a])) c.fail("max", "must be larger than min on every axis");
      }
    }
    const std::string key = src.key();
    GeometryBand band = bands_[key];
    widen(band, geometry_band(p, spacing_));
    Entry& e = entries_[key];
    if (!e.level_set || band.exterior > level_set_exterior(*e.level_set) ||
        band.interior > level_set_interior(*e.level_set)) {
      try {
        if (!e.surface) e.surface = std::make_shared<const SurfaceMesh>(surface(src));
        check_level_set(*e.surface, voxel(), band.exterior, band.interior, src.file);
        // The scene's memory check sees this body and its level set before they are made.
        if (budget_) {
          Vec3 lo, hi;
          e.surface->bounds(lo, hi);
          const double reach = std::max(offset, 0.0) + band.exterior;
          lo = (lo + position).array() - reach;
          hi = (hi + position).array() + reach;
          if (clip) {
            lo = lo.cwiseMax(clip->min);
            hi = hi.cwiseMin(clip->max);
          }
          const Vec3 size = (hi - lo).cwiseMax(0.0);
          budget_(size.prod() / std::pow(spacing_, 3),
                  kLevelSetBytesPerVoxel *
                      level_set_voxels(*e.surface, voxel(), band.exterior, band.interior));
        }
        e.level_set = make_level_set(*e.surface, voxel(), band.exterior, band.interior, src.file);
      } catch (const SceneError&) {
        throw;  // the memory check's
      } catch (const GeometryError& err) {
        p.fail(err.key(), err.what());
      } catch (const std::bad_alloc&) {
        p.fail("file", src.file + ": out of memory converting the geometry");
      } catch (const std::exception& err) {  // OpenVDB's and assimp's own exceptions
        p.fail("file", src.file + ": " + err.what());
      }
    }
    return std::make_unique<LevelSetShape>(e.level_set, position, offset, clip);
  }

 private:
  struct Entry {
    std::shared_ptr<const SurfaceMesh> surface;
    std::shared_ptr<const LevelSet> level_set;
  };
  static void widen(GeometryBand& band, const GeometryBand& more) {
    band.exterior = std::max(band.exterior, more.exterior);
    band.interior = std::max(band.interior, more.interior);
  }
  // The file's surface in world coordinates (m).
  SurfaceMesh surface(const GeometrySource& src) const {
    if (src.kind == "mesh") return read_mesh_geometry(src.file, src.mesh_scale);
    ImageGeometry image = read_image_geometry(src.file, src.image);
    // Voxels much coarser than the lattice: the particles would resolve the iso-surface's voxel
    // terraces rather than the vessel. Refused beyond twice the spacing.
    const double coarsest = image.voxel_size.maxCoeff();
    if (coarsest > 2.0 * spacing_) {
      std::ostringstream msg;
      msg.precision(4);
      msg << src.file << ": voxels of " << coarsest * 1e3 << " mm are coarser than twice the "
          << "spacing (" << spacing_ * 1e3 << " mm): resample the segmentation or raise spacing";
      throw GeometryError(msg.str());
    }
    return std::move(image.surface);
  }

  double spacing_;
  std::function<void(double, double)> budget_;
  std::map<std::string, GeometryBand> bands_;
  std::map<std::string, Entry> entries_;
};

// The shape keys shared by bodies and tools: box (min, max, open), disc/sphere (center, radius),
// cylinder/tube (base, axis, radius, length, open_ends), image (file, label, scale, voxel_size,
// offset, clip, position) and mesh (file, scale, offset, clip, position). tube is set for a tube.
std::unique_ptr<Shape> read_shape(const ParamReader& p, int d, bool& tube,
                                  GeometryCache& geometry) {
  const std::string shape = p.text("shape");
  if (is_geometry_shape(shape)) {
    if (d != 3) p.fail("shape", "shape: " + shape + " needs dimension 3");
    return geometry.shape(p);
  }
  for (const char* key : kGeometryKeys) {
    if (p.has(key)) p.fail(key, std::string("only for shape: image or mesh"));
  }
  for (const char* key : kImageOnlyKeys) {
    if (p.has(key)) p.fail(key, std::string("only for shape: image"));
  }
  if (shape == "box") {
    const Vec3 lo = p.vector("min", d), hi = p.vector("max", d);
    for (int a = 0; a < d; ++a) {
      if (!(hi[a] > lo[a])) p.fail("max", "must be larger than min on every axis");
    }
    return std::make_unique<BoxShape>(lo, hi, d, read_open_faces(p, d));
  }
  if (shape == "sphere" || shape == "disc") {
    return std::make_unique<SphereShape>(p.vector("center", d), p.positive("radius"), d);
  }
  if (shape == "cylinder" || shape == "tube") {
    if (d != 3) p.fail("shape", "a cylinder needs dimension 3 (use box or disc in 2D)");
    const Vec3 axis = p.vector("axis", d);
    if (axis.norm() <= 0.0) p.fail("axis", "must be non-zero");
    tube = shape == "tube";
    return std::make_unique<CylinderShape>(p.vector("base", d), axis, p.positive("radius"),
                                           p.positive("length"), p.flag("open_ends", false));
  }
  p.fail("shape", "unknown shape '" + shape +
                      "' (expected box, disc, sphere, cylinder, tube, image or mesh)");
}

BodySpec read_body(const ParamReader& p, const World& w, GeometryCache& geometry) {
  p.expect_keys({"name",     "material",     "shape",      "min",        "max",      "center",
                 "radius",   "base",         "axis",       "length",     "fill",     "thickness",
                 "layers",   "dummy_layers", "open",       "open_ends",  "velocity", "active",
                 "file",     "label",        "scale",      "voxel_size", "offset",   "clip",
                 "position", "jitter",       "jitter_seed"});
  const int d = w.dimension();
  BodySpec b;
  const std::string mat = p.text("material");
  b.material = w.material_index(mat);
  if (b.material < 0) p.fail("material", "unknown material '" + mat + "'");
  b.wall = w.materials[b.material].behaviour == Behaviour::FixedWall;
  b.solid = w.materials[b.material].behaviour == Behaviour::ElasticSolid;
  if (w.materials[b.material].behaviour == Behaviour::KinematicTool) {
    p.fail("material",
           "material '" + mat + "' is a kinematic_tool: list it under tools, not bodies");
  }
  bool tube = false;
  b.shape = read_shape(p, d, tube, geometry);
  b.hollow = tube;
  const std::string fill = p.text("fill", b.hollow ? "hollow" : "filled");
  if (fill == "block") {
    // A wall body normally lines the outside of its shape; a block fills the shape itself
    // (a clamp, a support): wall particles within `layers` of its surface, dummy deeper.
    if (!b.wall) p.fail("fill", "fill: block is for fixed_wall bodies");
    b.block = true;
  } else if (fill != "filled" && fill != "hollow") {
    p.fail("fill", "expected filled, hollow or block (fixed walls)");
  }
  b.hollow = fill == "hollow";
  if (b.hollow && !b.wall) b.thickness = p.positive("thickness");
  b.wall_layers = p.integer("layers", 2);
  b.dummy_layers = p.integer("dummy_layers", 2);
  if (b.wall_layers < 1) p.fail("layers", "must be >= 1");
  if (b.dummy_layers < 0) p.fail("dummy_layers", "must be >= 0");
  b.velocity = p.vector("velocity", d, Vec3::Zero());
  b.jitter = p.number("jitter", 0.0);
  if (b.jitter < 0.0 || b.jitter > 0.25)
    p.fail("jitter", "must be in [0, 0.25] (units of spacing)");
  if (b.jitter > 0.0 && b.wall) p.fail("jitter", "is for fluid and elastic bodies, not walls");
  const int seed = p.integer("jitter_seed", 0);
  if (seed < 0) p.fail("jitter_seed", "must be >= 0");
  if (p.has("jitter_seed") && !(b.jitter > 0.0)) p.fail("jitter_seed", "is for a body with jitter");
  b.jitter_seed = static_cast<std::uint64_t>(seed);
  b.shape->bounds(b.lo, b.hi);
  if (b.wall) {
    const double margin = (b.wall_layers + b.dummy_layers) * w.spacing;
    b.lo -= Vec3::Constant(margin);
    b.hi += Vec3::Constant(margin);
  }
  if (d == 2) b.lo.z() = b.hi.z() = 0.0;
  return b;
}

struct LatticeKey {
  std::int64_t i, j, k;
  bool operator==(const LatticeKey& o) const { return i == o.i && j == o.j && k == o.k; }
};
struct LatticeHash {
  std::size_t operator()(const LatticeKey& k) const {
    return std::hash<std::int64_t>()(k.i * 73856093LL ^ k.j * 19349663LL ^ k.k * 83492791LL);
  }
};

// A displacement of at most `jitter` l0 per axis, uniform, from the lattice point and the seed
// alone (the same scene gives the same particles; another seed, another random set of the same
// statistics). It breaks the lattice's mirror symmetries: a box pulled apart symmetrically has no
// particle on its middle plane, and none can ever cross it.
Vec3 lattice_jitter(const LatticeKey& key, double jitter, std::uint64_t seed, int d) {
  std::mt19937_64 rng(LatticeHash()(key) ^ 0x9e3779b97f4a7c15ULL ^ (seed * 0xbf58476d1ce4e5b9ULL));
  std::uniform_real_distribution<double> u(-jitter, jitter);
  Vec3 dx = Vec3::Zero();
  for (int a = 0; a < d; ++a) dx[a] = u(rng);
  return dx;
}

// Lattice points sit at (i + 1/2) l0, so a box [0, L] holds L / l0 particles per axis and its
// walls start half a spacing outside. Points already taken by an earlier body are skipped.
void fill_body(const BodySpec& b, World& w, std::unordered_set<LatticeKey, LatticeHash>& taken) {
  const double l0 = w.spacing;
  const int d = w.dimension();
  std::int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (int a = 0; a < d; ++a) {
    lo[a] = static_cast<std::int64_t>(std::floor(b.lo[a] / l0 - 0.5)) - 1;
    hi[a] = static_cast<std::int64_t>(std::ceil(b.hi[a] / l0 - 0.5)) + 1;
  }
  const double eps = 1e-9 * l0;
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k) {
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
        Vec3 x((i + 0.5) * l0, (j + 0.5) * l0, d == 3 ? (k + 0.5) * l0 : 0.0);
        if (!b.shape->admits(x)) continue;
        const double sd = b.shape->signed_distance(x);
        ParticleKind kind = b.solid ? ParticleKind::Solid : ParticleKind::Fluid;
        if (b.block) {
          if (sd >= -eps) continue;
          kind = -sd < b.wall_layers * l0 ? ParticleKind::Wall : ParticleKind::Dummy;
        } else if (b.wall) {
          if (sd <= eps) continue;
          if (sd < b.wall_layers * l0) {
            kind = ParticleKind::Wall;
          } else if (sd < (b.wall_layers + b.dummy_layers) * l0) {
            kind = ParticleKind::Dummy;
          } else {
            continue;
          }
        } else {
          if (sd >= -eps) continue;
          if (b.hollow && sd < -b.thickness) continue;
        }
        if (!taken.insert({i, j, k}).second) continue;
        if (b.jitter > 0.0) x += l0 * lattice_jitter({i, j, k}, b.jitter, b.jitter_seed, d);
        const Index idx = w.particles.add(x, kind, b.material);
        w.particles.velocity[idx] = b.wall ? w.materials[b.material].wall_velocity : b.velocity;
        if (b.wall) w.particles.scalar_field(kWallDistance)[idx] = std::abs(sd);
      }
    }
  }
}

// The volume of the box [lo, hi] (an area in 2D): a bound on what a body or tool fills.
double box_volume(const Vec3& lo, const Vec3& hi, int d) {
  double v = 1.0;
  for (int a = 0; a < d; ++a) v *= std::max(0.0, hi[a] - lo[a]);
  return v;
}

double available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (meminfo >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024.0;
  }
  return 8.0 * (1ULL << 30);
}

// ---- tools ------------------------------------------------------------------------------------

Pose read_pose(const ParamReader& p, int d) {
  p.expect_keys({"t", "position", "orientation", "angle"});
  Pose pose;
  pose.position = p.vector("position", d, Vec3::Zero());
  if (d == 2) {
    pose.orientation = Eigen::AngleAxisd(p.number("angle", 0.0), Vec3::UnitZ());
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

// A tool: a filled shape in the tool frame; its outer `layers` are wall particles, the core deeper
// than that is dummy (it only completes the number density). Its pose comes from `pose` and then
// from `trajectory` (keyframes, interpolated) or, in the ROS node, from tf / PoseStamped.
// The tool's shape: scene shape keys, or `urdf: {file, link}` (file relative to the scene file;
// replaced by the robot_description text when the caller gives one).
std::unique_ptr<Shape> read_tool_shape(const ParamReader& p, int d, const LoadOptions& options,
                                       GeometryCache& geometry) {
  if (!p.has("urdf")) {
    bool tube = false;
    return read_shape(p, d, tube, geometry);
  }
  const ParamReader u = p.child("urdf");
  u.expect_keys({"file", "link"});
  const std::string link = u.text("link");
  if (!options.robot_description.empty()) {
    return urdf_link_shape(options.robot_description, link, options.robot_description_source);
  }
  const std::string file = relative_to_scene(p, u.text("file"));
  std::ifstream in(file);
  if (!in) u.fail("file", "cannot open URDF file " + file);
  std::stringstream text;
  text << in.rdbuf();
  try {
    return urdf_link_shape(text.str(), link, file);
  } catch (const SceneError& e) {
    u.fail("file", e.what());
  }
}

// A tool's keys are checked, and its shape read, before the memory estimate (tool_shape).
std::unique_ptr<Shape> tool_shape(const ParamReader& p, int d, const LoadOptions& options,
                                  GeometryCache& geometry) {
  p.expect_keys({"name",   "frame",  "material",   "shape",     "min",    "max",
                 "center", "radius", "base",       "axis",      "length", "open_ends",
                 "layers", "pose",   "trajectory", "max_speed", "urdf",   "file",
                 "label",  "scale",  "voxel_size", "offset",    "clip",   "position"});
  return read_tool_shape(p, d, options, geometry);
}

void read_tool(const ParamReader& p, World& w, const Shape& shape) {
  const int d = w.dimension();
  ToolSet::Tool tool;
  tool.name = p.text("name");
  if (w.tools.find(tool.name) >= 0) p.fail("name", "tool '" + tool.name + "' is defined twice");
  tool.frame = p.text("frame", tool.name);
  const std::string mat = p.text("material");
  tool.material = w.material_index(mat);
  if (tool.material < 0) p.fail("material", "unknown material '" + mat + "'");
  if (w.materials[tool.material].behaviour != Behaviour::KinematicTool) {
    p.fail("material", "a tool's material must have behaviour kinematic_tool");
  }
  tool.max_speed = p.positive("max_speed", tool.max_speed);
  if (p.has("pose")) tool.pose = read_pose(p.child("pose"), d);
  const int layers = p.integer("layers", 2);
  if (layers < 1) p.fail("layers", "must be >= 1");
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
    const double t = kp.number("t");
    if (t <= last) kp.fail("t", "keyframe times must increase");
    last = t;
    const std::string why = w.tools.add_pose(index, t, read_pose(kp, d));
    if (!why.empty()) kp.fail("t", why);
  }
}

// Without a domain block: the particles' bounding box grown by three times its size on every side
// (room for splashes and jets that come back) and, against gravity, by the highest jet the speed
// bound allows (v^2 / 2g, at most ten times the size). A fluid particle beyond it has left the
// scene for good (fallen out of an open tank) and is removed with an event (see Stepper).
Domain automatic_domain(const World& w, const Pipeline& pipeline,
                        const StabilitySettings& stability) {
  const int d = w.dimension();
  Vec3 lo = w.particles.position.front(), hi = lo;
  for (const auto& x : w.particles.position) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const Vec3 size = hi - lo;
  Domain domain = w.domain;
  domain.min = lo - 3.0 * size;
  domain.max = hi + 3.0 * size;
  for (const auto& e : pipeline) {
    const Vec3 acceleration = e->uniform_acceleration();
    for (int a = 0; a < d; ++a) {
      const double g = acceleration[a];
      if (g == 0.0) continue;
      const double rise =
          std::min(stability.max_speed * stability.max_speed / (2.0 * std::abs(g)), 10.0 * size[a]);
      if (g < 0.0) domain.max[a] = std::max(domain.max[a], hi[a] + rise);
      if (g > 0.0) domain.min[a] = std::min(domain.min[a], lo[a] - rise);
    }
  }
  if (d == 2) domain.min.z() = domain.max.z() = 0.0;
  return domain;
}

Scene build_scene(YAML::Node root, const std::string& file, const EffectRegistry& registry,
                  const LoadOptions& options) {
  auto overridden = std::make_shared<std::set<std::string>>();
  for (const auto& o : options.overrides) overridden->insert(apply_override(root, file, o));
  const ParamReader r(root, file, "", overridden);
  r.expect_keys({"name", "dimension", "spacing", "duration", "domain", "kernel", "time_step",
                 "pressure", "collision", "shifting", "neighbors", "stability", "materials",
                 "bodies", "effects", "probes", "output", "limits", "tools"});
  Scene scene;
  scene.file = file;
  scene.name = r.text("name", file);
  scene.world = std::make_unique<World>();
  World& w = *scene.world;
  const int d = r.integer("dimension", 0);
  if (d != 2 && d != 3) r.fail("dimension", "must be 2 or 3");
  w.domain.dimension = d;
  w.spacing = r.positive("spacing");
  scene.duration = r.positive("duration", 1.0);
  w.radii = read_kernel(r);
  update_reference_density(w);
  w.materials = read_materials(r, d);

  StepperSettings settings;
  settings.time_step = read_time_step(r);
  settings.pressure = read_pressure(r);
  settings.collision = read_collision(r);
  settings.shifting = read_shifting(r);
  settings.neighbors = read_neighbors(r);
  settings.stability = read_stability(r);
  scene.output = read_output(r, w.materials);

  // Bodies: estimate memory up front, then fill the lattice.
  std::vector<BodySpec> bodies;
  const auto body_readers = r.sequence("bodies");
  if (body_readers.empty()) r.fail("bodies", "at least one body is needed");
  const auto tool_readers = r.sequence("tools");
  double limit = 0.8 * available_memory_bytes();
  if (r.has("limits")) {
    const ParamReader lp = r.child("limits");
    lp.expect_keys({"max_memory_gb"});
    limit = lp.positive("max_memory_gb", limit / (1ULL << 30)) * (1ULL << 30);
  }
  double estimate = 0.0;    // lattice points the bodies and tools may take
  double level_sets = 0.0;  // bytes of the geometry files' level sets
  const auto check_memory = [&](double particles) {
    const double need = estimated_bytes(static_cast<std::size_t>(std::min(particles, 1e15)), d,
                                        w.radii.largest() + settings.neighbors.skin) +
                        level_sets;
    if (need > limit) {
      std::ostringstream msg;
      msg.precision(3);
      msg << "scene too large: about " << particles << " particles need an estimated "
          << need / (1ULL << 30) << " GiB, more than the " << limit / (1ULL << 30)
          << " GiB allowed (available memory or limits.max_memory_gb)";
      r.fail("spacing", msg.str());
    }
  };
  // Geometry files (shape: image / mesh): the band each is needed over, from every user first;
  // each conversion is checked against the memory limit before it is done.
  GeometryCache geometry(w.spacing);
  geometry.set_budget([&](double lattice_points, double bytes) {
    level_sets += bytes;
    check_memory(estimate + lattice_points);
  });
  for (const auto& br : body_readers) {
    if (br.flag("active", true)) geometry.note(br);
  }
  for (const auto& tp : tool_readers) {
    if (!tp.has("urdf")) geometry.note(tp);
  }
  for (const auto& br : body_readers) {
    // active: false drops a body (a scene variant, e.g. --set bodies[1].active=false).
    if (!br.flag("active", true)) continue;
    bodies.push_back(read_body(br, w, geometry));
    estimate += box_volume(bodies.back().lo, bodies.back().hi, d) / std::pow(w.spacing, d);
  }
  std::vector<std::unique_ptr<Shape>> tool_shapes;
  for (const auto& tp : tool_readers) {  // tools fill their shape's lattice too
    tool_shapes.push_back(tool_shape(tp, d, options, geometry));
    Vec3 lo, hi;
    tool_shapes.back()->bounds(lo, hi);
    estimate += box_volume(lo, hi, d) / std::pow(w.spacing, d);
  }
  check_memory(estimate);
  std::unordered_set<LatticeKey, LatticeHash> taken;
  w.particles.add_scalar_field(kWallDistance, 0.0);
  for (std::size_t k = 0; k < bodies.size(); ++k) fill_body(bodies[k], w, taken);
  for (std::size_t k = 0; k < tool_readers.size(); ++k) {
    read_tool(tool_readers[k], w, *tool_shapes[k]);
  }
  w.particles.add_vector_field(kInitialPosition) = w.particles.position;
  if (w.count(ParticleKind::Fluid) + w.count(ParticleKind::Solid) == 0) {
    r.fail("bodies", "the scene has no fluid or elastic solid particles");
  }

  // Domain: given (needed for periodic axes) or the particles' bounding box.
  if (r.has("domain")) {
    const ParamReader dp = r.child("domain");
    dp.expect_keys({"min", "max", "periodic"});
    w.domain.min = dp.vector("min", d);
    w.domain.max = dp.vector("max", d);
    if (dp.has("periodic")) {
      for (const std::string& s : dp.names("periodic")) {
        if (s.size() != 1 || s[0] < 'x' || s[0] >= 'x' + d)
          dp.fail("periodic", "unknown axis " + s);
        w.domain.periodic[s[0] - 'x'] = true;
      }
    }
  }

  // Effects: only those listed are constructed, in the registry's order.
  std::vector<std::pair<int, std::unique_ptr<Effect>>> ranked;
  // An effect with `active: false` is not built (a scene variant without it, e.g. by --set).
  for (const auto& listed : r.sequence("effects")) {
    if (!listed.flag("active", true)) continue;
    const ParamReader ep = listed.also_allowing("active");
    const std::string type = ep.text("type");
    if (!registry.contains(type)) {
      std::string known;
      for (const auto& n : registry.names()) known += (known.empty() ? "" : ", ") + n;
      ep.fail("type", "unknown effect '" + type + "' (known: " + known + ")");
    }
    for (const auto& [rank, e] : ranked) {
      if (e->name() == type) ep.fail("type", "effect '" + type + "' is listed twice");
    }
    ranked.emplace_back(registry.rank(type), registry.create(type, ep, w));
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  Pipeline pipeline;
  for (auto& [rank, e] : ranked) pipeline.push_back(std::move(e));
  if (w.count(ParticleKind::Solid) > 0 &&
      std::none_of(pipeline.begin(), pipeline.end(),
                   [](const auto& e) { return e->name() == "elasticity"; })) {
    r.fail("effects", "the scene has elastic_solid bodies: list the elasticity effect");
  }
  if (!r.has("domain")) w.domain = automatic_domain(w, pipeline, settings.stability);

  for (const auto& pp : r.sequence("probes")) scene.probes.push_back(make_probe(pp, w, pipeline));

  try {
    scene.stepper = std::make_unique<Stepper>(w, std::move(pipeline), settings);
  } catch (const std::invalid_argument& e) {
    r.fail("pressure", e.what());
  }
  return scene;
}

YAML::Node parse(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(file + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
}

// The loader checks every value it reads; should a yaml-cpp conversion still fail somewhere, its
// exception becomes a SceneError with the file and line: nothing else leaves the loader.
Scene build_scene_checked(const YAML::Node& root, const std::string& file,
                          const EffectRegistry& registry, const LoadOptions& options) {
  try {
    return build_scene(root, file, registry, options);
  } catch (const YAML::Exception& e) {
    throw SceneError(file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

}  // namespace

double estimated_bytes(std::size_t particles, int dimension, double largest_radius) {
  // Neighbours within the search radius (an index each, plus scratch), about one PPE entry
  // (value + index) per neighbour, and the per-particle arrays twice (state + rollback copy).
  // Calibrated on mps_bench's measured peaks (2D ~1.5-2.0 kB, 3D ~3.0-3.5 kB per particle), kept
  // on the high side so the refusal errs towards safety.
  const double kPi = 3.14159265358979;
  const double neigh = dimension == 2 ? kPi * largest_radius * largest_radius
                                      : 4.0 / 3.0 * kPi * std::pow(largest_radius, 3);
  return static_cast<double>(particles) * (neigh * 24.0 + 1000.0);
}

Scene load_scene(const std::string& path, const EffectRegistry& registry,
                 const LoadOptions& options) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot open scene file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return build_scene_checked(parse(buffer.str(), path), path, registry, options);
}

Scene load_scene(const std::string& path, const EffectRegistry& registry,
                 const std::vector<std::string>& overrides) {
  return load_scene(path, registry, LoadOptions{overrides, "", ""});
}

Scene load_scene_text(const std::string& yaml, const std::string& name,
                      const EffectRegistry& registry, const std::vector<std::string>& overrides) {
  return build_scene_checked(parse(yaml, name), name, registry, LoadOptions{overrides, "", ""});
}

}  // namespace mps
