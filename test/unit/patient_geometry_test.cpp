// Patient geometry: triangle meshes (STL/OBJ/PLY) and segmented NIfTI volumes
// become level sets whose signed distance is checked against the exact one of a sphere or ball,
// bodies filled from them hold the right number of particles, the shipped synthetic aorta gives
// a wall shell and a blood fill with open ends, and every bad file is a one-line SceneError that
// names the scene key and the geometry file.
#include <gtest/gtest.h>
#include <nifti2_io.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "mps_sim/scene/image_geometry.hpp"
#include "mps_sim/scene/level_set_shape.hpp"
#include "mps_sim/scene/mesh_geometry.hpp"
#include "mps_sim/scene/scene.hpp"
#include "mps_sim/scene/scene_error.hpp"

namespace mps {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// A fresh folder for one test's files.
fs::path temp_dir(const std::string& name) {
  fs::path dir =
      fs::temp_directory_path() / ("mps_geometry_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// ---- meshes ------------------------------------------------------------------------------------

struct TriMesh {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
};

// An icosphere (vertices on the sphere, outward winding) of `subdivisions` levels.
TriMesh icosphere(const Vec3& centre, double r, int subdivisions) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  TriMesh m;
  m.v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
         {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  m.f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
         {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
         {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : m.v) p.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    const auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.v.push_back((m.v[a] + m.v[b]).normalized());
      return mid[key] = static_cast<int>(m.v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& f : m.f) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    m.f = next;
  }
  for (auto& p : m.v) p = centre + r * p;
  return m;
}

void write_obj(const fs::path& path, const TriMesh& m) {
  std::ofstream out(path);
  out.precision(10);
  for (const auto& p : m.v) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& f : m.f) out << "f " << f[0] + 1 << " " << f[1] + 1 << " " << f[2] + 1 << "\n";
}

void write_stl_ascii(const fs::path& path, const TriMesh& m) {
  std::ofstream out(path);
  out.precision(10);
  out << "solid sphere\n";
  for (const auto& f : m.f) {
    out << " facet normal 0 0 0\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.v[f[k]];
      out << "   vertex " << p.x() << " " << p.y() << " " << p.z() << "\n";
    }
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid sphere\n";
}

void write_stl_binary(const fs::path& path, const TriMesh& m) {
  std::ofstream out(path, std::ios::binary);
  const std::string header(80, ' ');
  out.write(header.data(), 80);
  const auto n = static_cast<std::uint32_t>(m.f.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : m.f) {
    float data[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) data[3 + 3 * k + a] = static_cast<float>(m.v[f[k]][a]);
    }
    out.write(reinterpret_cast<const char*>(data), sizeof data);
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

void write_ply(const fs::path& path, const TriMesh& m) {
  std::ofstream out(path);
  out.precision(10);
  out << "ply\nformat ascii 1.0\nelement vertex " << m.v.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.f.size()
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : m.v) out << p.x() << " " << p.y() << " " << p.z() << "\n";
  for (const auto& f : m.f) out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
}

// A unit cube's 12 triangles, without the last `missing` ones.
TriMesh cube(int missing = 0) {
  TriMesh m;
  m.v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  m.f = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
         {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  m.f.resize(m.f.size() - missing);
  return m;
}

// ---- NIfTI volumes -----------------------------------------------------------------------------

// A ball of label voxels (value `label` after scaling) in a volume written with nifticlib.
struct Ball {
  Vec3 centre_mm{10.0, -5.0, 3.0};  // world
  double radius_mm = 6.0;
  double voxel_mm = 0.5;  // in mm; written in the file's units
  int units = NIFTI_UNITS_MM;
  int datatype = NIFTI_TYPE_UINT8;
  double stored = 1.0;              // the value stored in the label voxels
  double slope = 0.0, inter = 0.0;  // scl_slope (0: none), scl_inter
  bool use_sform = true;            // else a qform only
  bool flip_x = false;              // the i axis runs along -x
  int nifti_type = NIFTI_FTYPE_NIFTI1_1;
  std::optional<double> pixdim1;  // written over pixdim[1] in the header (bad headers)
  int frames = 1;                 // dim[4]
};

double unit_mm(int units) {
  return units == NIFTI_UNITS_METER ? 1e3 : units == NIFTI_UNITS_MICRON ? 1e-3 : 1.0;
}

void write_ball(const fs::path& path, const Ball& b) {
  const int n = static_cast<int>(std::ceil(2.0 * (b.radius_mm + 2.0) / b.voxel_mm));
  const int64_t dims[8] = {b.frames > 1 ? 4 : 3, n, n, n, b.frames, 1, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims, b.datatype, 1);
  ASSERT_NE(nim, nullptr);
  const double u = 1.0 / unit_mm(b.units);  // file units per mm
  const double v = b.voxel_mm * u;
  for (int a = 1; a <= 3; ++a) nim->pixdim[a] = v;
  nim->dx = nim->dy = nim->dz = v;
  nim->xyz_units = b.units;
  nim->scl_slope = b.slope;
  nim->scl_inter = b.inter;
  // Voxel (0,0,0) at centre - (n-1)/2 voxels: the ball sits in the middle.
  nifti_dmat44 m{};
  const double half = 0.5 * (n - 1) * b.voxel_mm;
  m.m[0][0] = (b.flip_x ? -v : v);
  m.m[1][1] = v;
  m.m[2][2] = v;
  m.m[0][3] = (b.centre_mm.x() + (b.flip_x ? half : -half)) * u;
  m.m[1][3] = (b.centre_mm.y() - half) * u;
  m.m[2][3] = (b.centre_mm.z() - half) * u;
  m.m[3][3] = 1.0;
  if (b.use_sform) {
    nim->sform_code = NIFTI_XFORM_ALIGNED_ANAT;
    nim->sto_xyz = m;
  } else {
    nim->sform_code = 0;
    nim->qform_code = NIFTI_XFORM_SCANNER_ANAT;
    double qb, qc, qd, qx, qy, qz, dx, dy, dz, qfac;
    nifti_dmat44_to_quatern(m, &qb, &qc, &qd, &qx, &qy, &qz, &dx, &dy, &dz, &qfac);
    nim->quatern_b = qb;
    nim->quatern_c = qc;
    nim->quatern_d = qd;
    nim->qoffset_x = qx;
    nim->qoffset_y = qy;
    nim->qoffset_z = qz;
    nim->qfac = qfac;
  }
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const Vec3 x(m.m[0][3] / u + (b.flip_x ? -1 : 1) * i * b.voxel_mm,
                     m.m[1][3] / u + j * b.voxel_mm, m.m[2][3] / u + k * b.voxel_mm);
        const double val = (x - b.centre_mm).norm() < b.radius_mm ? b.stored : 0.0;
        const std::size_t idx =
            i + static_cast<std::size_t>(n) * (j + static_cast<std::size_t>(n) * k);
        char* data = static_cast<char*>(nim->data);
        switch (b.datatype) {
          case NIFTI_TYPE_UINT8:
            reinterpret_cast<std::uint8_t*>(data)[idx] = val;
            break;
          case NIFTI_TYPE_INT16:
            reinterpret_cast<std::int16_t*>(data)[idx] = val;
            break;
          case NIFTI_TYPE_FLOAT32:
            reinterpret_cast<float*>(data)[idx] = val;
            break;
          case NIFTI_TYPE_FLOAT64:
            reinterpret_cast<double*>(data)[idx] = val;
            break;
          default:
            break;  // other types: data left zero (the error cases)
        }
      }
    }
  }
  if (b.nifti_type == NIFTI_FTYPE_NIFTI2_1) {
    // nifticlib 3.0's nifti_image_write leaves a NIfTI-2 file without its header: write it here
    // (540-byte header, 4 bytes of no extension, the data).
    nim->nifti_type = NIFTI_FTYPE_NIFTI2_1;
    nifti_2_header hdr;
    ASSERT_EQ(nifti_convert_nim2n2hdr(nim, &hdr), 0);
    hdr.vox_offset = 544;
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(&hdr), sizeof hdr);
    out.write("\0\0\0\0", 4);
    out.write(static_cast<const char*>(nim->data), nim->nvox * nim->nbyper);
  } else {
    ASSERT_EQ(nifti_set_filenames(nim, path.c_str(), 0, 1), 0);
    nifti_image_write(nim);
  }
  nifti_image_free(nim);
  ASSERT_TRUE(fs::exists(path)) << path;
  if (b.pixdim1) {  // nifticlib writes |pixdim|: patch the header (NIfTI-1, pixdim[1] at 80)
    ASSERT_EQ(b.nifti_type, NIFTI_FTYPE_NIFTI1_1);
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    const float p = static_cast<float>(*b.pixdim1);
    f.seekp(80);
    f.write(reinterpret_cast<const char*>(&p), sizeof p);
  }
}

