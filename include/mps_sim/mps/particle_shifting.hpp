#pragma once
// Fickian particle shifting (Xu, Stansby & Laurence 2009; Lind, Xu, Stansby & Rogers 2012, JCP
// 231: "Incompressible SPH for free-surface flows: a generalised diffusion-based algorithm"),
// with the concentration gradient in MPS form (Eq. 19 with C_i + C_j; cf. Khayyer, Gotoh &
// Shimizu 2017 for particle shifting in MPS):
//   grad C_i = d/n0 sum_j (C_i + C_j) r_ij / |r_ij|^2 w(r_ij),  C = 1,  r_ij = x_j - x_i,
//   dr_i     = -A l0^2 grad C_i                                   (Lind et al. 2012),
// capped at max_shift l0. On a perfect lattice grad C = 0 (the sum is odd), so nothing moves; a
// particle displaced by e from its lattice point has |grad C| of order e / l0^2 and moves back by
// a fraction of e per step (A = 0.3 overshot: the spinnability scene blew up at 28 ms). Free
// surface (Lind et al. 2012): a particle on the surface, or with a surface neighbour, shifts only
// tangentially, dr <- (I - n n^T) dr with n = grad C / |grad C|, so the surface neither swells nor
// peels. The carried fields follow the particle by a first-order Taylor step (Lind et al. 2012):
// phi_i' = phi_i + dr_i . grad phi_i, with the renormalised gradient (the corrective
// matrix of Khayyer & Gotoh 2011, exact for linear fields on any particle arrangement) over the
// particle's own fluid's neighbours: the velocity and the listed scalar fields (the polymer
// stress / log conformation).
// Opt-in: the scene key `shifting` (default method none: nothing moves).
#include <string>
#include <vector>

#include "mps_sim/core/types.hpp"
#include "mps_sim/mps/neighbor_search.hpp"

namespace mps {

struct World;

struct ShiftingSettings {
  enum class Method { None, Fickian };
  Method method = Method::None;
  double coefficient = 0.1;  // A in dr = -A l0^2 grad C
  double max_shift = 0.1;    // cap of |dr| per step, in l0
  bool free_surface = true;  // tangential shift only on and next to the free surface
  // Scalar fields corrected by the Taylor step (those the particles have; the velocity always).
  // With fields_from_effects (no `fields` key in the scene) the Stepper sets them to the
  // effects' own state (Effect::carried_fields).
  std::vector<std::string> fields;
  bool fields_from_effects = true;
  bool enabled() const { return method != Method::None; }
};

class ParticleShifting {
 public:
  explicit ParticleShifting(ShiftingSettings settings) : settings_(std::move(settings)) {}

  // Shifts the fluid particles and corrects their velocity and fields; uses the lists as they
  // are (all pairs within the gradient radius) and the free-surface flags of this step.
  void shift(World& world, const NeighborSearch& neighbors);

  const ShiftingSettings& settings() const { return settings_; }
  // This call's shifts (zero for particles that do not move), for tests and diagnostics.
  const std::vector<Vec3>& last_shift() const { return shift_; }

 private:
  void compute_shifts(const World& world, const NeighborSearch& neighbors);
  void compute_taylor_directions(const World& world, const NeighborSearch& neighbors);
  // The Taylor step of the velocity and the carried fields (one pass over the neighbours).
  void taylor_step(World& world, const NeighborSearch& neighbors);

  ShiftingSettings settings_;
  std::vector<Vec3> shift_;      // dr_i
  std::vector<Vec3> direction_;  // v_i = M_i^-1 dr_i, M_i = sum_j w r r^T / r^2 (renormalised)
  std::vector<std::vector<double>*> carried_;  // this step's carried scalar fields
  std::vector<double> scalar_delta_;  // scratch: dr . grad phi, particle-major (n x fields)
  std::vector<Vec3> vector_delta_;    // scratch: (grad u) dr
};

}  // namespace mps
