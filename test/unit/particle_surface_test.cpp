// The display surface (ParticleSurface, OpenVDB) against shapes whose surface is known:
//  - a ball of radius R = 8 l0 filled with lattice particles of spacing l0 (its centre off the
//    voxel grid) gives a closed, consistently wound mesh (every edge in exactly two triangles,
//    once in each direction), normals pointing out, vertices at R from the centre and the volume
//    of the ball;
//  - a 2D disc (particles at z = 0) gives a closed slab l0 thick;
//  - no particles give an empty mesh; bad settings are refused;
//  - SimulationRun writes frames/surface_NNNNN.vtp + surface.pvd only when asked, the VTP's header
//    counts match its arrays, and the surface phase is 0 s when nobody asks.
//
// Tolerances, derived from the settings (radius 1.0 l0, voxel 0.5 l0, offset 0.43 l0):
//  * A lattice box's faces: the offset is chosen so that they lie l0/2 beyond the outermost
//    particle centres, where the cells of those particles end; asserted within 0.05 l0 (a tenth
//    of a voxel; measured 0.004 l0).
//  * Vertex distance from the ball's centre: R + c l0 with c = 0. Over a lattice face the raw
//    union of balls reaches 0.71..1.00 l0 beyond the centres, so 0.28..0.57 l0 after the offset;
//    the outermost lattice centres of a ball lie between R - sqrt(3)/2 l0 (every point is within
//    half a cube diagonal of a lattice site) and R. Together R - 0.59 l0 <= |x| <= R + 0.57 l0,
//    asserted as ||x| - R| <= 0.6 l0 (measured -0.31 to +0.23 l0). Their mean must be R within
//    0.1 l0 (measured 0.003 l0).
//  * Volume: the staircase of a lattice ball's outer layer moves its mesh out by up to 0.08 l0
//    (measured over R = 6..14 l0), which at R = 8 l0 is 3 x 0.08 / 8 = 3 % of the volume:
//    asserted within 3 % of (4/3) pi R^3 and of N l0^3 (measured -0.6 % and +1.1 %).
//  * The slab of a 2D disc: its half-thickness is the offset ripple over a face, 0.28..0.57 l0.
#include "mps_sim/io/particle_surface.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "mps_sim/app/simulation_run.hpp"
#include "mps_sim/scene/scene.hpp"
#include "mps_sim/scene/scene_error.hpp"

namespace mps {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kL0 = 0.001;  // m, as in the vessel scene

std::vector<Vec3> lattice_ball(const Vec3& centre, double radius) {
  std::vector<Vec3> x;
  const int n = static_cast<int>(radius / kL0) + 1;
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      for (int k = -n; k <= n; ++k) {
        const Vec3 d(i * kL0, j * kL0, k * kL0);
        if (d.norm() <= radius + 1e-12) x.push_back(centre + d);
      }
    }
  }
  return x;
}

// Number of triangles on each directed edge (a, b).
std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed_edges(const SurfaceMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> e;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) ++e[{t[k], t[(k + 1) % 3]}];
  }
  return e;
}

