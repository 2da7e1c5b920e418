#include "scene_particles.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <unordered_set>
#include <vector>

#include "body_reader.hpp"
#include "geometry_cache.hpp"
#include "mps_sim/scene/scene_keys.hpp"
#include "shape_reader.hpp"
#include "tool_reader.hpp"

namespace mps {

namespace {

// The volume of the box [lo, hi] (an area in 2D): a bound on what a body or tool fills.
double box_volume(const Vec3& lo, const Vec3& hi, int d) {
  double v = 1.0;
  for (int a = 0; a < d; ++a) v *= std::max(0.0, hi[a] - lo[a]);
  return v;
}

double available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (meminfo >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024.0;
  }
  return 8.0 * (1ULL << 30);
}

}  // namespace

double estimated_bytes(std::size_t particles, int dimension, double largest_radius) {
  // Neighbours within the search radius (an index and a distance each, plus scratch), about one
  // PPE entry (value + index) per neighbour, and the per-particle arrays twice (state + rollback
  // copy). Calibrated on mps_bench's measured peaks, kept on the high side so the refusal errs
  // towards safety.
  const double kPi = 3.14159265358979;
  const double neigh = dimension == 2 ? kPi * largest_radius * largest_radius
                                      : 4.0 / 3.0 * kPi * std::pow(largest_radius, 3);
  return static_cast<double>(particles) * (neigh * 32.0 + 1000.0);
}

void add_bodies_and_tools(const ParamReader& r, World& w, double neighbor_skin,
                          const LoadOptions& options) {
  const int d = w.dimension();
  std::vector<BodySpec> bodies;
  const auto body_readers = r.sequence("bodies");
  if (body_readers.empty()) r.fail("bodies", "at least one body is needed");
  const auto tool_readers = r.sequence("tools");
  double limit = 0.8 * available_memory_bytes();
  if (r.has("limits")) {
    const ParamReader lp = r.child("limits");
    LimitsKeys limits;
    limits_keys().read(lp, limits);
    if (lp.has("max_memory_gb")) limit = limits.max_memory_gb * (1ULL << 30);
  }
  double estimate = 0.0;    // lattice points the bodies and tools may take
  double level_sets = 0.0;  // bytes of the geometry files' level sets
  const auto check_memory = [&](double particles) {
    const double need = estimated_bytes(static_cast<std::size_t>(std::min(particles, 1e15)), d,
                                        w.radii.largest() + neighbor_skin) +
                        level_sets;
    if (need > limit) {
      std::ostringstream msg;
      msg.precision(3);
      msg << "scene too large: about " << particles << " particles need an estimated "
          << need / (1ULL << 30) << " GiB, more than the " << limit / (1ULL << 30)
          << " GiB allowed (available memory or limits.max_memory_gb)";
      r.fail("spacing", msg.str());
    }
  };
  // Geometry files (shape: image / mesh): the band each is needed over, from every user first;
  // each conversion is checked against the memory limit before it is done.
  GeometryCache geometry(w.spacing);
  geometry.set_budget([&](double lattice_points, double bytes) {
    level_sets += bytes;
    check_memory(estimate + lattice_points);
  });
  std::vector<BodyKeys> body_keys_read;
  for (const auto& br : body_readers) {
    body_keys_read.push_back(read_keys(br, body_keys(), d));
    const BodyKeys& k = body_keys_read.back();
    if (k.active) geometry.note(br, k.shape, body_band(k, w.spacing));
  }
  std::vector<ToolKeys> tool_keys_read;
  for (const auto& tp : tool_readers) {
    tool_keys_read.push_back(read_keys(tp, tool_keys(), d));
    const ToolKeys& k = tool_keys_read.back();
    if (!tp.has("urdf")) geometry.note(tp, k.shape, tool_band(k, w.spacing));
  }
  for (std::size_t k = 0; k < body_readers.size(); ++k) {
    // active: false drops a body (a scene variant, e.g. --set bodies[1].active=false).
    if (!body_keys_read[k].active) continue;
    bodies.push_back(read_body(body_readers[k], body_keys_read[k], w, geometry));
    estimate += box_volume(bodies.back().lo, bodies.back().hi, d) / std::pow(w.spacing, d);
  }
  std::vector<std::unique_ptr<Shape>> tool_shapes;
  for (std::size_t k = 0; k < tool_readers.size(); ++k) {  // tools fill their shape's lattice too
    tool_shapes.push_back(tool_shape(tool_readers[k], tool_keys_read[k], d, options, geometry));
    Vec3 lo, hi;
    tool_shapes.back()->bounds(lo, hi);
    estimate += box_volume(lo, hi, d) / std::pow(w.spacing, d);
  }
  check_memory(estimate);
  std::unordered_set<LatticeKey, LatticeHash> taken;
  w.particles.add_scalar_field(kWallDistance, 0.0);
  for (std::size_t k = 0; k < bodies.size(); ++k) fill_body(bodies[k], w, taken);
  for (std::size_t k = 0; k < tool_readers.size(); ++k) {
    read_tool(tool_readers[k], tool_keys_read[k], w, *tool_shapes[k]);
  }
  w.particles.add_vector_field(kInitialPosition) = w.particles.position;
  if (w.count(ParticleKind::Fluid) + w.count(ParticleKind::Solid) == 0) {
    r.fail("bodies", "the scene has no fluid or elastic solid particles");
  }
}

}  // namespace mps
