#pragma once
// The key tables of the scene file's own mappings: the top level, materials, bodies and their
// shapes, tools (pose, trajectory keyframes, urdf), clip boxes, domain, limits and output. The
// settings blocks are in settings_readers.hpp, the effects' in effect_readers.hpp, the probes'
// in probe_registry.hpp.
#include <optional>
#include <string>

#include "mps_sim/core/material.hpp"
#include "mps_sim/io/particle_surface.hpp"
#include "mps_sim/scene/key_table.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {

struct SceneKeys {
  std::string name;  // default: the file name
  int dimension = 0;
  double spacing = 0.0;
  double duration = 1.0;
};

enum class ShapeKind { Box, Disc, Sphere, Cylinder, Tube, Image, Mesh };

// The shape keys shared by bodies and tools.
struct ShapeKeys {
  std::optional<ShapeKind> shape;
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();  // box
  Vec3 center = Vec3::Zero();                   // disc, sphere
  double radius = 0.0;                          // disc, sphere, cylinder, tube
  Vec3 base = Vec3::Zero(), axis = Vec3::Zero();
  double length = 0.0;
  bool open_ends = false;
  std::string file;         // image, mesh
  int label = 0;            // image: 0: every non-zero voxel
  double scale = 0.0;       // 0: image: the file's units; mesh: 1
  double voxel_size = 0.0;  // image: 0: the file's
  double offset = 0.0;
  Vec3 position = Vec3::Zero();
};
bool is_geometry_shape(ShapeKind kind);  // image or mesh

enum class Fill { Filled, Hollow, Block };

struct BodyKeys {
  std::string name;
  ShapeKeys shape;
  std::optional<Fill> fill;  // default: hollow for a tube, else filled
  double thickness = 0.0;
  int layers = 2;
  int dummy_layers = 2;
  Vec3 velocity = Vec3::Zero();
  bool active = true;
  double jitter = 0.0;
  int jitter_seed = 0;
};

struct ToolKeys {
  std::string name;
  std::string frame;  // default: the name
  ShapeKeys shape;
  int layers = 2;
  double max_speed = 5.0;
};

struct PoseKeys {
  double t = 0.0;
  Vec3 position = Vec3::Zero();
  double angle = 0.0;
};

struct UrdfKeys {
  std::string file;
  std::string link;
};

struct BoxKeys {
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();
};

struct LimitsKeys {
  double max_memory_gb = 0.0;  // 0: 80 % of the available memory
};

struct EffectItemKeys {
  std::string type;
  bool active = true;
};

const KeyTable<SceneKeys>& scene_keys();
const KeyTable<Material>& material_keys();
const KeyTable<ShapeKeys>& shape_keys();
const KeyTable<BodyKeys>& body_keys();
const KeyTable<ToolKeys>& tool_keys();
const KeyTable<PoseKeys>& pose_keys();
const KeyTable<UrdfKeys>& urdf_keys();
const KeyTable<BoxKeys>& clip_keys();
const KeyTable<BoxKeys>& domain_keys();
const KeyTable<LimitsKeys>& limits_keys();
const KeyTable<OutputSettings>& output_keys();
const KeyTable<SurfaceSettings>& surface_keys();
const KeyTable<EffectItemKeys>& effect_item_keys();

}  // namespace mps
