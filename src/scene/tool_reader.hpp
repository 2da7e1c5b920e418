#pragma once
// Tools: a tool's shape (its shape keys or a URDF link) and its particles, pose and trajectory.
#include <memory>

#include "geometry_cache.hpp"
#include "mps_sim/core/world.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/scene/scene.hpp"
#include "mps_sim/scene/scene_keys.hpp"
#include "mps_sim/scene/shapes.hpp"

namespace mps {

// The band of its geometry file's level set that a tool needs (its offset and layers).
GeometryBand tool_band(const ToolKeys& k, double l0);
// The tool's shape: scene shape keys, or `urdf: {file, link}` (file relative to the scene file;
// replaced by the robot_description text when the caller gives one).
std::unique_ptr<Shape> tool_shape(const ParamReader& p, const ToolKeys& k, int d,
                                  const LoadOptions& options, GeometryCache& geometry);
// Adds the tool's particles (removing the body particles where it starts), its pose and its
// trajectory.
void read_tool(const ParamReader& p, const ToolKeys& k, World& w, const Shape& shape);

}  // namespace mps
