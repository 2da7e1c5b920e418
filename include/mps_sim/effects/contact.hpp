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
// Stiffness k (`stiffness`, N/m; in 2D per metre of depth, i.e. Pa): by default E l0^(d-2) of the
// stiffest elastic solid, the stiffness of one particle's worth of that solid.
#include <memory>
#include <vector>

#include "mps_sim/effects/effect.hpp"

namespace mps {

class Contact : public Effect {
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

  double stiffness_;
  double distance_;           // m
  std::vector<char> pushes_;  // per material: pushed by tools
  bool pushes_fluid_;         // some listed material is a fluid
  std::vector<Candidate> candidates_;
  std::vector<Vec3> force_, torque_;  // per tool, scratch
};

}  // namespace mps
