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
#include "mps_sim/scene/probe_registry.hpp"
#include "mps_sim/scene/scene.hpp"
#include "mps_sim/scene/scene_keys.hpp"
#include "mps_sim/scene/settings_readers.hpp"
#include "mps_sim/scene/shapes.hpp"
#include "mps_sim/scene/urdf_tool.hpp"

namespace mps {

namespace {

// ---- --set overrides --------------------------------------------------------------------------

// Applies "a.b[2].c=value" and returns the key in the dotted form errors use ("a.b[2].c"). A null
// value (~ or null) removes the key.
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
  } else if (value.IsNull()) {
    parent.remove(parts.back());  // key=~ (or null): the key is left out, as if not written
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

// ---- materials and output --------------------------------------------------------------------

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
    s.enabled = true;
    surface_keys().read(p, s);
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
  output_keys().read(p, o);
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
    material_keys().read(mats.child(m.name), m, ReadContext{dim});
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

GeometrySource geometry_source(const ParamReader& p, const ShapeKeys& k) {
  GeometrySource s;
  s.kind = k.shape == ShapeKind::Image ? "image" : "mesh";
  s.file = geometry_file(p, k.file);
  if (s.file.empty()) p.fail("file", "must name a file");
  if (k.shape == ShapeKind::Image) {
    if (p.has("label")) {
      s.image.label = k.label;
      if (*s.image.label == 0)
        p.fail("label", "label 0 is the background (give the shape's label)");
    }
    s.image.scale = k.scale;
    s.image.voxel_size = k.voxel_size;
  } else {
    s.mesh_scale = k.scale > 0.0 ? k.scale : 1.0;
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
// offset: the shape's; layers, dummy_layers, thickness: the body's (a tool: its layers, 2, 0).
GeometryBand geometry_band(double offset, int layers, int dummy, double thickness, double l0) {
  const double outside = (layers + dummy + 1) * l0;
  const double inside = std::max(std::abs(thickness), layers * l0) + l0;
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

  // A body or tool (p, its keys k) of a geometry shape, needed over `need`.
  void note(const ParamReader& p, const ShapeKeys& k, const GeometryBand& need) {
    if (!k.shape || !is_geometry_shape(*k.shape) || !p.has("file")) return;
    widen(bands_[geometry_source(p, k).key()], need);
  }

  std::unique_ptr<Shape> shape(const ParamReader& p, const ShapeKeys& k, const GeometryBand& need) {
    const GeometrySource src = geometry_source(p, k);
    const Vec3 position = k.position;
    const double offset = k.offset;
    std::optional<ClipBox> clip;
    if (p.has("clip")) {
      const ParamReader c = p.child("clip");
      BoxKeys box;
      clip_keys().read(c, box, ReadContext{3});
      clip = ClipBox{box.min, box.max};
      for (int a = 0; a < 3; ++a) {
        if (!(clip->max[a] > clip->min[a])) c.fail("max", "must be larger than min on every axis");
      }
    }
    const std::string key = src.key();
    GeometryBand band = bands_[key];
    widen(band, need);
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

// The shape that a body's or tool's shape keys k describe (p: their mapping, for errors and
// files); tube is set for a tube. need: the band a geometry shape's level set must cover.
std::unique_ptr<Shape> make_shape(const ParamReader& p, const ShapeKeys& k, int d, bool& tube,
                                  GeometryCache& geometry, const GeometryBand& need) {
  if (!k.shape) p.fail("shape", "missing required key");
  const ShapeKind shape = *k.shape;
  if (is_geometry_shape(shape)) return geometry.shape(p, k, need);
  if (shape == ShapeKind::Box) {
    for (int a = 0; a < d; ++a) {
      if (!(k.max[a] > k.min[a])) p.fail("max", "must be larger than min on every axis");
    }
    return std::make_unique<BoxShape>(k.min, k.max, d, read_open_faces(p, d));
  }
  if (shape == ShapeKind::Sphere || shape == ShapeKind::Disc) {
    return std::make_unique<SphereShape>(k.center, k.radius, d);
  }
  if (d != 3) p.fail("shape", "a cylinder needs dimension 3 (use box or disc in 2D)");
  if (k.axis.norm() <= 0.0) p.fail("axis", "must be non-zero");
  tube = shape == ShapeKind::Tube;
  return std::make_unique<CylinderShape>(k.base, k.axis, k.radius, k.length, k.open_ends);
}

// The keys of a body or tool, read before any is built (geometry files are converted once, for
// every user). A geometry shape needs dimension 3, which its 3D position says.
template <class K>
K read_keys(const ParamReader& p, const KeyTable<K>& table, int d) {
  if (p.has("shape") && d != 3) {
    const std::string shape = p.text("shape");
    if (shape == "image" || shape == "mesh") {
      p.fail("shape", "shape: " + shape + " needs dimension 3");
    }
  }
  K k;
  table.read(p, k, ReadContext{d});
  return k;
}

GeometryBand body_band(const BodyKeys& k, double l0) {
  return geometry_band(k.shape.offset, k.layers, k.dummy_layers, k.thickness, l0);
}

GeometryBand tool_band(const ToolKeys& k, double l0) {
  return geometry_band(k.shape.offset, k.layers, 2, 0.0, l0);
}

BodySpec read_body(const ParamReader& p, const BodyKeys& k, const World& w,
                   GeometryCache& geometry) {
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
  b.shape = make_shape(p, k.shape, d, tube, geometry, body_band(k, w.spacing));
  const Fill fill = k.fill.value_or(tube ? Fill::Hollow : Fill::Filled);
  if (fill == Fill::Block) {
    // A wall body normally lines the outside of its shape; a block fills the shape itself
    // (a clamp, a support): wall particles within `layers` of its surface, dummy deeper.
    if (!b.wall) p.fail("fill", "fill: block is for fixed_wall bodies");
    b.block = true;
  }
  b.hollow = fill == Fill::Hollow;
  if (b.hollow && !b.wall) {
    if (!p.has("thickness")) p.fail("thickness", "missing required key");
    b.thickness = k.thickness;
  }
  b.wall_layers = k.layers;
  b.dummy_layers = k.dummy_layers;
  b.velocity = k.velocity;
  b.jitter = k.jitter;
  if (b.jitter > 0.0 && b.wall) p.fail("jitter", "is for fluid and elastic bodies, not walls");
  b.jitter_seed = static_cast<std::uint64_t>(k.jitter_seed);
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
  SceneKeys top;
  top.name = file;
  scene_keys().read(r, top);
  Scene scene;
  scene.file = file;
  scene.name = top.name;
  scene.world = std::make_unique<World>();
  World& w = *scene.world;
  const int d = top.dimension;
  w.domain.dimension = d;
  w.spacing = top.spacing;
  scene.duration = top.duration;
  w.radii = read_kernel(r);
  update_reference_density(w);
  w.materials = read_materials(r, d);

  const StepperSettings settings = read_stepper_settings(r);
  scene.output = read_output(r, w.materials);

  // Bodies: estimate memory up front, then fill the lattice.
  std::vector<BodySpec> bodies;
  const auto body_readers = r.sequence("bodies");
  if (body_readers.empty()) r.fail("bodies", "at least one body is needed");
  const auto tool_readers = r.sequence("tools");
  double limit = 0.8 * available_memory_bytes();
  if (r.has("limits")) {
    const ParamReader lp = r.child("limits");
    LimitsKeys limits;
    limits_keys().read(lp, limits);
    if (lp.has("max_memory_gb")) limit = limits.max_memory_gb * (1ULL << 30);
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
  std::vector<BodyKeys> body_keys_read;
  for (const auto& br : body_readers) {
    body_keys_read.push_back(read_keys(br, body_keys(), d));
    const BodyKeys& k = body_keys_read.back();
    if (k.active) geometry.note(br, k.shape, body_band(k, w.spacing));
  }
  std::vector<ToolKeys> tool_keys_read;
  for (const auto& tp : tool_readers) {
    tool_keys_read.push_back(read_keys(tp, tool_keys(), d));
    const ToolKeys& k = tool_keys_read.back();
    if (!tp.has("urdf")) geometry.note(tp, k.shape, tool_band(k, w.spacing));
  }
  for (std::size_t k = 0; k < body_readers.size(); ++k) {
    // active: false drops a body (a scene variant, e.g. --set bodies[1].active=false).
    if (!body_keys_read[k].active) continue;
    bodies.push_back(read_body(body_readers[k], body_keys_read[k], w, geometry));
    estimate += box_volume(bodies.back().lo, bodies.back().hi, d) / std::pow(w.spacing, d);
  }
  std::vector<std::unique_ptr<Shape>> tool_shapes;
  for (std::size_t k = 0; k < tool_readers.size(); ++k) {  // tools fill their shape's lattice too
    tool_shapes.push_back(tool_shape(tool_readers[k], tool_keys_read[k], d, options, geometry));
    Vec3 lo, hi;
    tool_shapes.back()->bounds(lo, hi);
    estimate += box_volume(lo, hi, d) / std::pow(w.spacing, d);
  }
  check_memory(estimate);
  std::unordered_set<LatticeKey, LatticeHash> taken;
  w.particles.add_scalar_field(kWallDistance, 0.0);
  for (std::size_t k = 0; k < bodies.size(); ++k) fill_body(bodies[k], w, taken);
  for (std::size_t k = 0; k < tool_readers.size(); ++k) {
    read_tool(tool_readers[k], tool_keys_read[k], w, *tool_shapes[k]);
  }
  w.particles.add_vector_field(kInitialPosition) = w.particles.position;
  if (w.count(ParticleKind::Fluid) + w.count(ParticleKind::Solid) == 0) {
    r.fail("bodies", "the scene has no fluid or elastic solid particles");
  }

  // Domain: given (needed for periodic axes) or the particles' bounding box.
  if (r.has("domain")) {
    const ParamReader dp = r.child("domain");
    BoxKeys box;
    domain_keys().read(dp, box, ReadContext{d});
    w.domain.min = box.min;
    w.domain.max = box.max;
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
    EffectItemKeys item;
    effect_item_keys().read_values(listed, item);
    if (!item.active) continue;
    const ParamReader ep = listed.also_allowing("active");
    const std::string& type = item.type;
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

  const ProbeRegistry probes = ProbeRegistry::builtin();
  for (const auto& pp : r.sequence("probes"))
    scene.probes.push_back(probes.create(pp, w, pipeline));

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
