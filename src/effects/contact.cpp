#include "mps_sim/effects/contact.hpp"

#include <algorithm>
#include <cmath>

namespace mps {

Contact::Contact(const World& world, const Settings& settings)
    : stiffness_(settings.stiffness),
      distance_(settings.distance * world.spacing),
      pushes_(settings.bodies),
      pushes_fluid_(false) {
  for (std::size_t m = 0; m < pushes_.size(); ++m) {
    pushes_fluid_ =
        pushes_fluid_ || (pushes_[m] && world.materials[m].behaviour == Behaviour::Fluid);
  }
}

void Contact::find_candidates(const World& world, const NeighborSearch& neighbors,
                              ParticleKind kind) {
  // Pairs that can come into reach within this step: closer than the contact distance plus l0
  // (in a step nothing moves more than a fraction of l0: Courant number and the tools' speed).
  const auto& p = world.particles;
  const auto& tool_index = p.scalar_field(ToolSet::kToolIndex);
  const double reach = distance_ + world.spacing;
  candidates_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != kind || !pushes_[p.material[i]]) continue;
    const auto ii = static_cast<Index>(i);
    for (const Index* jp = neighbors.begin(ii); jp != neighbors.end(ii); ++jp) {
      const int k = static_cast<int>(tool_index[*jp]);
      if (k < 0) continue;
      if (world.domain.displacement(p.position[*jp], p.position[i]).squaredNorm() < reach * reach) {
        candidates_.push_back({ii, *jp, k});
      }
    }
  }
}

Vec3 Contact::spring_force(const Vec3& r) const {
  const double dist = r.norm();  // r = x_i - x_t
  if (dist >= distance_ || dist <= 0.0) return Vec3::Zero();
  return stiffness_ * (distance_ - dist) / dist * r;  // Eq. 43 (penalty form)
}

void Contact::push(World& world, double share, std::vector<Vec3>& acc) {
  auto& p = world.particles;
  const std::size_t tools = world.tools.size();
  const double volume = std::pow(world.spacing, world.dimension());
  force_.assign(tools, Vec3::Zero());
  torque_.assign(tools, Vec3::Zero());
  for (const Candidate& c : candidates_) {
    const Vec3 f =
        spring_force(world.domain.displacement(p.position[c.tool_particle], p.position[c.body]));
    if (f.isZero(0.0)) continue;
    acc[c.body] += f / (world.materials[p.material[c.body]].density * volume);
    force_[c.tool] -= f;
    torque_[c.tool] -=
        (p.position[c.tool_particle] - world.tools.tool(c.tool).pose.position).cross(f);
  }
  for (std::size_t k = 0; k < tools; ++k) {
    world.tools.add_contact_reaction(static_cast<int>(k), share * force_[k], share * torque_[k]);
  }
}

void Contact::add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) {
  if (ctx.world.tools.size() == 0 || !pushes_fluid_) return;
  find_candidates(ctx.world, ctx.ops.neighbors(), ParticleKind::Fluid);
  push(ctx.world, 1.0, acc);
}

void Contact::add_solid_acceleration(const SolidContext& ctx, std::vector<Vec3>& acc) {
  if (ctx.world.tools.size() == 0) return;
  if (ctx.substep == 0) find_candidates(ctx.world, ctx.neighbors, ParticleKind::Solid);
  push(ctx.world, ctx.dt / ctx.step_dt, acc);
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

double Contact::fastest_tool_particle(const World& world) const {
  const auto& p = world.particles;
  const auto& tool_index = p.scalar_field(ToolSet::kToolIndex);
  double fastest = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (tool_index[i] >= 0.0) fastest = std::max(fastest, p.velocity[i].norm());
  }
  return fastest;
}

std::string Contact::begin_implicit_step(const World& world, const NeighborSearch& neighbors,
                                         double h, const std::vector<double>& id_of_particle) {
  implicit_pairs_.clear();
  if (world.tools.size() == 0) return "";
  const double travel = h * fastest_tool_particle(world);
  if (travel > 0.5 * distance_) {
    return "a tool moves " + std::to_string(travel) +
           " m in the step, more than half the contact "
           "distance (" +
           std::to_string(distance_) + " m) that an implicit step can resolve";
  }
  find_candidates(world, neighbors, ParticleKind::Solid);
  const auto& p = world.particles;
  for (const Candidate& c : candidates_) {
    const double id = id_of_particle[c.body];
    if (id < 0.0) continue;
    const Vec3& xt = p.position[c.tool_particle];
    implicit_pairs_.push_back({static_cast<Index>(id), xt + h * p.velocity[c.tool_particle],
                               xt - world.tools.tool(c.tool).pose.position, c.tool});
  }
  return "";
}

double Contact::potential(const World& world, const std::vector<Vec3>& x,
                          std::vector<Vec3>& gradient) const {
  double energy = 0.0;
  for (const ImplicitPair& c : implicit_pairs_) {
    const Vec3 r = world.domain.displacement(c.tool_end, x[c.body_id]);
    const double dist = r.norm();
    if (dist >= distance_ || dist <= 0.0) continue;
    energy += 0.5 * stiffness_ * (distance_ - dist) * (distance_ - dist);
    gradient[c.body_id] -= stiffness_ * (distance_ - dist) / dist * r;
  }
  return energy;
}

// A spring in reach has the stiffness k along the line between the particles.
void Contact::add_stiffness(const World& world, const std::vector<Vec3>& x,
                            std::vector<double>& stiffness) const {
  for (const ImplicitPair& c : implicit_pairs_) {
    if (world.domain.displacement(c.tool_end, x[c.body_id]).squaredNorm() < distance_ * distance_) {
      stiffness[c.body_id] += stiffness_;
    }
  }
}

void Contact::end_implicit_step(World& world, const std::vector<Vec3>& x) {
  const std::size_t tools = world.tools.size();
  force_.assign(tools, Vec3::Zero());
  torque_.assign(tools, Vec3::Zero());
  for (const ImplicitPair& c : implicit_pairs_) {
    const Vec3 f = spring_force(world.domain.displacement(c.tool_end, x[c.body_id]));
    force_[c.tool] -= f;
    torque_[c.tool] -= c.lever.cross(f);
  }
  for (std::size_t k = 0; k < tools; ++k) {
    world.tools.add_contact_reaction(static_cast<int>(k), force_[k], torque_[k]);
  }
}

TimeStepLimit Contact::implicit_time_step_limit(const World& world) const {
  TimeStepLimit limit;
  limit.reason = "contact_travel";
  if (world.tools.size() == 0) return limit;
  const double fastest = fastest_tool_particle(world);
  if (fastest > 0.0) limit.dt = 0.4 * distance_ / fastest;
  return limit;
}

}  // namespace mps
