#include "mps_sim/io/particle_surface.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "mps_sim/core/world.hpp"

namespace mps {

namespace {

// The particle list ParticlesToLevelSet reads (positions only: every ball has the same radius).
class PositionList {
 public:
  using PosType = openvdb::Vec3R;
  explicit PositionList(const std::vector<Vec3>& x) : x_(x) {}
  std::size_t size() const { return x_.size(); }
  void getPos(std::size_t n, PosType& p) const { p = PosType(x_[n].x(), x_[n].y(), x_[n].z()); }

 private:
  const std::vector<Vec3>& x_;
};

// Narrow band, voxels. OpenVDB's usual 3 is for its WENO5 stencils; the first-order flow and the
// meshing need 1 beyond the iso-value, so 2 (which gives the same surface as 3 on the test shapes,
// 25 % faster) holds |offset| <= 1.5 voxels with half a voxel to spare.
constexpr double kHalfWidth = 2.0;

}  // namespace

std::string ParticleSurface::check(const SurfaceSettings& s) {
  if (!(s.voxel_size >= 0.1)) {
    return "voxel_size: must be >= 0.1 (in units of spacing; finer costs memory as 1/size^2)";
  }
  if (!(s.radius > 0.0) || s.radius / s.voxel_size < 1.5) {
    return "radius: must be >= 1.5 voxel sizes (OpenVDB skips smaller balls), got radius " +
           std::to_string(s.radius) + " and voxel_size " + std::to_string(s.voxel_size);
  }
  if (s.smoothing < 0 || s.smoothing > 20) return "smoothing: must be in [0, 20] steps";
  if (!(std::abs(s.offset) <= 1.5 * s.voxel_size)) {
    return "offset: must be within +-1.5 voxel sizes (the level set's narrow band), got " +
           std::to_string(s.offset) + " with voxel_size " + std::to_string(s.voxel_size);
  }
  if (!(s.adaptivity >= 0.0 && s.adaptivity <= 1.0)) return "adaptivity: must be in [0, 1]";
  return "";
}

ParticleSurface::ParticleSurface(const SurfaceSettings& settings, double spacing)
    : settings_(settings), spacing_(spacing) {
  const std::string bad = check(settings_);
  if (!bad.empty()) throw std::invalid_argument("surface " + bad);
  if (!(spacing_ > 0.0)) throw std::invalid_argument("surface: spacing must be > 0");
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

SurfaceMesh ParticleSurface::build(const World& world, Index material) {
  const auto& p = world.particles;
  std::vector<Vec3> x;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.material[i] == material) x.push_back(p.position[i]);
  }
  return build(x);
}

SurfaceMesh ParticleSurface::build(const std::vector<Vec3>& positions) {
  const auto t0 = std::chrono::steady_clock::now();
  SurfaceMesh mesh;
  std::vector<Vec3> finite;
  finite.reserve(positions.size());
  for (const auto& x : positions) {
    if (x.allFinite()) finite.push_back(x);
  }
  if (!finite.empty()) {
    const double dx = settings_.voxel_size * spacing_;
    auto grid = openvdb::createLevelSet<openvdb::FloatGrid>(dx, kHalfWidth);
    {
      openvdb::tools::ParticlesToLevelSet<openvdb::FloatGrid> raster(*grid);
      raster.rasterizeSpheres(PositionList(finite), settings_.radius * spacing_);
      raster.finalize(true);
    }
    if (settings_.smoothing > 0 || settings_.offset != 0.0) {
      // Inside the fluid the union of balls is not a distance to its surface (at the middle of a
      // lattice cube it is only 0.13 l0 deep), so moving the iso-value inwards would open
      // bubbles there: redistance first (fast sweeping), then smooth and move.
      grid = openvdb::tools::sdfToSdf(*grid, 0.0f, 1);
      openvdb::tools::LevelSetFilter<openvdb::FloatGrid> filter(*grid);
      // On a signed distance each flow step is small (dt = dx^2 / 3): first-order upwind with one
      // renormalisation pass per step keeps it one at half the cost of OpenVDB's default (WENO5,
      // three passes). Measured on the test ball and box, this gives the surface the default
      // gives without redistancing to 0.01 l0, and it stays right for any number of steps.
      filter.setSpatialScheme(openvdb::math::FIRST_BIAS);
      filter.setNormCount(1);
      for (int k = 0; k < settings_.smoothing; ++k) filter.meanCurvature();
    }
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(*grid, points, triangles, quads, -settings_.offset * spacing_,
                                 settings_.adaptivity);
    mesh.vertices.reserve(points.size());
    for (const auto& q : points) mesh.vertices.emplace_back(q.x(), q.y(), q.z());
    mesh.triangles.reserve(2 * quads.size() + triangles.size());
    // volumeToMesh winds its polygons clockwise seen from outside (normals into the level set's
    // negative inside): reversed here. Degenerate triangles (adaptive meshing) are dropped.
    const auto add = [&](unsigned a, unsigned b, unsigned c) {
      if (a == b || b == c || c == a) return;
      mesh.triangles.push_back({a, c, b});
    };
    for (const auto& q : quads) {
      add(q[0], q[1], q[2]);
      add(q[0], q[2], q[3]);
    }
    for (const auto& t : triangles) add(t[0], t[1], t[2]);
  }
  stats_.builds += 1;
  stats_.last_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats_.seconds += stats_.last_seconds;
  stats_.triangles = mesh.triangles.size();
  return mesh;
}

}  // namespace mps
