#include "mps_sim/scene/level_set_shape.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/MeshToVolume.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>
#include <unordered_map>

namespace mps {

class LevelSet {
 public:
  openvdb::FloatGrid::Ptr grid;
  Vec3 lo, hi;  // the surface's bounds
  double exterior = 0.0, interior = 0.0;
  Vec3 reach_lo, reach_hi;  // beyond this box every value is the exterior background
};

namespace {

std::atomic<std::size_t> g_conversions{0};

// Level sets wider than this many voxels are refused (about 1 GB with OpenVDB's leaf overhead).
constexpr double kMaxBandVoxels = 1.0e8;
// Voxels added to each side of the asked-for band, so that trilinear sampling (which reaches one
// voxel away) still sees exact distances at the band's edge.
constexpr float kBandMargin = 2.0f;

}  // namespace

bool ClipBox::contains(const Vec3& x) const {
  return (x.array() >= min.array()).all() && (x.array() <= max.array()).all();
}

double level_set_voxels(const SurfaceMesh& mesh, double voxel, double exterior, double interior) {
  const double ex = std::max(exterior, 0.0) / voxel + kBandMargin;
  const double in = std::max(interior, 0.0) / voxel + kBandMargin;
  return mesh.area() * (ex + in) / (voxel * voxel);
}

void check_level_set(const SurfaceMesh& mesh, double voxel, double exterior, double interior,
                     const std::string& source) {
  if (mesh.empty()) throw GeometryError(source + ": the surface has no faces");
  if (!(voxel > 0.0) || !std::isfinite(voxel)) {
    throw GeometryError(source + ": level-set voxel must be > 0");
  }
  const double band_voxels = level_set_voxels(mesh, voxel, exterior, interior);
  if (!(band_voxels < kMaxBandVoxels)) {
    Vec3 lo, hi;
    mesh.bounds(lo, hi);
    std::ostringstream msg;
    msg.precision(3);
    msg << source << ": the surface (" << (hi - lo).x() << " x " << (hi - lo).y() << " x "
        << (hi - lo).z() << " m, " << mesh.area() << " m^2) needs about " << band_voxels
        << " level-set voxels of " << voxel << " m, more than " << kMaxBandVoxels
        << " (check scale, offset and thickness)";
    throw GeometryError(msg.str());
  }
}

std::shared_ptr<const LevelSet> make_level_set(const SurfaceMesh& mesh, double voxel,
                                               double exterior, double interior,
                                               const std::string& source) {
  static std::once_flag init;
  std::call_once(init, [] { openvdb::initialize(); });
  check_level_set(mesh, voxel, exterior, interior, source);
  const float ex = static_cast<float>(std::max(exterior, 0.0) / voxel) + kBandMargin;
  const float in = static_cast<float>(std::max(interior, 0.0) / voxel) + kBandMargin;
  const openvdb::math::Transform::Ptr xform =
      openvdb::math::Transform::createLinearTransform(voxel);
  std::vector<openvdb::Vec3s> points;
  points.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<openvdb::Vec3I> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  std::vector<openvdb::Vec4I> quads;
  quads.reserve(mesh.quads.size());
  for (const auto& q : mesh.quads) quads.emplace_back(q[0], q[1], q[2], q[3]);
  auto ls = std::make_shared<LevelSet>();
  // Exact (closest-triangle) distances in the band, the sign by flood fill from outside (so it
  // does not depend on the faces' winding); the interior beyond the band is -interior.
  ls->grid = openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(
      *xform, points, triangles, quads, ex, in);
  mesh.bounds(ls->lo, ls->hi);
  ls->exterior = exterior;
  ls->interior = interior;
  const double reach = (ex + 1.0) * voxel;
  ls->reach_lo = ls->lo - Vec3::Constant(reach);
  ls->reach_hi = ls->hi + Vec3::Constant(reach);
  ++g_conversions;
  return ls;
}

double level_set_exterior(const LevelSet& level_set) {
  return level_set.exterior;
}

double level_set_interior(const LevelSet& level_set) {
  return level_set.interior;
}

std::size_t level_set_conversions() {
  return g_conversions.load();
}

LevelSetShape::LevelSetShape(std::shared_ptr<const LevelSet> level_set, const Vec3& position,
                             double offset, std::optional<ClipBox> clip)
    : level_set_(std::move(level_set)),
      position_(position),
      offset_(offset),
      clip_(std::move(clip)) {}

double LevelSetShape::signed_distance(const Vec3& x) const {
  // The tree-based sampler (no accessor cache) is safe to use from several threads at once.
  const openvdb::FloatGrid& grid = *level_set_->grid;
  const Vec3 local = x - position_;
  // Far from the surface (or at coordinates too large for the grid's integer index): outside.
  if (!((local.array() >= level_set_->reach_lo.array()).all() &&
        (local.array() <= level_set_->reach_hi.array()).all())) {
    return grid.background() - offset_;
  }
  const openvdb::tools::GridSampler<openvdb::FloatTree, openvdb::tools::BoxSampler> sampler(
      grid.constTree(), grid.transform());
  return sampler.wsSample(openvdb::Vec3d(local.x(), local.y(), local.z())) - offset_;
}

void LevelSetShape::bounds(Vec3& lo, Vec3& hi) const {
  const double grow = std::max(offset_, 0.0);
  lo = level_set_->lo + position_ - Vec3::Constant(grow);
  hi = level_set_->hi + position_ + Vec3::Constant(grow);
  if (clip_) {
    lo = lo.cwiseMax(clip_->min);
    hi = hi.cwiseMin(clip_->max);
  }
}

bool LevelSetShape::admits(const Vec3& x) const {
  return !clip_ || clip_->contains(x);
}

}  // namespace mps
