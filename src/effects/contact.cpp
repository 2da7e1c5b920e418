#include "mps_sim/effects/contact.hpp"

#include <algorithm>
#include <cmath>

namespace mps {

std::unique_ptr<Effect> Contact::create(const ParamReader& params, World& world) {
  params.expect_keys({"type", "stiffness", "distance", "bodies"});
  const int d = world.dimension();
  std::vector<char> pushes(world.materials.size(), 0);
  double stiffest = 0.0;
  for (std::size_t m = 0; m < world.materials.size(); ++m) {
    const Material& mat = world.materials[m];
    if (mat.behaviour != Behaviour::ElasticSolid) continue;
    pushes[m] = 1;
    stiffest = std::max(stiffest, mat.youngs_modulus);
  }
  if (params.has("bodies")) {
    std::fill(pushes.begin(), pushes.end(), 0);
    for (const auto& name : params.names("bodies")) {
      const Index m = world.material_index(name);
      if (m < 0) params.fail("bodies", "unknown material '" + name + "'");
      const Behaviour b = world.materials[m].behaviour;
      if (b != Behaviour::ElasticSolid && b != Behaviour::Fluid) {
        params.fail("bodies", "material '" + name + "' is not a fluid or an elastic solid");
      }
      pushes[m] = 1;
    }
  }
  if (std::none_of(pushes.begin(), pushes.end(), [](char c) { return c != 0; })) {
    params.fail("bodies", "no material for the tools to push (no elastic solid, no bodies list)");
  }
  double k = 0.0;
  if (params.has("stiffness") || stiffest <= 0.0) {
    k = params.positive("stiffness");
  } else {
    k = stiffest * std::pow(world.spacing, d - 2);
  }
  const double distance = params.positive("distance", 1.0) * world.spacing;
  return std::make_unique<Contact>(k, distance, std::move(pushes));
}

void Contact::push(World& world, const NeighborSearch& neighbors, ParticleKind kind, double share,
                   std::vector<Vec3>& acc) {
  auto& p = world.particles;
  const auto n = static_cast<Index>(p.size());
  const auto& tool_index = p.scalar_field(ToolSet::kToolIndex);
  const std::size_t tools = world.tools.size();
  if (tools == 0) return;
  const double volume = std::pow(world.spacing, world.dimension());
  std::vector<Vec3> origin(tools);
  for (std::size_t k = 0; k < tools; ++k)
    origin[k] = world.tools.tool(static_cast<int>(k)).pose.position;
  std::vector<Vec3> force(tools, Vec3::Zero()), torque(tools, Vec3::Zero());
#pragma omp parallel
  {
    std::vector<Vec3> f_local(tools, Vec3::Zero()), t_local(tools, Vec3::Zero());
#pragma omp for schedule(dynamic, 256)
    for (Index i = 0; i < n; ++i) {
      if (p.kind[i] != kind || !pushes_[p.material[i]]) continue;
      Vec3 f_i = Vec3::Zero();
      for (const Index* jp = neighbors.begin(i); jp != neighbors.end(i); ++jp) {
        const Index t = *jp;
        const int k = static_cast<int>(tool_index[t]);
        if (k < 0) continue;
        const Vec3 r = world.domain.displacement(p.position[t], p.position[i]);  // x_i - x_t
        const double dist = r.norm();
        if (dist >= distance_ || dist <= 0.0) continue;
        const Vec3 f = stiffness_ * (distance_ - dist) / dist * r;  // Eq. 43 (penalty form)
        f_i += f;
        f_local[k] -= f;
        t_local[k] -= (p.position[t] - origin[k]).cross(f);
      }
      acc[i] += f_i / (world.materials[p.material[i]].density * volume);
    }
#pragma omp critical
    for (std::size_t k = 0; k < tools; ++k) {
      force[k] += f_local[k];
      torque[k] += t_local[k];
    }
  }
  for (std::size_t k = 0; k < tools; ++k) {
    world.tools.add_contact_reaction(static_cast<int>(k), share * force[k], share * torque[k]);
  }
}

void Contact::add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) {
  push(ctx.world, ctx.ops.neighbors(), ParticleKind::Fluid, 1.0, acc);
}

void Contact::add_solid_acceleration(const SolidContext& ctx, std::vector<Vec3>& acc) {
  push(ctx.world, ctx.neighbors, ParticleKind::Solid, ctx.dt / ctx.step_dt, acc);
}

// A particle of mass m on a spring k oscillates with period 2 pi sqrt(m / k); explicit
// integration resolves it with 0.2 sqrt(m / k) (about 30 steps per period).
TimeStepLimit Contact::spring_limit(const World& world, Behaviour behaviour) const {
  TimeStepLimit limit;
  limit.reason = "contact";
  const double volume = std::pow(world.spacing, world.dimension());
  for (std::size_t m = 0; m < world.materials.size(); ++m) {
    if (!pushes_[m] || world.materials[m].behaviour != behaviour) continue;
    limit.dt =
        std::min(limit.dt, 0.2 * std::sqrt(world.materials[m].density * volume / stiffness_));
  }
  return limit;
}

TimeStepLimit Contact::time_step_limit(const World& world) const {
  return spring_limit(world, Behaviour::Fluid);
}

TimeStepLimit Contact::solid_time_step_limit(const World& world) const {
  return spring_limit(world, Behaviour::ElasticSolid);
}

}  // namespace mps