// ---- scenes ------------------------------------------------------------------------------------

// A 3D scene at spacing l0 with materials blood (fluid), vessel (elastic solid) and rigid (fixed
// wall), and the given bodies (YAML lines, each starting "  - ").
std::string scene_text(double l0, const std::string& bodies, bool elastic = false) {
  std::ostringstream s;
  s << "name: geometry\n"
    << "dimension: 3\n"
    << "spacing: " << l0 << "\n"
    << "materials:\n"
    << "  blood: {behaviour: fluid, density: 1050.0}\n"
    << "  vessel: {behaviour: elastic_solid, density: 1100.0, youngs_modulus: 1.0e5, "
       "poisson_ratio: 0.45}\n"
    << "  rigid: {behaviour: fixed_wall}\n"
    << "bodies:\n"
    << bodies;
  if (elastic) s << "effects:\n  - {type: elasticity}\n";
  return s.str();
}

Scene load(const fs::path& scene_file, const std::string& text) {
  write_text(scene_file, text);
  return load_scene(scene_file.string(), EffectRegistry::builtin());
}

std::size_t count_material(const World& w, const std::string& material) {
  const Index m = w.material_index(material);
  std::size_t n = 0;
  for (const Index k : w.particles.material) n += k == m;
  return n;
}

// Lattice points (i + 1/2) l0 with `inside` true: the exact count a body of that shape gets.
std::size_t lattice_count(double l0, const Vec3& lo, const Vec3& hi,
                          const std::function<bool(const Vec3&)>& inside) {
  std::size_t n = 0;
  const auto k0 = [&](int a) { return static_cast<long>(std::floor(lo[a] / l0 - 0.5)) - 1; };
  const auto k1 = [&](int a) { return static_cast<long>(std::ceil(hi[a] / l0 - 0.5)) + 1; };
  for (long k = k0(2); k <= k1(2); ++k) {
    for (long j = k0(1); j <= k1(1); ++j) {
      for (long i = k0(0); i <= k1(0); ++i) {
        n += inside(Vec3((i + 0.5) * l0, (j + 0.5) * l0, (k + 0.5) * l0));
      }
    }
  }
  return n;
}