// Closed and consistently wound: each directed edge once, and its reverse once.
void expect_closed(const SurfaceMesh& m) {
  const auto edges = directed_edges(m);
  std::size_t bad = 0;
  for (const auto& [e, n] : edges) {
    const auto back = edges.find({e.second, e.first});
    if (n != 1 || back == edges.end() || back->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0u) << "edges not shared by exactly two triangles in opposite directions, of "
                     << edges.size();
  for (const auto& t : m.triangles) {
    for (const std::uint32_t v : t) ASSERT_LT(v, m.vertices.size());
  }
}

TEST(ParticleSurface, LatticeBallGivesClosedOutwardSphere) {
  const double R = 8 * kL0;
  const Vec3 centre(0.31 * kL0, -0.17 * kL0, 0.23 * kL0);  // off the voxel grid
  const auto x = lattice_ball(centre, R);
  ParticleSurface surface(SurfaceSettings{}, kL0);
  const SurfaceMesh m = surface.build(x);
  ASSERT_GT(m.triangles.size(), 1000u);
  expect_closed(m);

  double mean = 0.0, lo = 1e9, hi = -1e9;
  for (const auto& v : m.vertices) {
    const double r = (v - centre).norm();
    mean += r;
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  mean /= double(m.vertices.size());
  EXPECT_LE(std::max(R - lo, hi - R), 0.6 * kL0)
      << "vertex distances " << lo / kL0 << " .. " << hi / kL0 << " l0, R = " << R / kL0;
  EXPECT_NEAR(mean, R, 0.1 * kL0);

  std::size_t inward = 0;
  for (const auto& t : m.triangles) {
    const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    if ((b - a).cross(c - a).dot((a + b + c) / 3.0 - centre) <= 0.0) ++inward;
  }
  EXPECT_EQ(inward, 0u) << "triangles whose normal points into the ball";

  const double volume = m.enclosed_volume();
  const double ball = 4.0 / 3.0 * kPi * R * R * R;
  const double particles = double(x.size()) * kL0 * kL0 * kL0;
  EXPECT_NEAR(volume / ball, 1.0, 0.03) << "mesh " << volume << " m^3, ball " << ball;
  EXPECT_NEAR(volume / particles, 1.0, 0.03) << "N l0^3 = " << particles;
  EXPECT_EQ(surface.stats().builds, 1);
  EXPECT_EQ(surface.stats().triangles, m.triangles.size());
  EXPECT_GT(surface.stats().seconds, 0.0);
}

TEST(ParticleSurface, LatticeBoxFacesLieHalfASpacingOut) {
  std::vector<Vec3> x;
  const int n = 6;  // 13 x 13 x 13 particles, centres from -6 l0 to 6 l0
  const Vec3 origin(0.21 * kL0, 0.37 * kL0, -0.11 * kL0);
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      for (int k = -n; k <= n; ++k) x.push_back(origin + Vec3(i, j, k) * kL0);
    }
  }
  ParticleSurface surface(SurfaceSettings{}, kL0);
  const SurfaceMesh m = surface.build(x);
  expect_closed(m);
  Vec3 lo = Vec3::Constant(1e9), hi = -lo;
  for (const auto& v : m.vertices) {
    lo = lo.cwiseMin(v - origin);
    hi = hi.cwiseMax(v - origin);
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(hi[a], (n + 0.5) * kL0, 0.05 * kL0) << "axis " << a;
    EXPECT_NEAR(lo[a], -(n + 0.5) * kL0, 0.05 * kL0) << "axis " << a;
  }
}

TEST(ParticleSurface, TwoDimensionalDiscGivesThinClosedSlab) {
  std::vector<Vec3> x;
  for (const auto& p : lattice_ball(Vec3::Zero(), 10 * kL0)) {
    if (p.z() == 0.0) x.push_back(p);
  }
  ParticleSurface surface(SurfaceSettings{}, kL0);
  const SurfaceMesh m = surface.build(x);
  ASSERT_FALSE(m.empty());
  expect_closed(m);
  double zmax = 0.0;
  for (const auto& v : m.vertices) zmax = std::max(zmax, std::abs(v.z()));
  EXPECT_GE(zmax, 0.28 * kL0);
  EXPECT_LE(zmax, 0.57 * kL0);
  EXPECT_GT(m.enclosed_volume(), 0.0);
}

TEST(ParticleSurface, NoParticlesGiveAnEmptyMesh) {
  ParticleSurface surface(SurfaceSettings{}, kL0);
  const SurfaceMesh m = surface.build(std::vector<Vec3>{});
  EXPECT_TRUE(m.empty());
  EXPECT_TRUE(m.vertices.empty());
  EXPECT_EQ(m.enclosed_volume(), 0.0);
  // Non-finite positions are left out, not rasterised.
  const double nan = std::nan("");
  EXPECT_TRUE(surface.build(std::vector<Vec3>{Vec3(nan, 0, 0)}).empty());
  EXPECT_EQ(surface.stats().builds, 2);
}

