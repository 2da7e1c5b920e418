#pragma once
// An effect that acts on elastic solids through a potential energy (contact, Eq. 43) takes part in
// the implicit solid step (ImplicitSolid) through this interface: the step minimises the sum of
// every such potential with the solid's own energies, so each one gives its energy and gradient
// at trial positions of the bonded ids, not just a force. Effects without one (gravity) act on an
// implicit solid by their add_solid_acceleration, once per step, as a constant external force.
#include <string>
#include <vector>

#include "mps_sim/effects/effect.hpp"

namespace mps {

class SolidPotential {
 public:
  virtual ~SolidPotential() = default;
  // Before the iterations of a step of length h, the world at the start of the step (tools move
  // on to x + h v); id_of_particle is the bonded id of each particle (-1: not a bonded solid).
  // Returns why the step cannot be taken this long (empty if it can): the step is rolled back.
  virtual std::string begin_implicit_step(const World& world, const NeighborSearch& neighbors,
                                          double h, const std::vector<double>& id_of_particle) = 0;
  // The potential at positions x (by bonded id); adds its gradient (N) to gradient.
  virtual double potential(const World& world, const std::vector<Vec3>& x,
                           std::vector<Vec3>& gradient) const = 0;
  // Adds to stiffness[k] a scalar stiffness (N/m) of the potential at x on id k, for the
  // preconditioner (none by default).
  virtual void add_stiffness(const World& world, const std::vector<Vec3>& x,
                             std::vector<double>& stiffness) const {
    (void)world;
    (void)x;
    (void)stiffness;
  }
  // After the step, at its final positions x: reactions on tools and the like.
  virtual void end_implicit_step(World& world, const std::vector<Vec3>& x) = 0;
  // The largest fluid step this potential allows the implicit step (infinite if none).
  virtual TimeStepLimit implicit_time_step_limit(const World& world) const {
    (void)world;
    return {};
  }
};

}  // namespace mps