// |sd - exact| over 2,000 random points at exact distance lo..hi from the sphere (c, r).
struct DistanceError {
  double max = 0.0, mean = 0.0;
};
DistanceError distance_error(const Shape& shape, const Vec3& c, double r, double lo, double hi) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g;
  DistanceError e;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const Vec3 dir = Vec3(g(rng), g(rng), g(rng)).normalized();
    const double exact = lo + (hi - lo) * u(rng);
    const double err = std::abs(shape.signed_distance(c + (r + exact) * dir) - exact);
    e.max = std::max(e.max, err);
    e.mean += err / n;
  }
  return e;
}

// ---- meshes: a sphere --------------------------------------------------------------------------

TEST(PatientGeometry, MeshSphereSignedDistance) {
  const fs::path dir = temp_dir("sphere_sd");
  const Vec3 c(2.0, 3.0, -1.0);  // mm
  const double r = 10.0, l0 = 1e-3;
  write_obj(dir / "sphere.obj", icosphere(c, r, 4));
  const SurfaceMesh surface = read_mesh_geometry((dir / "sphere.obj").string(), 1e-3);
  EXPECT_EQ(surface.open_edges(), 0u);
  const auto ls = make_level_set(surface, 0.5 * l0, 3 * l0, 2 * l0, "sphere");
  const LevelSetShape shape(ls, Vec3::Zero(), 0.0);
  // The icosphere's faces lie up to 0.008 mm inside the sphere (sag of its 0.7 mm edges), and
  // trilinear sampling of the convex |x| on 0.5 mm voxels adds up to voxel^2 / (4 r) = 0.006 mm:
  // within l0 of the surface the error stays below 0.03 l0. Deeper, OpenVDB's band expansion (the
  // closest polygon among the neighbours' ones, not always the closest) leaves outliers of
  // 0.08 l0; the mean stays at the sag's and the sampling's 0.015 l0.
  const Vec3 cm = c * 1e-3;
  const DistanceError near = distance_error(shape, cm, r * 1e-3, -l0, l0);
  const DistanceError band = distance_error(shape, cm, r * 1e-3, -2 * l0, 3 * l0);
  EXPECT_LT(near.max, 0.03 * l0);
  EXPECT_LT(band.max, 0.1 * l0);
  EXPECT_LT(band.mean, 0.015 * l0);
  // Beyond the band only the sign is kept: far inside negative, far outside positive.
  EXPECT_LT(shape.signed_distance(cm), -1.5 * l0);
  EXPECT_GT(shape.signed_distance(cm + Vec3(0.05, 0.0, 0.0)), 2.5 * l0);
  // Offset and position move the surface; clip admits only its box.
  const LevelSetShape moved(ls, Vec3(0.01, 0.0, 0.0), 0.002,
                            ClipBox{Vec3::Constant(-1.0), Vec3(1.0, 1.0, -1.5e-3)});
  const Vec3 probe = cm + Vec3(0.01 + (r + 1.0) * 1e-3, 0.0, 0.0);
  EXPECT_NEAR(moved.signed_distance(probe), -1e-3, 0.03 * l0);
  EXPECT_FALSE(moved.admits(probe));  // z = -1 mm: above the clip box
  EXPECT_TRUE(moved.admits(probe - Vec3(0.0, 0.0, 1e-3)));
  Vec3 lo, hi;
  moved.bounds(lo, hi);
  EXPECT_NEAR(lo.x(), (c.x() - r - 2.0) * 1e-3 + 0.01, 1e-6);
  EXPECT_NEAR(hi.z(), -1.5e-3, 1e-12);  // cut to the clip box
}

// Polygons are fanned into triangles by the reader (assimp's own Triangulate step can abort the
// process on malformed faces, found by the fuzzer): a cube of six quads is twelve triangles,
// closed, enclosing its volume.
TEST(PatientGeometry, MeshQuadsAreFannedIntoTriangles) {
  const fs::path dir = temp_dir("quads");
  write_text(dir / "cube.obj",
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
             "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n");
  const mps::SurfaceMesh m = mps::read_mesh_geometry((dir / "cube.obj").string(), 0.01);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.open_edges(), 0u);
  EXPECT_NEAR(m.enclosed_volume(), 1e-6, 1e-12);
}

TEST(PatientGeometry, MeshSphereFillsItsVolume) {
  const fs::path dir = temp_dir("sphere_fill");
  const Vec3 c(2.0, 3.0, -1.0);  // mm
  const double r = 10.0, l0 = 1e-3;
  const TriMesh m = icosphere(c, r, 4);
  write_obj(dir / "sphere.obj", m);
  write_stl_ascii(dir / "sphere_ascii.stl", m);
  write_stl_binary(dir / "sphere_binary.STL", m);
  write_ply(dir / "sphere.ply", m);
  const Vec3 cm = c * 1e-3;
  const std::size_t exact =
      lattice_count(l0, cm - Vec3::Constant(0.011), cm + Vec3::Constant(0.011),
                    [&](const Vec3& x) { return (x - cm).norm() < r * 1e-3; });
  const double volume = 4.0 / 3.0 * kPi * std::pow(r, 3);  // in l0^3
  // The lattice count of a ball of radius R l0 differs from its volume by O(R^1.5) (30 here):
  // 2 % is well outside that. The level set's count differs from the exact ball's only at lattice
  // points within its 0.02 l0 error of the surface (0.25 % of the ball's points, 4 pi R^2 0.02).
  EXPECT_NEAR(static_cast<double>(exact), volume, 0.02 * volume);
  for (const char* file : {"sphere.obj", "sphere_ascii.stl", "sphere_binary.STL", "sphere.ply"}) {
    SCOPED_TRACE(file);
    const Scene s =
        load(dir / "scene.yaml",
             scene_text(l0, std::string("  - {name: blood, material: blood, shape: mesh, "
                                        "file: ") +
                                file + ", scale: 0.001}\n"));
    const double n = static_cast<double>(s.world->count(ParticleKind::Fluid));
    EXPECT_NEAR(n, static_cast<double>(exact), 0.0025 * volume);
    EXPECT_NEAR(n, volume, 0.02 * volume);
  }
  // position moves the body: the same count 5 mm along x.
  const Scene moved =
      load(dir / "scene.yaml", scene_text(l0,
                                          "  - {name: blood, material: blood, shape: mesh, "
                                          "file: sphere.obj, scale: 0.001, "
                                          "position: [0.005, 0.0, 0.0]}\n"));
  double mean_x = 0.0;
  for (const Vec3& x : moved.world->particles.position) mean_x += x.x();
  mean_x /= static_cast<double>(moved.world->particles.size());
  EXPECT_NEAR(mean_x, cm.x() + 0.005, 0.05 * l0);
}

