#pragma once
// Contact between tools and the bodies they push (Eq. 43). The chapter's Eq. 43 is garbled; this
// is its standard penalty-spring form: a body particle i closer than the contact distance
// d_c (a particle diameter, l0, by default) to a tool particle t is pushed away along the line
// between them,
//
//   F_i = k (d_c - |r_it|) r_it / |r_it|   for |r_it| < d_c,  r_it = x_i - x_t,
//
// and the tool feels -F_i: summed over the tool's particles (force, and torque about the tool
// frame's origin) it is the contact part of the tool's wrench (ToolSet), next to the pressure
// part. The bodies pushed are the `bodies` materials (default: every elastic solid). Elastic
// solids feel the springs in every solid sub-step (they are as stiff as the solid); a fluid
// listed in `bodies` feels them once per fluid step and bounds its step (fluid normally meets
// tools through the pressure equation alone).
//
// An implicit solid (elasticity integrator: implicit) minimises the springs' energy
// k/2 (d_c - |r|)^2 with the tools where they are at the end of the step (SolidPotential). Only
// the end of the step is seen, so a tool must not cross much of a particle in one step: the
// implicit step is limited to tools moving 0.4 d_c a step and fails (rolled back) beyond 0.5 d_c.
//
// Stiffness k (`stiffness`, N/m; in 2D per metre of depth, i.e. Pa): by default E l0^(d-2) of the
// stiffest elastic solid, the stiffness of one particle's worth of that solid.
#include <memory>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/effects/solid_potential.hpp"

namespace mps {

class Contact : public Effect, public SolidPotential {
 public:
  struct Settings {
    double stiffness = 0.0;    // k (N/m; 2D: Pa)
    double distance = 1.0;     // d_c, in l0
    std::vector<char> bodies;  // per material: pushed by the tools
  };
  Contact(const World& world, const Settings& settings);

  std::string name() const override { return "contact"; }
  void add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) override;
  void add_solid_acceleration(const SolidContext& ctx, std::vector<Vec3>& acc) override;
  TimeStepLimit time_step_limit(const World& world) const override;
  TimeStepLimit solid_time_step_limit(const World& world) const override;

  std::string begin_implicit_step(const World& world, const NeighborSearch& neighbors, double h,
                                  const std::vector<double>& id_of_particle) override;
  double potential(const World& world, const std::vector<Vec3>& x,
                   std::vector<Vec3>& gradient) const override;
  void add_stiffness(const World& world, const std::vector<Vec3>& x,
                     std::vector<double>& stiffness) const override;
  void end_implicit_step(World& world, const std::vector<Vec3>& x) override;
  TimeStepLimit implicit_time_step_limit(const World& world) const override;

  double stiffness() const { return stiffness_; }

 private:
  struct Candidate {
    Index body, tool_particle;
    int tool;
  };
  // The body-tool particle pairs that may touch during this step (listed bodies of one kind).
  void find_candidates(const World& world, const NeighborSearch& neighbors, ParticleKind kind);
  // Pushes the candidates' bodies away from the tool particles in reach; the tools' reactions,
  // times `share` (this call's fraction of the fluid step), go to the ToolSet.
  void push(World& world, double share, std::vector<Vec3>& acc);
  TimeStepLimit spring_limit(const World& world, Behaviour behaviour) const;
  // The force on the body of a pair r = x_body - x_tool apart (zero out of reach).
  Vec3 spring_force(const Vec3& r) const;
  double fastest_tool_particle(const World& world) const;  // m/s

  double stiffness_;
  double distance_;           // m
  std::vector<char> pushes_;  // per material: pushed by tools
  bool pushes_fluid_;         // some listed material is a fluid
  std::vector<Candidate> candidates_;
  struct ImplicitPair {
    Index body_id;  // bonded id of the body particle
    Vec3 tool_end;  // the tool particle at the end of the step
    Vec3 lever;     // from the tool frame's origin to the tool particle
    int tool;
  };
  std::vector<ImplicitPair> implicit_pairs_;
  std::vector<Vec3> force_, torque_;  // per tool, scratch
};

}  // namespace mps
