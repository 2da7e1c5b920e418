#pragma once
// Patient geometry from a segmented volume (NIfTI-1 or NIfTI-2, .nii or .nii.gz, via nifticlib):
// the voxels of one label become a closed surface in world coordinates, the iso-surface at 0.5 of
// the label mask (OpenVDB volumeToMesh, a marching-cubes-like mesher). make_level_set (in
// level_set_shape.hpp) then turns it into the level set that the scene's bodies sample.
#include <cstddef>
#include <optional>
#include <string>

#include "mps_sim/scene/level_set_shape.hpp"

namespace mps {

struct ImageGeometryOptions {
  // The label whose voxels are the shape (voxel values rounded to integers); none: any non-zero.
  std::optional<long long> label;
  // Metres per file unit; 0: from the file's spatial units (xyzt_units: m, mm or um).
  double scale = 0.0;
  // The voxel edge the caller expects (m); a file whose voxels differ by more than 1 % on any
  // axis is an error. 0: no check.
  double voxel_size = 0.0;
};

struct ImageGeometry {
  SurfaceMesh surface;             // world coordinates (m): the affine (sform, else qform) x units
  Vec3 voxel_size = Vec3::Zero();  // voxel edges along i, j, k (m)
  std::size_t voxels = 0;          // voxels with the label
};

// Throws GeometryError, whose message names the file, for a missing, truncated or unreadable
// file, a datatype that is not a number, no voxel with the label, or a bad voxel size (pixdim not
// positive and finite, a singular affine, unknown units without a scale, or not voxel_size).
ImageGeometry read_image_geometry(const std::string& path, const ImageGeometryOptions& options);

}  // namespace mps