// A fixed wall around a mesh: wall particles at 0 < d < layers l0, dummies up to
// (layers + dummy_layers) l0, none inside; a hollow elastic shell at -t < d < 0.
TEST(PatientGeometry, MeshSphereWallAndShell) {
  const fs::path dir = temp_dir("sphere_wall");
  const Vec3 c(0.0, 0.0, 0.0);
  const double r = 8.0, l0 = 1e-3;
  write_stl_binary(dir / "sphere.stl", icosphere(c, r, 4));
  const Scene s =
      load(dir / "scene.yaml",
           scene_text(
               l0,
               "  - {name: blood, material: blood, shape: mesh, file: sphere.stl, scale: 0.001}\n"
               "  - {name: wall, material: rigid, shape: mesh, file: sphere.stl, scale: 0.001,\n"
               "     layers: 2, dummy_layers: 2}\n"
               "  - {name: shell, material: vessel, shape: mesh, file: sphere.stl, scale: 0.001,\n"
               "     offset: 0.006, fill: hollow, thickness: 0.0015}\n",
               true));
  const auto& p = s.world->particles;
  std::map<ParticleKind, std::pair<double, double>> range;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = p.position[i].norm() - r * 1e-3;
    auto it = range.emplace(p.kind[i], std::make_pair(d, d)).first;
    it->second.first = std::min(it->second.first, d);
    it->second.second = std::max(it->second.second, d);
  }
  const double tol = 0.02 * l0;
  EXPECT_LT(range[ParticleKind::Fluid].second, tol);
  EXPECT_GT(range[ParticleKind::Wall].first, -tol);
  EXPECT_LT(range[ParticleKind::Wall].second, 2 * l0 + tol);
  EXPECT_GT(range[ParticleKind::Dummy].first, 2 * l0 - tol);
  EXPECT_LT(range[ParticleKind::Dummy].second, 4 * l0 + tol);
  // The shell (offset 6 mm, 1.5 mm thick) sits beyond the dummies: 4.5 mm < d < 6 mm.
  EXPECT_GT(range[ParticleKind::Solid].first, 4.5e-3 - tol);
  EXPECT_LT(range[ParticleKind::Solid].second, 6e-3 + tol);
  const double shell = 4.0 / 3.0 * kPi * (std::pow(14.0, 3) - std::pow(12.5, 3));
  EXPECT_NEAR(static_cast<double>(s.world->count(ParticleKind::Solid)), shell, 0.04 * shell);
}

// A tool may use patient geometry too: a mesh sphere in the tool frame, placed by its pose, with
// its outer `layers` as wall particles and the core dummy.
TEST(PatientGeometry, MeshTool) {
  const fs::path dir = temp_dir("tool");
  const double r = 5.0, l0 = 1e-3;
  write_stl_ascii(dir / "tip.stl", icosphere(Vec3::Zero(), r, 3));
  std::string scene = scene_text(l0,
                                 "  - {name: blood, material: blood, shape: box, "
                                 "min: [-0.02, -0.02, -0.02], max: [0.02, 0.0, 0.02]}\n");
  // The blood below the tool (y < 0), and a tool material among the scene's materials.
  scene.replace(scene.find("bodies:"), 7, "  steel: {behaviour: kinematic_tool}\nbodies:");
  scene +=
      "tools:\n  - {name: tip, material: steel, shape: mesh, file: tip.stl, scale: 0.001,\n"
      "     layers: 2, pose: {position: [0.0, 0.01, 0.0]}}\n";
  const Scene s = load(dir / "scene.yaml", scene);
  const World& w = *s.world;
  // The tool's lattice is in its own frame, where the ball is centred on a lattice cell's corner:
  // 552 points, 5 % more than its 524 l0^3 (R = 5 l0 is a small ball). The level set's count
  // equals the exact one but for points within its error of the surface.
  const std::size_t exact = lattice_count(l0, Vec3::Constant(-0.006), Vec3::Constant(0.006),
                                          [&](const Vec3& x) { return x.norm() < r * 1e-3; });
  const double tool =
      static_cast<double>(w.count(ParticleKind::Wall) + w.count(ParticleKind::Dummy));
  EXPECT_NEAR(tool, static_cast<double>(exact), 0.01 * static_cast<double>(exact));
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const double d = (w.particles.position[i] - Vec3(0.0, 0.01, 0.0)).norm() - r * 1e-3;
    if (w.particles.kind[i] == ParticleKind::Wall) {
      EXPECT_GT(d, -2 * l0 - 0.05 * l0);
      EXPECT_LT(d, 0.05 * l0);
    } else if (w.particles.kind[i] == ParticleKind::Dummy) {
      EXPECT_LT(d, -2 * l0 + 0.05 * l0);
    }
  }
}

// ---- volumes: a ball ---------------------------------------------------------------------------

