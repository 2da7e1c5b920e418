#pragma once
// Shapes from patient geometry (docs/bleeding.md, "Patient geometry"): a closed surface, from a
// triangle mesh file or the iso-surface of a segmented volume, becomes a narrow-band level set
// (OpenVDB), and a LevelSetShape samples its signed distance. OpenVDB stays in the .cpp files: this
// header holds plain data and an opaque LevelSet, so including it costs nothing extra.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "mps_sim/mps/surface_mesh.hpp"
#include "mps_sim/scene/shapes.hpp"

namespace mps {

// Bad geometry input. The message names the file; key() is the scene key to blame.
class GeometryError : public std::runtime_error {
 public:
  explicit GeometryError(const std::string& message, std::string key = "file")
      : std::runtime_error(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// A narrow-band signed distance field (an OpenVDB FloatGrid, negative inside; opaque here).
class LevelSet;

// The level set of the closed surface `mesh` on cubic voxels of edge `voxel` (m), with exact
// distances from `interior` metres inside the surface to `exterior` metres outside (a couple of
// voxels more for the trilinear sampling); beyond the band it is -interior inside and +exterior
// outside, so the sign is right everywhere. Throws GeometryError (naming `source`) when the band
// would need an unreasonable number of voxels (a wrong scale, most likely).
std::shared_ptr<const LevelSet> make_level_set(const SurfaceMesh& mesh, double voxel,
                                               double exterior, double interior,
                                               const std::string& source);
// About how many voxels make_level_set would make for these arguments (its band times the
// surface's area), so that a caller can refuse a conversion before doing it.
double level_set_voxels(const SurfaceMesh& mesh, double voxel, double exterior, double interior);
// Throws the GeometryError make_level_set would throw for these arguments (no faces, a bad voxel,
// a band of more than 10^8 voxels), without converting anything.
void check_level_set(const SurfaceMesh& mesh, double voxel, double exterior, double interior,
                     const std::string& source);
// Bytes per level-set voxel to budget (a float, and OpenVDB's partly filled leaves).
inline constexpr double kLevelSetBytesPerVoxel = 16.0;
// The exact band of a level set (m), as asked for.
double level_set_exterior(const LevelSet& level_set);
double level_set_interior(const LevelSet& level_set);
// How many level sets make_level_set has built in this process (the loader converts each geometry
// file once per scene load; tests check that).
std::size_t level_set_conversions();

// An axis-aligned box (m).
struct ClipBox {
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();
  bool contains(const Vec3& x) const;
};

// A Shape whose signed distance is the level set's, sampled trilinearly (OpenVDB BoxSampler) at
// x - position and shifted by -offset (offset > 0 grows the shape outwards: a wall shell around a
// lumen). With a clip box only the points inside it are admitted (open vessel ends).
class LevelSetShape : public Shape {
 public:
  LevelSetShape(std::shared_ptr<const LevelSet> level_set, const Vec3& position, double offset,
                std::optional<ClipBox> clip = std::nullopt);
  double signed_distance(const Vec3& x) const override;
  // The surface's bounds grown by the offset, moved by position and cut to the clip box.
  void bounds(Vec3& lo, Vec3& hi) const override;
  bool admits(const Vec3& x) const override;

 private:
  std::shared_ptr<const LevelSet> level_set_;
  Vec3 position_;
  double offset_;
  std::optional<ClipBox> clip_;
};

}  // namespace mps
