#include "mps_sim/scene/image_geometry.hpp"

#include <nifti2_io.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

namespace mps {

namespace {

struct NiftiFree {
  void operator()(nifti_image* nim) const { nifti_image_free(nim); }
};
using NiftiPtr = std::unique_ptr<nifti_image, NiftiFree>;

// Volumes larger than this are refused before their data is read (a corrupt header, most likely).
constexpr double kMaxDataBytes = 4.0e9;

std::string mm(double metres) {
  std::ostringstream s;
  s.precision(4);
  s << metres * 1e3 << " mm";
  return s.str();
}

template <typename T>
double value_as(const void* data, std::size_t n) {
  T v;
  std::memcpy(&v, static_cast<const char*>(data) + n * sizeof(T), sizeof v);
  return static_cast<double>(v);
}

// The reader of voxel n's stored value for a numeric datatype (nullptr for others).
using ValueReader = double (*)(const void*, std::size_t);
ValueReader reader_for(int datatype) {
  switch (datatype) {
    case NIFTI_TYPE_UINT8:
      return value_as<std::uint8_t>;
    case NIFTI_TYPE_INT8:
      return value_as<std::int8_t>;
    case NIFTI_TYPE_INT16:
      return value_as<std::int16_t>;
    case NIFTI_TYPE_UINT16:
      return value_as<std::uint16_t>;
    case NIFTI_TYPE_INT32:
      return value_as<std::int32_t>;
    case NIFTI_TYPE_UINT32:
      return value_as<std::uint32_t>;
    case NIFTI_TYPE_INT64:
      return value_as<std::int64_t>;
    case NIFTI_TYPE_UINT64:
      return value_as<std::uint64_t>;
    case NIFTI_TYPE_FLOAT32:
      return value_as<float>;
    case NIFTI_TYPE_FLOAT64:
      return value_as<double>;
    default:
      return nullptr;
  }
}

// Metres per file unit from the header's spatial unit code (0 when it gives none).
double unit_scale(int xyz_units) {
  switch (xyz_units) {
    case NIFTI_UNITS_METER:
      return 1.0;
    case NIFTI_UNITS_MM:
      return 1e-3;
    case NIFTI_UNITS_MICRON:
      return 1e-6;
    default:
      return 0.0;
  }
}

// The header's own voxel size pixdim[1..3]: nifticlib replaces a zero or NaN one by 1 when it
// reads the header, which would hide a broken file. Empty when the header cannot be read.
std::optional<std::array<double, 3>> raw_pixdim(const std::string& path) {
  int version = 0;
  void* header = nifti_read_header(path.c_str(), &version, 0);
  if (!header) return std::nullopt;
  const std::unique_ptr<void, void (*)(void*)> owned(header, std::free);
  std::array<double, 3> d{};
  if (version == 1) {
    auto* h = static_cast<nifti_1_header*>(header);
    if (h->sizeof_hdr != 348) swap_nifti_header(header, 1);  // the other byte order
    for (int a = 0; a < 3; ++a) d[a] = h->pixdim[a + 1];
  } else if (version == 2) {
    auto* h = static_cast<nifti_2_header*>(header);
    if (h->sizeof_hdr != 540) swap_nifti_header(header, 2);
    for (int a = 0; a < 3; ++a) d[a] = h->pixdim[a + 1];
  } else {
    return std::nullopt;  // ANALYZE 7.5: nifticlib's values are all there is
  }
  return d;
}

}  // namespace

ImageGeometry read_image_geometry(const std::string& path, const ImageGeometryOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw GeometryError(path + ": cannot open the volume (no such file)");
  if (!fs::is_regular_file(path, ec)) throw GeometryError(path + ": not a regular file");
  static std::once_flag quiet;
  std::call_once(quiet, [] {
    nifti_set_debug_level(0);  // the errors below say what went wrong, on one line
    openvdb::initialize();
  });

  // The header first, so that a corrupt size or type is refused before any data is allocated.
  NiftiPtr nim(nifti_image_read(path.c_str(), 0));
  if (!nim) {
    throw GeometryError(path +
                        ": not a readable NIfTI volume (no NIfTI-1/NIfTI-2 header, or the file "
                        "is cut short or corrupt)");
  }
  for (int a = 4; a <= 7; ++a) {
    if (nim->dim[0] >= a && nim->dim[a] > 1) {
      throw GeometryError(path + ": a " + std::to_string(nim->dim[0]) +
                          "D volume: expected one 3D segmentation");
    }
  }
  if (nim->nx < 1 || nim->ny < 1 || nim->nz < 1) {
    throw GeometryError(path + ": the volume has no voxels");
  }
  const ValueReader value = reader_for(nim->datatype);
  if (!value) {
    throw GeometryError(path + ": voxel datatype " + nifti_datatype_string(nim->datatype) +
                        " is not a number type (expected an integer or float label volume)");
  }
  const double data_bytes = static_cast<double>(nim->nvox) * nim->nbyper;
  if (data_bytes > kMaxDataBytes) {
    throw GeometryError(path + ": the header gives " + std::to_string(nim->nx) + " x " +
                        std::to_string(nim->ny) + " x " + std::to_string(nim->nz) +
                        " voxels, more than a segmentation this loader takes (4 GB)");
  }
  const auto pixdim = raw_pixdim(path);
  for (int a = 1; a <= 3; ++a) {
    const double v = pixdim ? (*pixdim)[a - 1] : nim->pixdim[a];
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream msg;
      msg << path << ": voxel size pixdim[" << a << "] = " << v << " (must be positive and finite)";
      throw GeometryError(msg.str());
    }
  }
  // An uncompressed file must hold all the data its header promises.
  const std::string image_file = nim->iname ? nim->iname : path;
  if (image_file.size() < 3 || image_file.compare(image_file.size() - 3, 3, ".gz") != 0) {
    const auto size = fs::file_size(image_file, ec);
    const double need = static_cast<double>(nim->iname_offset) + data_bytes;
    if (!ec && static_cast<double>(size) < need) {
      std::ostringstream msg;
      msg.precision(12);
      msg << path << ": the file is cut short (" << size << " bytes; the header needs " << need
          << ")";
      throw GeometryError(msg.str());
    }
  }
  if (nifti_image_load(nim.get()) < 0 || !nim->data) {
    throw GeometryError(path + ": cannot read the voxel data (the file is cut short or corrupt)");
  }