TEST(PatientGeometry, ImageBallSignedDistanceAndAffine) {
  const fs::path dir = temp_dir("ball_sd");
  const double l0 = 0.5e-3;
  // The iso-surface of a binary mask lies within half a voxel of the ball (0.25 mm here).
  const double tol = 0.25e-3;
  struct Case {
    const char* name;
    Ball ball;
    double scale;  // given as scale (0: the file's units)
  };
  std::vector<Case> cases;
  cases.push_back({"uint8_mm.nii", Ball{}, 0.0});
  Ball b;
  b.flip_x = true;
  b.datatype = NIFTI_TYPE_INT16;
  b.stored = 1.0;
  b.slope = 2.0;  // label 2 after scaling
  b.nifti_type = NIFTI_FTYPE_NIFTI2_1;
  cases.push_back({"int16_slope_flipped_nifti2.nii", b, 0.0});
  b = Ball{};
  b.datatype = NIFTI_TYPE_FLOAT32;
  b.units = NIFTI_UNITS_METER;
  b.use_sform = false;  // qform only
  cases.push_back({"float32_metres_qform.nii", b, 0.0});
  b = Ball{};
  b.units = NIFTI_UNITS_MICRON;
  b.datatype = NIFTI_TYPE_FLOAT64;
  cases.push_back({"float64_micron.nii", b, 0.0});
  b = Ball{};
  b.units = 0;  // no unit in the file: scale given
  cases.push_back({"no_units_scale.nii", b, 1e-3});
  for (const auto& cs : cases) {
    SCOPED_TRACE(cs.name);
    write_ball(dir / cs.name, cs.ball);
    ImageGeometryOptions opt;
    opt.scale = cs.scale;
    const ImageGeometry img = read_image_geometry((dir / cs.name).string(), opt);
    EXPECT_NEAR(img.voxel_size.x(), 0.5e-3, 1e-9);  // float headers: 1e-7 relative
    EXPECT_NEAR(img.voxel_size.z(), 0.5e-3, 1e-9);
    const double ball_voxels = 4.0 / 3.0 * kPi * std::pow(12.0, 3);  // radius 12 voxels
    EXPECT_NEAR(static_cast<double>(img.voxels), ball_voxels, 0.03 * ball_voxels);
    EXPECT_EQ(img.surface.open_edges(), 0u);
    const auto ls = make_level_set(img.surface, 0.5 * l0, 3 * l0, 3 * l0, cs.name);
    const LevelSetShape shape(ls, Vec3::Zero(), 0.0);
    const Vec3 c = cs.ball.centre_mm * 1e-3;
    const DistanceError e = distance_error(shape, c, 6e-3, -3 * l0, 3 * l0);
    EXPECT_LT(e.max, tol);
    EXPECT_LT(e.mean, 0.075e-3);
    std::cout << cs.name << ": |sd - exact| max " << e.max * 1e3 << " mm, mean " << e.mean * 1e3
              << " mm\n";
    EXPECT_LT(shape.signed_distance(c), -2 * l0);
  }
  // A label picks its voxels; the scaled int16 file holds label 2 only.
  ImageGeometryOptions two;
  two.label = 2;
  EXPECT_GT(read_image_geometry((dir / "int16_slope_flipped_nifti2.nii").string(), two).voxels,
            7000u);
}

TEST(PatientGeometry, ImageBallFillsItsVolume) {
  const fs::path dir = temp_dir("ball_fill");
  write_ball(dir / "ball.nii.gz", Ball{});
  const double l0 = 0.5e-3;
  const Scene s =
      load(dir / "scene.yaml", scene_text(l0,
                                          "  - {name: blood, material: blood, shape: image, file: "
                                          "ball.nii.gz, label: 1, voxel_size: 0.0005}\n"));
  // Ball of radius 6 mm = 12 l0: 7,238 l0^3. The mask's iso-surface follows the voxelized ball
  // (its voxel count is within 1 % of the volume), and the lattice adds O(R^1.5) = 40: 3 %.
  const double volume = 4.0 / 3.0 * kPi * std::pow(12.0, 3);
  const double n = static_cast<double>(s.world->count(ParticleKind::Fluid));
  EXPECT_NEAR(n, volume, 0.03 * volume);
  // Its centre in world coordinates (sform, mm) in metres.
  Vec3 mean = Vec3::Zero();
  for (const Vec3& x : s.world->particles.position) mean += x;
  mean /= n;
  EXPECT_LT((mean - Ball{}.centre_mm * 1e-3).norm(), 0.1 * l0) << mean.transpose();
}

// ---- the shipped synthetic aorta ---------------------------------------------------------------

const std::string kAorta = std::string(MPS_SOURCE_DIR) + "/config/geometry/synthetic_aorta.nii.gz";
const std::string kAortaStl =
    std::string(MPS_SOURCE_DIR) + "/config/geometry/synthetic_aorta_lumen.stl";
// The volume's -x face (the inlet) and -y face (the outlet), from scripts/data/make_synthetic_aorta.py.
constexpr double kInletX = -0.031, kOutletY = -0.050;
constexpr double kLumenRadius = 0.004, kArch = 0.015, kInletY = -0.028;

std::string aorta_bodies(const std::string& shape_keys) {
  const std::string clip = "clip: {min: [-0.031, -0.050, -0.02], max: [0.05, 0.05, 0.02]}";
  return "  - {name: aorta_wall, material: vessel, " + shape_keys +
         ", offset: 0.003, fill: hollow, thickness: 0.003,\n     " + clip + "}\n" +
         "  - {name: blood, material: blood, " + shape_keys + ",\n     " + clip + "}\n";
}

