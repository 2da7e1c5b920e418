#include "geometry_cache.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace mps {

std::string relative_to_scene(const ParamReader& p, const std::string& file) {
  if (file.empty() || file[0] == '/') return file;
  return (std::filesystem::path(p.file()).parent_path() / file).string();
}

std::string geometry_file(const ParamReader& p, const std::string& file) {
  if (file.empty()) return file;
  return std::filesystem::path(relative_to_scene(p, file)).lexically_normal().string();
}

GeometrySource geometry_source(const ParamReader& p, const ShapeKeys& k) {
  GeometrySource s;
  s.kind = k.shape == ShapeKind::Image ? "image" : "mesh";
  s.file = geometry_file(p, k.file);
  if (s.file.empty()) p.fail("file", "must name a file");
  if (k.shape == ShapeKind::Image) {
    if (p.has("label")) {
      s.image.label = k.label;
      if (*s.image.label == 0)
        p.fail("label", "label 0 is the background (give the shape's label)");
    }
    s.image.scale = k.scale;
    s.image.voxel_size = k.voxel_size;
  } else {
    s.mesh_scale = k.scale > 0.0 ? k.scale : 1.0;
  }
  return s;
}

GeometryBand geometry_band(double offset, int layers, int dummy, double thickness, double l0) {
  const double outside = (layers + dummy + 1) * l0;
  const double inside = std::max(std::abs(thickness), layers * l0) + l0;
  return {std::max(0.0, offset + outside), std::max(0.0, inside - offset)};
}

}  // namespace mps