TEST(ParticleSurface, BadSettingsAreRefused) {
  const auto refused = [](auto change) {
    SurfaceSettings s;
    change(s);
    EXPECT_FALSE(ParticleSurface::check(s).empty());
    EXPECT_THROW(ParticleSurface(s, kL0), std::invalid_argument);
  };
  refused([](SurfaceSettings& s) { s.voxel_size = 0.0; });
  refused([](SurfaceSettings& s) { s.radius = 0.7; });  // 1.4 voxels: OpenVDB would skip them
  refused([](SurfaceSettings& s) { s.smoothing = -1; });
  refused([](SurfaceSettings& s) { s.offset = 1.5; });  // outside the narrow band
  refused([](SurfaceSettings& s) { s.adaptivity = 2.0; });
  EXPECT_EQ(ParticleSurface::check(SurfaceSettings{}), "");
}

// ---- through the scene and SimulationRun ---------------------------------------------------

const char* kTank = R"(name: surface_tank
dimension: 3
spacing: 0.05
time_step: {mode: fixed, dt: 0.001}
materials:
  water: {behaviour: fluid, density: 1000.0}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0, 0.0], max: [0.3, 0.3, 0.2]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0, 0.0], max: [0.3, 0.3, 0.3],
     fill: hollow, open: [+z]}
effects:
  - {type: gravity, g: [0.0, 0.0, -9.81]}
)";

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

// The numbers inside <DataArray ... Name="name" ...> ... </DataArray>.
std::size_t values_in(const std::string& xml, const std::string& name) {
  const auto at = xml.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return 0;
  const auto begin = xml.find('>', at) + 1;
  const auto end = xml.find("</DataArray>", begin);
  std::stringstream in(xml.substr(begin, end - begin));
  std::size_t n = 0;
  std::string word;
  while (in >> word) ++n;
  return n;
}

std::size_t attribute(const std::string& xml, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(xml, m, std::regex(name + "=\"([0-9]+)\""))) return 0;
  return std::stoul(m[1]);
}