TEST(PatientGeometry, ShippedAortaWallAndBlood) {
  const double l0 = 1e-3, t = 3e-3;
  const std::size_t before = level_set_conversions();
  // The scene as config/scenes/ would hold it: the file relative to the scene file.
  const Scene s = load_scene_text(
      scene_text(l0,
                 aorta_bodies("shape: image, file: ../geometry/synthetic_aorta.nii.gz, label: 1, "
                              "voxel_size: 0.0005"),
                 true),
      std::string(MPS_SOURCE_DIR) + "/config/scenes/aorta_test.yaml", EffectRegistry::builtin());
  EXPECT_EQ(level_set_conversions() - before, 1u) << "wall and blood share one conversion";
  const World& w = *s.world;
  const std::size_t blood = count_material(w, "blood"), wall = count_material(w, "vessel");
  std::cout << "synthetic aorta at l0 = 1 mm, wall 3 mm: " << blood << " blood, " << wall
            << " wall particles\n";
  // The lumen: 4 mm radius along a 137.7 mm centreline, 6,920 mm^3; its wall shell 3 mm thick
  // 14,280 mm^3 (the voxelized tube is 2 % fuller). Asked for: about 7,000 and 15,000.
  EXPECT_GT(blood, 6600u);
  EXPECT_LT(blood, 7600u);
  EXPECT_GT(wall, 13500u);
  EXPECT_LT(wall, 15500u);

  // The lumen's own distance, sampled independently: wall at 0 < d < t, blood at d < 0.
  const ImageGeometry img = read_image_geometry(kAorta, {});
  const LevelSetShape lumen(make_level_set(img.surface, 0.5 * l0, 4 * l0, 2 * l0, kAorta),
                            Vec3::Zero(), 0.0);
  const auto& p = w.particles;
  const Index wall_m = w.material_index("vessel");
  double dmin = 1.0, dmax = -1.0, bmax = -1.0;
  int inlet_blood = 0, outlet_blood = 0, inlet_wall = 0, outlet_wall = 0;
  double inlet_wall_r = 1.0, outlet_wall_r = 1.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const double d = lumen.signed_distance(x);
    const bool is_wall = p.material[i] == wall_m;
    if (is_wall) {
      dmin = std::min(dmin, d);
      dmax = std::max(dmax, d);
    } else {
      bmax = std::max(bmax, d);
    }
    EXPECT_GE(x.x(), kInletX);
    EXPECT_GE(x.y(), kOutletY);
    // The end slabs: the last lattice layer inside each clip face.
    if (x.x() < kInletX + l0) {
      const double r = std::hypot(x.y() - kInletY, x.z());
      (is_wall ? inlet_wall : inlet_blood)++;
      if (is_wall) inlet_wall_r = std::min(inlet_wall_r, r);
    }
    if (x.y() < kOutletY + l0) {
      const double r = std::hypot(x.x() - kArch, x.z());
      (is_wall ? outlet_wall : outlet_blood)++;
      if (is_wall) outlet_wall_r = std::min(outlet_wall_r, r);
    }
  }
  const double tol = 0.02 * l0;
  EXPECT_GT(dmin, -tol);
  EXPECT_LT(dmax, t + tol);
  EXPECT_LT(bmax, tol);
  // Both ends open: blood fills the end sections (about pi r^2 / l0^2 = 50) and the wall there
  // is a ring round it, not a cap over it.
  EXPECT_GT(inlet_blood, 40);
  EXPECT_GT(outlet_blood, 40);
  EXPECT_GT(inlet_wall, 60);
  EXPECT_GT(outlet_wall, 60);
  EXPECT_GT(inlet_wall_r, kLumenRadius - l0);
  EXPECT_GT(outlet_wall_r, kLumenRadius - l0);

  // The shipped STL of the same lumen (mm, scale 0.001) gives the same bodies within 3 %.
  const Scene m = load_scene_text(
      scene_text(l0, aorta_bodies("shape: mesh, file: " + kAortaStl + ", scale: 0.001"), true),
      "aorta_mesh.yaml", EffectRegistry::builtin());
  EXPECT_NEAR(static_cast<double>(count_material(*m.world, "blood")), static_cast<double>(blood),
              0.03 * static_cast<double>(blood));
  EXPECT_NEAR(static_cast<double>(count_material(*m.world, "vessel")), static_cast<double>(wall),
              0.03 * static_cast<double>(wall));
}

TEST(PatientGeometry, ShippedAortaIsSmallAndHasInletAboveOutlet) {
  EXPECT_LT(fs::file_size(kAorta) + fs::file_size(kAortaStl), 1u << 20);
  const ImageGeometry img = read_image_geometry(kAorta, {});
  Vec3 lo, hi;
  img.surface.bounds(lo, hi);
  // The inlet face's lumen (x = -31 mm) is above the outlet's bottom face (y = -50 mm), and the
  // arch's top is at 15 + 4 mm.
  EXPECT_NEAR(lo.x(), kInletX, 1e-4);
  EXPECT_NEAR(lo.y(), kOutletY, 1e-4);
  EXPECT_NEAR(hi.y(), kArch + kLumenRadius, 0.3e-3);
  EXPECT_GT(kInletY - kLumenRadius, kOutletY);
}

// ---- bad files and keys ------------------------------------------------------------------------

