#pragma once
// A closed surface of triangles and quads over shared vertices, in world coordinates (metres):
// what patient geometry is read into (scene/image_geometry, scene/mesh_geometry) and what the
// display surface of the particles is (io/particle_surface). OpenVDB's meshers give both kinds of
// faces.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mps_sim/core/types.hpp"

namespace mps {

struct SurfaceMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<std::array<std::uint32_t, 4>> quads;

  bool empty() const { return triangles.empty() && quads.empty(); }
  void bounds(Vec3& lo, Vec3& hi) const;
  double area() const;
  // The number of edges not shared by exactly two faces (0 for a closed surface).
  std::size_t open_edges() const;
  // Volume enclosed by the (closed) surface, by the divergence theorem: the sum over the faces of
  // a . (b x c) / 6. Positive for outward winding (counter-clockwise seen from outside).
  double enclosed_volume() const;
};

}  // namespace mps
