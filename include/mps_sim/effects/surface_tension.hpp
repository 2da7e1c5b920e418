#pragma once
// Surface tension, gamma kappa delta n (section 4 of the chapter, Eq. 29), on a smoothed colour
// function (Brackbill, Kothe & Zemach 1992; the particle form of Morris 2000):
//  - colour: c_j = 1 for particles of the liquid, 0 for the other phase (air particles) and for
//    the empty space beyond a free surface; walls and tools take `wall_colour` (default 1, so
//    that a wall is not seen as a surface);
//  - the surface-tension density (Eq. 30-31), smoothed: cbar_i = sum_j c_j K(r_ij) / K0 with a
//    smooth weight K of radius re_st (Wendland C2) instead of the step weight;
//  - the normal from its gradient, n_i = grad cbar_i = sum_j c_j grad K_ij / K0 (into the
//    liquid), which counts every neighbour: the other phase's particles as well as the liquid's
//    (the chapter's point), the empty space as colour 0;
//  - the curvature kappa_i = -div(n / |n|), from the corrected gradient of n / |n| over the
//    neighbours whose normal is defined (|n| above a tenth of its peak on a flat surface);
//  - where the liquid meets the empty space (a free surface, whose particles the pressure
//    equation holds at a prescribed pressure), Eq. 29 integrated across the surface: the
//    pressure there is Laplace's, p = gamma kappa (held on the surface particles, kappa taken
//    at the surface l0/2 outside them). A force gamma kappa delta n on the surface layer
//    instead would act on particles whose pressure is held at 0: measured, only 42-75 % of
//    gamma kappa reached the inside of a drop;
//  - where the liquid meets another fluid's particles (air), the force per volume
//    gamma kappa delta n on the particles of both sides, with delta n = (the other side's part
//    of n) / 2s, s being the integral of |n| across a flat surface of the scene's lattice
//    (computed at construction), so that the force per area is gamma kappa; each side gets it in
//    proportion to its density, so that both accelerate alike (Brackbill's density scaling).
// Departure from the chapter: its step-weight density of integer neighbour counts (Eq. 30-31,
// after Nomura et al. 2001) was implemented and measured first. On a drop of radius 10 l0 the
// curvature came out between -240 and 770 1/m around 1/R = 200 1/m, and the drop grew eight
// lobes at the lattice's axes and diagonals and broke up within 0.1 s. A smooth weight over a
// wider radius gives a curvature that is smooth along the surface.
// The Laplace pressure is the surface value of a capillary pressure that the Stepper solves for
// apart (kCapillaryPressure, PressureProjection) and applies with the plain
// gradient, so that it works with the stabilised gradient of the pressure of Fig. 2. Scenes with
// surface tension should use the occupancy surface detector (pressure.surface_detector): an
// interior particle marked as surface would be held at a stale Laplace pressure.
// Scene keys: docs/scene-reference.md, `type: surface_tension`.
// Time step: Brackbill's capillary limit dt <= sqrt(rho_avg l0^3 / (2 pi gamma)).
#include <memory>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/pressure/capillary_pressure.hpp"

namespace mps {

class SurfaceTension : public Effect {
 public:
  struct Settings {
    double coefficient = 0.0;  // gamma (N/m)
    double radius = 3.1;       // re_st, in l0
    double wall_colour = 1.0;  // colour of wall and tool particles
    std::vector<char> liquid;  // per material: carries the force, colour 1
  };

  // Field of the Laplace pressure a free-surface particle stands at (Pa): the prescribed surface
  // pressure of the capillary pressure (pressure/capillary_pressure.hpp).
  static constexpr const char* kSurfacePressure = "surface_pressure";

  SurfaceTension(World& world, Settings settings);

  std::string name() const override { return "surface_tension"; }
  void add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) override;
  TimeStepLimit time_step_limit(const World& world) const override;
  std::vector<std::string> surface_pressure_fields() const override { return {kSurfacePressure}; }

 private:
  // The smooth weight K(r) and dK/dr (Wendland C2 with support re_st).
  double kernel(double r) const;
  double kernel_slope(double r) const;
  double colour(const Particles& p, Index j) const;
  double interface_curvature(double kappa, int d) const;
  bool is_liquid(const Particles& p, Index i) const {
    return p.kind[i] == ParticleKind::Fluid && settings_.liquid[p.material[i]];
  }
  // Fields "surface_normal" (n = grad cbar, 1/m) and "curvature" (kappa, 1/m; 0 where n is
  // undefined), recomputed each step.
  void compute_normals(const EffectContext& ctx);
  void compute_curvature(const EffectContext& ctx);

  Settings settings_;
  double l0_, re_;
  double k0_ = 1.0;                 // sum_j K(r_ij) over a full lattice
  double peak_normal_ = 1.0;        // the largest |n| across a flat surface (1/m)
  double surface_integral_ = 1.0;   // s: integral of |n| across a flat lattice surface, liquid side
  double interface_density_ = 1.0;  // (rho_liquid + rho_other) / 2
  std::vector<Vec3> interface_normal_;  // the other phase's part of n, this step
};

}  // namespace mps