// Loading `bodies` from dir/scene.yaml must throw one SceneError, one line, that starts with
// "scene.yaml:LINE: bodies[0].KEY:", names `file`, and says `what`.
void expect_geometry_error(const fs::path& dir, const std::string& bodies, int line,
                           const std::string& key, const std::string& file, const std::string& what,
                           double l0 = 1e-3) {
  const fs::path scene = dir / "scene.yaml";
  write_text(scene, scene_text(l0, bodies));
  std::string msg;
  try {
    load_scene(scene.string(), EffectRegistry::builtin());
    ADD_FAILURE() << "loaded without error: " << bodies;
    return;
  } catch (const SceneError& e) {
    msg = e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a SceneError: " << e.what();
    return;
  }
  SCOPED_TRACE("message: " + msg);
  EXPECT_EQ(msg.find('\n'), std::string::npos);
  const std::string where =
      scene.string() + ":" + std::to_string(line) + ": bodies[0]." + key + ":";
  EXPECT_EQ(msg.rfind(where, 0), 0u) << "expected to start with " << where;
  if (!file.empty()) {
    EXPECT_NE(msg.find(file), std::string::npos) << "does not name " << file;
  }
  EXPECT_NE(msg.find(what), std::string::npos) << "does not say " << what;
}

std::string image_body(const std::string& file, const std::string& more = "") {
  return "  - {name: blood, material: blood, shape: image, file: " + file + more + "}\n";
}
std::string mesh_body(const std::string& file, const std::string& more = "") {
  return "  - {name: blood, material: blood, shape: mesh, file: " + file + more + "}\n";
}
constexpr int kBodyLine = 9;  // the first body's line in scene_text

TEST(PatientGeometry, BadImageFiles) {
  const fs::path dir = temp_dir("bad_images");
  const std::string d = dir.string() + "/";
  expect_geometry_error(dir, image_body("missing.nii.gz"), kBodyLine, "file", d + "missing.nii.gz",
                        "no such file");
  // Truncated: the data cut short (plain and gzipped), and the header itself cut short.
  write_ball(dir / "cut.nii", Ball{});
  fs::resize_file(dir / "cut.nii", fs::file_size(dir / "cut.nii") / 2);
  expect_geometry_error(dir, image_body("cut.nii"), kBodyLine, "file", d + "cut.nii", "cut short");
  write_ball(dir / "cut.nii.gz", Ball{});
  fs::resize_file(dir / "cut.nii.gz", fs::file_size(dir / "cut.nii.gz") / 2);
  expect_geometry_error(dir, image_body("cut.nii.gz"), kBodyLine, "file", d + "cut.nii.gz",
                        "cut short");
  write_ball(dir / "header.nii", Ball{});
  fs::resize_file(dir / "header.nii", 200);
  expect_geometry_error(dir, image_body("header.nii"), kBodyLine, "file", d + "header.nii",
                        "not a readable NIfTI");
  // Not NIfTI at all; not a number type.
  write_text(dir / "text.nii", "this is not a volume\n");
  expect_geometry_error(dir, image_body("text.nii"), kBodyLine, "file", d + "text.nii",
                        "not a readable NIfTI");
  Ball rgb;
  rgb.datatype = NIFTI_TYPE_RGB24;
  write_ball(dir / "rgb.nii", rgb);
  expect_geometry_error(dir, image_body("rgb.nii"), kBodyLine, "file", d + "rgb.nii",
                        "not a number type");
  // Empty segmentation: no voxel with the label, or none at all.
  write_ball(dir / "ball.nii", Ball{});
  expect_geometry_error(dir, image_body("ball.nii", ", label: 5"), kBodyLine, "label",
                        d + "ball.nii", "no voxel has label 5 (labels present: 1)");
  Ball empty;
  empty.stored = 0.0;
  write_ball(dir / "empty.nii", empty);
  expect_geometry_error(dir, image_body("empty.nii"), kBodyLine, "file", d + "empty.nii",
                        "empty segmentation");
  // Wrong voxel size: pixdim zero or NaN, not the expected voxel_size, far coarser than l0.
  for (const double bad : {-0.5, 0.0, std::nan("")}) {
    Ball ball;
    ball.pixdim1 = bad;
    write_ball(dir / "pixdim.nii", ball);
    expect_geometry_error(dir, image_body("pixdim.nii"), kBodyLine, "file", d + "pixdim.nii",
                          "pixdim[1] = " +
                              std::string(std::isnan(bad) ? "nan"
                                          : bad < 0       ? "-0.5"
                                                          : "0") +
                              " (must be positive and finite)");
  }
  expect_geometry_error(dir, image_body("ball.nii", ", voxel_size: 0.001"), kBodyLine, "voxel_size",
                        d + "ball.nii", "not the 1 mm that voxel_size expects");
  Ball coarse;
  coarse.voxel_mm = 3.0;
  coarse.radius_mm = 15.0;
  write_ball(dir / "coarse.nii", coarse);
  expect_geometry_error(dir, image_body("coarse.nii"), kBodyLine, "file", d + "coarse.nii",
                        "coarser than twice the spacing");
  // No unit in the file and no scale; a 4D volume.
  Ball unitless;
  unitless.units = 0;
  write_ball(dir / "unitless.nii", unitless);
  expect_geometry_error(dir, image_body("unitless.nii"), kBodyLine, "scale", d + "unitless.nii",
                        "give scale");
  Ball frames;
  frames.frames = 2;
  write_ball(dir / "frames.nii", frames);
  expect_geometry_error(dir, image_body("frames.nii"), kBodyLine, "file", d + "frames.nii",
                        "expected one 3D segmentation");
  // A folder is not a file.
  expect_geometry_error(dir, image_body("."), kBodyLine, "file", d, "not a regular file");
}