  // World coordinates: the sform, else the qform (which nifticlib makes from pixdim without one).
  const nifti_dmat44& m = nim->sform_code > 0 ? nim->sto_xyz : nim->qto_xyz;
  double scale = options.scale;
  if (scale <= 0.0) {
    scale = unit_scale(XYZT_TO_SPACE(nim->xyz_units));
    if (scale <= 0.0) {
      throw GeometryError(path + ": the header gives no spatial unit (xyzt_units " +
                              std::to_string(nim->xyz_units) +
                              "): give scale, the metres per file unit",
                          "scale");
    }
  }
  Eigen::Matrix3d A;
  Vec3 t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) A(r, c) = m.m[r][c] * scale;
    t[r] = m.m[r][3] * scale;
  }
  if (!A.allFinite() || !t.allFinite()) throw GeometryError(path + ": the affine is not finite");
  ImageGeometry out;
  out.voxel_size = A.colwise().norm().transpose();
  if (!(out.voxel_size.minCoeff() > 0.0) ||
      !(std::abs(A.determinant()) > 1e-9 * out.voxel_size.prod())) {
    throw GeometryError(path + ": the affine (sform/qform) is singular: no voxel size");
  }
  if (options.voxel_size > 0.0) {
    for (int a = 0; a < 3; ++a) {
      if (std::abs(out.voxel_size[a] - options.voxel_size) > 0.01 * options.voxel_size) {
        throw GeometryError(path + ": voxels are " + mm(out.voxel_size[0]) + " x " +
                                mm(out.voxel_size[1]) + " x " + mm(out.voxel_size[2]) +
                                ", not the " + mm(options.voxel_size) +
                                " that voxel_size expects (1 % tolerance)",
                            "voxel_size");
      }
    }
  }

  // The label mask as a sparse grid in index space: 1 on the label's voxels, 0 elsewhere.
  double slope = nim->scl_slope, inter = nim->scl_inter;
  if (slope == 0.0 || !std::isfinite(slope)) {  // NIfTI: slope 0 means "not scaled"
    slope = 1.0;
    inter = 0.0;
  }
  if (!std::isfinite(inter)) inter = 0.0;
  openvdb::FloatGrid::Ptr mask = openvdb::FloatGrid::create(0.0f);
  auto acc = mask->getAccessor();
  std::set<double> present;  // a few labels the file has, for the error message
  std::size_t n = 0;
  for (std::int64_t k = 0; k < nim->nz; ++k) {
    for (std::int64_t j = 0; j < nim->ny; ++j) {
      for (std::int64_t i = 0; i < nim->nx; ++i, ++n) {
        const double v = std::nearbyint(slope * value(nim->data, n) + inter);
        if (!std::isfinite(v) || v == 0.0) continue;
        if (present.size() < 8) present.insert(v);
        if (options.label && v != static_cast<double>(*options.label)) continue;
        acc.setValueOn(
            openvdb::Coord(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)), 1.0f);
        ++out.voxels;
      }
    }
  }
  if (out.voxels == 0) {
    std::ostringstream msg;
    msg << path << ": empty segmentation: ";
    if (options.label) {
      msg << "no voxel has label " << *options.label << " (labels present:";
      for (const double l : present) msg << " " << l;
      msg << (present.empty() ? " none)" : ")");
    } else {
      msg << "no voxel is non-zero";
    }
    throw GeometryError(msg.str(), options.label ? "label" : "file");
  }
  nim.reset();  // the data is in the mask now

  // The iso-surface of the mask at 0.5 (between label and background voxels), no adaptivity:
  // OpenVDB's volumeToMesh, quads and triangles in index space; outside the volume is background,
  // so a label touching the volume's boundary is capped there (and a scene clips it open).
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*mask, points, triangles, quads, 0.5, 0.0);
  out.surface.vertices.reserve(points.size());
  for (const auto& p : points) {
    out.surface.vertices.push_back(A * Vec3(p.x(), p.y(), p.z()) + t);
  }
  for (const auto& tr : triangles) out.surface.triangles.push_back({tr[0], tr[1], tr[2]});
  for (const auto& q : quads) out.surface.quads.push_back({q[0], q[1], q[2], q[3]});
  if (out.surface.empty()) throw GeometryError(path + ": the segmentation has no surface");
  return out;
}

}  // namespace mps
