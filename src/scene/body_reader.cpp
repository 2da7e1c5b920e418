#include "body_reader.hpp"

#include <cmath>
#include <random>

#include "shape_reader.hpp"

namespace mps {

namespace {

// A displacement of at most `jitter` l0 per axis, uniform, from the lattice point and the seed
// alone (the same scene gives the same particles; another seed, another random set of the same
// statistics). It breaks the lattice's mirror symmetries: a box pulled apart symmetrically has no
// particle on its middle plane, and none can ever cross it.
Vec3 lattice_jitter(const LatticeKey& key, double jitter, std::uint64_t seed, int d) {
  std::mt19937_64 rng(LatticeHash()(key) ^ 0x9e3779b97f4a7c15ULL ^ (seed * 0xbf58476d1ce4e5b9ULL));
  std::uniform_real_distribution<double> u(-jitter, jitter);
  Vec3 dx = Vec3::Zero();
  for (int a = 0; a < d; ++a) dx[a] = u(rng);
  return dx;
}

}  // namespace

GeometryBand body_band(const BodyKeys& k, double l0) {
  return geometry_band(k.shape.offset, k.layers, k.dummy_layers, k.thickness, l0);
}

BodySpec read_body(const ParamReader& p, const BodyKeys& k, const World& w,
                   GeometryCache& geometry) {
  const int d = w.dimension();
  BodySpec b;
  const std::string mat = p.text("material");
  b.material = w.material_index(mat);
  if (b.material < 0) p.fail("material", "unknown material '" + mat + "'");
  b.wall = w.materials[b.material].behaviour == Behaviour::FixedWall;
  b.solid = w.materials[b.material].behaviour == Behaviour::ElasticSolid;
  if (w.materials[b.material].behaviour == Behaviour::KinematicTool) {
    p.fail("material",
           "material '" + mat + "' is a kinematic_tool: list it under tools, not bodies");
  }
  bool tube = false;
  b.shape = make_shape(p, k.shape, d, tube, geometry, body_band(k, w.spacing));
  const Fill fill = k.fill.value_or(tube ? Fill::Hollow : Fill::Filled);
  if (fill == Fill::Block) {
    // A wall body normally lines the outside of its shape; a block fills the shape itself
    // (a clamp, a support): wall particles within `layers` of its surface, dummy deeper.
    if (!b.wall) p.fail("fill", "fill: block is for fixed_wall bodies");
    b.block = true;
  }
  b.hollow = fill == Fill::Hollow;
  if (b.hollow && !b.wall) {
    if (!p.has("thickness")) p.fail("thickness", "missing required key");
    b.thickness = k.thickness;
  }
  b.wall_layers = k.layers;
  b.dummy_layers = k.dummy_layers;
  b.velocity = k.velocity;
  b.jitter = k.jitter;
  if (b.jitter > 0.0 && b.wall) p.fail("jitter", "is for fluid and elastic bodies, not walls");
  b.jitter_seed = static_cast<std::uint64_t>(k.jitter_seed);
  b.shape->bounds(b.lo, b.hi);
  if (b.wall) {
    const double margin = (b.wall_layers + b.dummy_layers) * w.spacing;
    b.lo -= Vec3::Constant(margin);
    b.hi += Vec3::Constant(margin);
  }
  if (d == 2) b.lo.z() = b.hi.z() = 0.0;
  return b;
}

void fill_body(const BodySpec& b, World& w, std::unordered_set<LatticeKey, LatticeHash>& taken) {
  const double l0 = w.spacing;
  const int d = w.dimension();
  std::int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (int a = 0; a < d; ++a) {
    lo[a] = static_cast<std::int64_t>(std::floor(b.lo[a] / l0 - 0.5)) - 1;
    hi[a] = static_cast<std::int64_t>(std::ceil(b.hi[a] / l0 - 0.5)) + 1;
  }
  const double eps = 1e-9 * l0;
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k) {
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
        Vec3 x((i + 0.5) * l0, (j + 0.5) * l0, d == 3 ? (k + 0.5) * l0 : 0.0);
        if (!b.shape->admits(x)) continue;
        const double sd = b.shape->signed_distance(x);
        ParticleKind kind = b.solid ? ParticleKind::Solid : ParticleKind::Fluid;
        if (b.block) {
          if (sd >= -eps) continue;
          kind = -sd < b.wall_layers * l0 ? ParticleKind::Wall : ParticleKind::Dummy;
        } else if (b.wall) {
          if (sd <= eps) continue;
          if (sd < b.wall_layers * l0) {
            kind = ParticleKind::Wall;
          } else if (sd < (b.wall_layers + b.dummy_layers) * l0) {
            kind = ParticleKind::Dummy;
          } else {
            continue;
          }
        } else {
          if (sd >= -eps) continue;
          if (b.hollow && sd < -b.thickness) continue;
        }
        if (!taken.insert({i, j, k}).second) continue;
        if (b.jitter > 0.0) x += l0 * lattice_jitter({i, j, k}, b.jitter, b.jitter_seed, d);
        const Index idx = w.particles.add(x, kind, b.material);
        w.particles.velocity[idx] = b.wall ? w.materials[b.material].wall_velocity : b.velocity;
        if (b.wall) w.particles.scalar_field(kWallDistance)[idx] = std::abs(sd);
      }
    }
  }
}

}  // namespace mps