std::filesystem::path fresh_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() /
             ("mps_surface_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

RunSummary run_tank(const std::filesystem::path& dir, const std::vector<std::string>& overrides,
                    bool surface_option) {
  Scene scene = load_scene_text(kTank, "surface_tank.yaml", EffectRegistry::builtin(), overrides);
  RunOptions options;
  options.duration = 0.004;
  options.out_dir = dir.string();
  options.surface = surface_option;
  scene.output.frame_interval = 0.002;  // frames at 0, 2 and 4 ms
  SimulationRun run(scene, options);
  return run.run();
}

TEST(ParticleSurface, SimulationRunWritesParsableVtpSeriesWhenAsked) {
  const auto dir = fresh_dir("on");
  const RunSummary s = run_tank(dir, {"output.surface={materials: [water]}"}, false);
  ASSERT_TRUE(s.completed) << s.failure;
  EXPECT_EQ(s.surfaces, 3);
  EXPECT_GT(s.phase.surface, 0.0);
  EXPECT_LT(s.phase.total(), s.wall_time) << "total() is the step's phases only";
  for (int f = 0; f < 3; ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "frames/surface_%05d.vtp", f);
    SCOPED_TRACE(name);
    const std::string xml = read(dir / name);
    ASSERT_NE(xml.find("<VTKFile type=\"PolyData\""), std::string::npos);
    const std::size_t points = attribute(xml, "NumberOfPoints");
    const std::size_t polys = attribute(xml, "NumberOfPolys");
    EXPECT_GT(points, 100u);
    EXPECT_GT(polys, 100u);
    EXPECT_EQ(values_in(xml, "position"), 3 * points);
    EXPECT_EQ(values_in(xml, "connectivity"), 3 * polys);
    EXPECT_EQ(values_in(xml, "offsets"), polys);
    EXPECT_EQ(values_in(xml, "material"), polys);
    EXPECT_NE(xml.find("</VTKFile>"), std::string::npos);
  }
  const std::string pvd = read(dir / "surface.pvd");
  EXPECT_NE(pvd.find("frames/surface_00002.vtp"), std::string::npos) << pvd;
  EXPECT_NE(read(dir / "summary.yaml").find("surfaces_built: 3"), std::string::npos);
  // The same through the run option (mps_run --surface) on a scene that does not ask.
  const auto dir2 = fresh_dir("option");
  const RunSummary o = run_tank(dir2, {}, true);
  EXPECT_EQ(o.surfaces, 3);
  EXPECT_TRUE(std::filesystem::exists(dir2 / "frames/surface_00000.vtp"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(dir2);
}

TEST(ParticleSurface, NothingIsBuiltWhenNobodyAsks) {
  const auto dir = fresh_dir("off");
  const RunSummary s = run_tank(dir, {}, false);
  ASSERT_TRUE(s.completed) << s.failure;
  EXPECT_EQ(s.surfaces, 0);
  EXPECT_EQ(s.phase.surface, 0.0);
  EXPECT_TRUE(std::filesystem::exists(dir / "frames/frame_00000.vtu"));
  for (const auto& f : std::filesystem::recursive_directory_iterator(dir)) {
    EXPECT_NE(f.path().extension(), ".vtp") << f.path();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "surface.pvd"));
  EXPECT_NE(read(dir / "summary.yaml").find("surface: 0}"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(ParticleSurface, SceneKeysAndDefaults) {
  const auto registry = EffectRegistry::builtin();
  const Scene plain = load_scene_text(kTank, "t.yaml", registry);
  EXPECT_FALSE(plain.output.surface.enabled);
  EXPECT_EQ(plain.output.surface.materials, std::vector<std::string>{"water"});  // the fluids
  const Scene on = load_scene_text(kTank, "t.yaml", registry, {"output.surface=true"});
  EXPECT_TRUE(on.output.surface.enabled);
  const Scene both = load_scene_text(
      kTank, "t.yaml", registry,
      {"output.surface={enabled: false, materials: [water, tank], smoothing: 1, offset: 0.3}"});
  EXPECT_FALSE(both.output.surface.enabled);
  EXPECT_EQ(both.output.surface.materials, (std::vector<std::string>{"water", "tank"}));
  EXPECT_EQ(both.output.surface.smoothing, 1);
  EXPECT_DOUBLE_EQ(both.output.surface.offset, 0.3);
  const auto error = [&](const std::string& set) -> std::string {
    try {
      load_scene_text(kTank, "t.yaml", registry, {set});
    } catch (const SceneError& e) {
      return e.what();
    }
    return "no error";
  };
  // Errors name the key (and, for a value given with --set, say so instead of a line).
  EXPECT_EQ(error("output.surface={materials: [blod]}"),
            "t.yaml (--set): output.surface.materials: unknown material 'blod' (materials: water, "
            "tank)");
  EXPECT_EQ(error("output.surface={radius: 0.5}")
                .rfind("t.yaml (--set): output.surface.radius: must be >= 1.5 voxel sizes", 0),
            0u);
  EXPECT_EQ(error("output.surface={smoth: 2}")
                .rfind("t.yaml (--set): output.surface.smoth: unknown key", 0),
            0u);
  EXPECT_EQ(
      error("output.surface={offset: 2.0}").rfind("t.yaml (--set): output.surface.offset:", 0), 0u);
  EXPECT_EQ(error("output.surface=maybe")
                .rfind("t.yaml (--set): output.surface: expected true or false", 0),
            0u);
  EXPECT_EQ(
      error("output.surface={materials: []}").rfind("t.yaml (--set): output.surface.materials:", 0),
      0u);
}

}  // namespace
}  // namespace mps
