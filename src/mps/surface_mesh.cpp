#include "mps_sim/mps/surface_mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <unordered_map>

namespace mps {

void SurfaceMesh::bounds(Vec3& lo, Vec3& hi) const {
  lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const Vec3& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
}

double SurfaceMesh::area() const {
  double a = 0.0;
  const auto tri = [&](std::uint32_t i, std::uint32_t j, std::uint32_t k) {
    a += 0.5 * (vertices[j] - vertices[i]).cross(vertices[k] - vertices[i]).norm();
  };
  for (const auto& t : triangles) tri(t[0], t[1], t[2]);
  for (const auto& q : quads) {
    tri(q[0], q[1], q[2]);
    tri(q[0], q[2], q[3]);
  }
  return a;
}

std::size_t SurfaceMesh::open_edges() const {
  std::unordered_map<std::uint64_t, int> uses;
  const auto edge = [&](std::uint32_t a, std::uint32_t b) {
    if (a == b) return;  // a degenerate face's collapsed edge
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
    ++uses[key];
  };
  for (const auto& t : triangles) {
    for (int e = 0; e < 3; ++e) edge(t[e], t[(e + 1) % 3]);
  }
  for (const auto& q : quads) {
    for (int e = 0; e < 4; ++e) edge(q[e], q[(e + 1) % 4]);
  }
  std::size_t open = 0;
  for (const auto& [key, n] : uses) {
    if (n != 2) ++open;
  }
  return open;
}

double SurfaceMesh::enclosed_volume() const {
  double v = 0.0;
  const auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    v += vertices[a].dot(vertices[b].cross(vertices[c]));
  };
  for (const auto& t : triangles) tri(t[0], t[1], t[2]);
  for (const auto& q : quads) {
    tri(q[0], q[1], q[2]);
    tri(q[0], q[2], q[3]);
  }
  return v / 6.0;
}

}  // namespace mps
