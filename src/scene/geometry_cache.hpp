#pragma once
// Patient geometry for shapes image (a NIfTI label volume) and mesh (STL/OBJ/PLY): what each
// file is converted with, the band of its level set a body or tool needs, and the cache that
// converts each file once per scene load.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "mps_sim/scene/image_geometry.hpp"
#include "mps_sim/scene/level_set_shape.hpp"
#include "mps_sim/scene/mesh_geometry.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/scene/scene_error.hpp"
#include "mps_sim/scene/scene_keys.hpp"

namespace mps {

// A file relative to the scene file's folder (as URDF tool files are).
std::string relative_to_scene(const ParamReader& p, const std::string& file);
// A geometry file relative to the scene file, "a/b/../c" written "a/c" (for messages and the
// cache, which then sees one file however it is named).
std::string geometry_file(const ParamReader& p, const std::string& file);

// What a geometry file is converted with: one conversion per distinct source in a scene load.
struct GeometrySource {
  std::string kind, file;
  ImageGeometryOptions image;  // label, scale (0: the file's units), voxel_size
  double mesh_scale = 1.0;
  std::string key() const {
    std::ostringstream k;
    k.precision(17);
    k << kind << '\n'
      << file << '\n'
      << (image.label ? std::to_string(*image.label) : std::string("any")) << '\n'
      << image.scale << '\n'
      << image.voxel_size << '\n'
      << mesh_scale;
    return k.str();
  }
};

GeometrySource geometry_source(const ParamReader& p, const ShapeKeys& k);

// The distances (m) from the file's surface, outside and inside, over which a body or tool needs
// the level set exact: its own surface lies at the offset, walls reach (layers + dummy_layers) l0
// outside it (a tool's displacement check l0 more), a hollow body its thickness inside, a block or
// a tool its layers inside. Beyond these only the sign matters.
struct GeometryBand {
  double exterior = 0.0, interior = 0.0;
};
// offset: the shape's; layers, dummy_layers, thickness: the body's (a tool: its layers, 2, 0).
GeometryBand geometry_band(double offset, int layers, int dummy, double thickness, double l0);

// Level sets by source for one scene load. Before any body is built, note() gathers the widest
// band each source is needed over (a vessel wall and its blood share one file), so each file is
// read and converted once.
class GeometryCache {
 public:
  explicit GeometryCache(double spacing) : spacing_(spacing) {}
  double spacing() const { return spacing_; }
  // The level-set voxel: half the spacing. Trilinear sampling of a distance field is exact on
  // planes; on a surface of curvature radius R it errs by about voxel^2 / (8 R).
  double voxel() const { return 0.5 * spacing_; }

  // Called before each conversion with the lattice points the body may take and the level set's
  // bytes (it throws when the scene would be too large).
  void set_budget(std::function<void(double lattice_points, double bytes)> budget) {
    budget_ = std::move(budget);
  }

  // A body or tool (p, its keys k) of a geometry shape, needed over `need`.
  void note(const ParamReader& p, const ShapeKeys& k, const GeometryBand& need) {
    if (!k.shape || !is_geometry_shape(*k.shape) || !p.has("file")) return;
    widen(bands_[geometry_source(p, k).key()], need);
  }

  std::unique_ptr<Shape> shape(const ParamReader& p, const ShapeKeys& k, const GeometryBand& need) {
    const GeometrySource src = geometry_source(p, k);
    const Vec3 position = k.position;
    const double offset = k.offset;
    std::optional<ClipBox> clip;
    if (p.has("clip")) {
      const ParamReader c = p.child("clip");
      BoxKeys box;
      clip_keys().read(c, box, ReadContext{3});
      clip = ClipBox{box.min, box.max};
      for (int a = 0; a < 3; ++a) {
        if (!(clip->max[a] > clip->min[a])) c.fail("max", "must be larger than min on every axis");
      }
    }
    const std::string key = src.key();
    GeometryBand band = bands_[key];
    widen(band, need);
    Entry& e = entries_[key];
    if (!e.level_set || band.exterior > level_set_exterior(*e.level_set) ||
        band.interior > level_set_interior(*e.level_set)) {
      try {
        if (!e.surface) e.surface = std::make_shared<const SurfaceMesh>(surface(src));
        check_level_set(*e.surface, voxel(), band.exterior, band.interior, src.file);
        // The scene's memory check sees this body and its level set before they are made.
        if (budget_) {
          Vec3 lo, hi;
          e.surface->bounds(lo, hi);
          const double reach = std::max(offset, 0.0) + band.exterior;
          lo = (lo + position).array() - reach;
          hi = (hi + position).array() + reach;
          if (clip) {
            lo = lo.cwiseMax(clip->min);
            hi = hi.cwiseMin(clip->max);
          }
          const Vec3 size = (hi - lo).cwiseMax(0.0);
          budget_(size.prod() / std::pow(spacing_, 3),
                  kLevelSetBytesPerVoxel *
                      level_set_voxels(*e.surface, voxel(), band.exterior, band.interior));
        }
        e.level_set = make_level_set(*e.surface, voxel(), band.exterior, band.interior, src.file);
      } catch (const SceneError&) {
        throw;  // the memory check's
      } catch (const GeometryError& err) {
        p.fail(err.key(), err.what());
      } catch (const std::bad_alloc&) {
        p.fail("file", src.file + ": out of memory converting the geometry");
      } catch (const std::exception& err) {  // OpenVDB's and assimp's own exceptions
        p.fail("file", src.file + ": " + err.what());
      }
    }
    return std::make_unique<LevelSetShape>(e.level_set, position, offset, clip);
  }

 private:
  struct Entry {
    std::shared_ptr<const SurfaceMesh> surface;
    std::shared_ptr<const LevelSet> level_set;
  };
  static void widen(GeometryBand& band, const GeometryBand& more) {
    band.exterior = std::max(band.exterior, more.exterior);
    band.interior = std::max(band.interior, more.interior);
  }
  // The file's surface in world coordinates (m).
  SurfaceMesh surface(const GeometrySource& src) const {
    if (src.kind == "mesh") return read_mesh_geometry(src.file, src.mesh_scale);
    ImageGeometry image = read_image_geometry(src.file, src.image);
    // Voxels much coarser than the lattice: the particles would resolve the iso-surface's voxel
    // terraces rather than the vessel. Refused beyond twice the spacing.
    const double coarsest = image.voxel_size.maxCoeff();
    if (coarsest > 2.0 * spacing_) {
      std::ostringstream msg;
      msg.precision(4);
      msg << src.file << ": voxels of " << coarsest * 1e3 << " mm are coarser than twice the "
          << "spacing (" << spacing_ * 1e3 << " mm): resample the segmentation or raise spacing";
      throw GeometryError(msg.str());
    }
    return std::move(image.surface);
  }

  double spacing_;
  std::function<void(double, double)> budget_;
  std::map<std::string, GeometryBand> bands_;
  std::map<std::string, Entry> entries_;
};

}  // namespace mps
