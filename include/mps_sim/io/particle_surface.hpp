#pragma once
// A display surface of a set of particles (the blood; optionally the vessel wall): a closed
// triangle mesh built with OpenVDB's iso-surface tools, for RViz (visualization_msgs/Marker) and
// ParaView (VTK PolyData). Plain data here; OpenVDB stays inside particle_surface.cpp, so other
// translation units do not pay its compile time.
//
// The pipeline (ParticleSurface::build):
//   1. openvdb::tools::ParticlesToLevelSet: the union of balls of radius `radius` l0 around the
//      particles, as a narrow-band level set with voxels of `voxel_size` l0;
//   2. openvdb::tools::sdfToSdf (fast sweeping): a true signed distance inside too (raw, the union
//      of balls is only 0.13 l0 deep at the middle of a lattice cube, and moving the iso-value
//      inwards would open bubbles there);
//   3. openvdb::tools::LevelSetFilter: `smoothing` steps of mean-curvature flow;
//   4. openvdb::tools::volumeToMesh at the iso-value -`offset` l0 (the surface moved inwards by
//      offset l0), quads split into triangles wound counter-clockwise seen from outside.
// Why these defaults (measured on lattice balls and boxes, test/unit/particle_surface_test.cpp):
//   * radius 1.0: the balls of lattice neighbours must overlap everywhere, also across the
//     diagonal of a lattice cube (half of it is sqrt(3)/2 = 0.87 l0), or a lattice-filled body
//     gets pinholes; 1.0 is the smallest round value above that.
//   * voxel_size 0.5: two voxels per particle spacing resolve the lattice; OpenVDB skips spheres
//     under 1.5 voxels in radius, so radius / voxel_size must be >= 1.5.
//   * smoothing 2: the union of balls is bumpy at the lattice's wavelength (l0). Mean-curvature
//     flow moves the surface with its curvature, so these bumps (curvature ~1/l0) go in a couple
//     of steps while a body of size R (curvature ~1/R) hardly moves; a Gaussian filter instead
//     smooths everything with one width and thins threads and sheets alike. On a lattice ball
//     of R = 10 l0 the mean angle between neighbouring triangles is 9.1 deg raw, 5.6 deg after
//     two steps, 3.9 deg after four; each step costs about a tenth of a build.
//   * offset 0.43: over a flat lattice face the union of radius-l0 balls reaches 0.71 l0 (over the
//     middle of four particles) to 1.0 l0 (over one) beyond the particle centres; smoothed, it
//     sits 0.93 l0 beyond them. The fluid a particle stands for ends l0/2 beyond its centre (each
//     particle is a cube of l0^3), so 0.43 puts a lattice box's faces at 0.50 l0 (measured
//     0.496) and the mesh of a lattice ball of R = 6..14 l0 encloses the particles' volume,
//     N l0^3, within 1.5 % (the staircase of the ball's outer layer adds up to 0.08 l0).
//   * adaptivity 0: one quad per voxel edge crossing, a watertight mesh; up to 1, volumeToMesh
//     merges flat regions into fewer, larger polygons.
// 2D scenes (particles at z = 0) give a closed slab about l0 thick: the 2D region extruded over
// the depth l0 each 2D particle stands for; its rounded rims leave it a little under N l0^3
// (0.89 of it for a disc of radius 10 l0, 0.94 at 20 l0).
#include <array>
#include <string>
#include <vector>

#include "mps_sim/core/types.hpp"
#include "mps_sim/mps/surface_mesh.hpp"

namespace mps {

struct World;

struct SurfaceSettings {
  // Write the surfaces with every frame (mps_run's files). The ROS node builds them whenever a
  // subscriber listens, whatever this says.
  bool enabled = false;
  // Materials to mesh, one surface each. The scene loader fills it: the listed names, or by
  // default every fluid material (every elastic solid if the scene has no fluid).
  std::vector<std::string> materials;
  double voxel_size = 0.5;  // level-set voxel edge, in l0
  double radius = 1.0;      // radius of each particle's ball, in l0
  int smoothing = 2;        // mean-curvature flow steps
  double offset = 0.43;     // the surface is moved this far inwards after smoothing, in l0
  double adaptivity = 0.0;  // volumeToMesh adaptivity, in [0, 1]
};

// Wall-clock cost of the surfaces built so far.
struct SurfaceStats {
  int builds = 0;             // surfaces built (one per material and call)
  double seconds = 0.0;       // total wall time in build()
  double last_seconds = 0.0;  // the latest build
  std::size_t triangles = 0;  // of the latest build
};

class ParticleSurface {
 public:
  // spacing: l0 (m). Throws std::invalid_argument if the settings cannot give a surface (the
  // scene loader checks them first and names the key).
  ParticleSurface(const SurfaceSettings& settings, double spacing);

  // The surface around these positions (any number; none gives an empty mesh).
  SurfaceMesh build(const std::vector<Vec3>& positions);
  // The surface of the particles of material `material` (an index into world.materials).
  SurfaceMesh build(const World& world, Index material);

  const SurfaceSettings& settings() const { return settings_; }
  const SurfaceStats& stats() const { return stats_; }

  // Why settings cannot give a surface ("" if they can), as "key: what".
  static std::string check(const SurfaceSettings& settings);

 private:
  SurfaceSettings settings_;
  double spacing_;
  SurfaceStats stats_;
};

}  // namespace mps
