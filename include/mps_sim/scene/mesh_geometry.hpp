#pragma once
// Patient geometry from a triangle mesh file (STL ascii or binary, OBJ, PLY; via assimp): a closed
// surface in world coordinates, which make_level_set (level_set_shape.hpp) turns into a level set.
#include <string>

#include "mps_sim/scene/level_set_shape.hpp"

namespace mps {

// The file's triangles with coincident vertices joined (across the file's meshes too), each vertex
// times `scale` (metres per file unit). Throws GeometryError, whose message names the file, for a
// missing or unreadable file, a format other than STL/OBJ/PLY, a file without triangles, and a
// surface that is not closed (an edge not shared by exactly two triangles; the count is given).
SurfaceMesh read_mesh_geometry(const std::string& path, double scale);

}  // namespace mps