TEST(PatientGeometry, BadMeshFiles) {
  const fs::path dir = temp_dir("bad_meshes");
  const std::string d = dir.string() + "/";
  expect_geometry_error(dir, mesh_body("missing.stl"), kBodyLine, "file", d + "missing.stl",
                        "no such file");
  // A binary STL cut short.
  write_stl_binary(dir / "cut.stl", icosphere(Vec3::Zero(), 5.0, 2));
  fs::resize_file(dir / "cut.stl", fs::file_size(dir / "cut.stl") / 2);
  expect_geometry_error(dir, mesh_body("cut.stl", ", scale: 0.001"), kBodyLine, "file",
                        d + "cut.stl", "cannot read the mesh");
  // Unsupported format, unreadable content.
  write_text(dir / "sphere.xyz", "0 0 0\n");
  expect_geometry_error(dir, mesh_body("sphere.xyz"), kBodyLine, "file", d + "sphere.xyz",
                        "unsupported mesh format '.xyz'");
  write_text(dir / "garbage.ply", "not a ply file\n\x01\x02\x03");
  expect_geometry_error(dir, mesh_body("garbage.ply"), kBodyLine, "file", d + "garbage.ply",
                        "no 'ply' line first");
  // The fuzzer's find: a PLY header without end_header, on which assimp's reader hangs.
  write_text(dir / "no_end.ply",
             "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n");
  expect_geometry_error(dir, mesh_body("no_end.ply"), kBodyLine, "file", d + "no_end.ply",
                        "no end_header");
  write_text(dir / "bad_property.ply",
             "ply\nformat ascii 1.0\nelement vertex 8\npropert\xef\xef float x\nend_header\n");
  expect_geometry_error(dir, mesh_body("bad_property.ply"), kBodyLine, "file",
                        d + "bad_property.ply", "line 4 is not printable ASCII");
  // Not closed: a cube without its last face (two triangles): four open edges.
  write_obj(dir / "open_cube.obj", cube(2));
  expect_geometry_error(dir, mesh_body("open_cube.obj", ", scale: 0.01"), kBodyLine, "file",
                        d + "open_cube.obj", "not closed: 4 open edges");
  // Empty: vertices and no faces; an ascii STL with no facet.
  write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  expect_geometry_error(dir, mesh_body("points.obj"), kBodyLine, "file", d + "points.obj", "");
  write_text(dir / "empty.stl", "solid empty\nendsolid empty\n");
  expect_geometry_error(dir, mesh_body("empty.stl"), kBodyLine, "file", d + "empty.stl", "");
  // A scale that makes the surface kilometres wide is refused before it exhausts memory.
  write_obj(dir / "cube.obj", cube());
  expect_geometry_error(dir, mesh_body("cube.obj", ", scale: 1000.0"), kBodyLine, "file",
                        d + "cube.obj", "check scale, offset and thickness");
  expect_geometry_error(dir, mesh_body("cube.obj", ", scale: 0.01, offset: 1.0e300"), kBodyLine,
                        "file", d + "cube.obj", "check scale, offset and thickness");
  // A body far larger than the memory limit allows (a 1 cm cube at l0 = 0.1 mm: 10^6 lattice
  // points) is refused by the scene's memory check before its level set is made.
  const std::size_t before = level_set_conversions();
  const fs::path scene = dir / "fine.yaml";
  write_text(scene, scene_text(1e-4, mesh_body("cube.obj", ", scale: 0.01")) +
                        "limits: {max_memory_gb: 0.1}\n");
  try {
    load_scene(scene.string(), EffectRegistry::builtin());
    ADD_FAILURE() << "loaded";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(scene.string() + ":3: spacing: scene too large", 0), 0u)
        << e.what();
  }
  EXPECT_EQ(level_set_conversions(), before);
}

TEST(PatientGeometry, GeometryKeys) {
  const fs::path dir = temp_dir("keys");
  write_obj(dir / "cube.obj", cube());
  // A misspelt key is an unknown key, not ignored.
  expect_geometry_error(dir, image_body("ball.nii", ", lable: 1"), kBodyLine, "lable", "",
                        "unknown key");
  expect_geometry_error(dir,
                        mesh_body("cube.obj",
                                  ", scale: 0.01, clip: {min: [0, 0, 0], "
                                  "max: [1, 1, 1], open: [+x]}"),
                        kBodyLine, "clip.open", "", "unknown key");
  // Keys of another shape.
  expect_geometry_error(dir, mesh_body("cube.obj", ", label: 1"), kBodyLine, "label", "",
                        "is for shape: image");
  expect_geometry_error(dir,
                        "  - {name: blood, material: blood, shape: box, min: [0, 0, 0], "
                        "max: [0.01, 0.01, 0.01], offset: 0.001}\n",
                        kBodyLine, "offset", "", "is for shape: image or mesh");
  expect_geometry_error(dir,
                        mesh_body("cube.obj",
                                  ", scale: 0.01, clip: {min: [0, 0, 0], "
                                  "max: [1, -1, 1]}"),
                        kBodyLine, "clip.max", "", "must be larger than min");
  expect_geometry_error(dir, image_body("ball.nii", ", label: 0"), kBodyLine, "label", "",
                        "background");
  expect_geometry_error(dir, mesh_body("cube.obj", ", scale: -1"), kBodyLine, "scale", "",
                        "must be > 0");
  // 2D scenes have no patient geometry.
  const fs::path scene = dir / "scene2d.yaml";
  write_text(scene,
             "name: g\ndimension: 2\nspacing: 0.001\nmaterials:\n  blood: {behaviour: fluid, "
             "density: 1000.0}\nbodies:\n  - {name: b, material: blood, shape: mesh, file: "
             "cube.obj}\n");
  try {
    load_scene(scene.string(), EffectRegistry::builtin());
    ADD_FAILURE() << "loaded";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("bodies[0].shape: shape: mesh needs dimension 3"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mps
