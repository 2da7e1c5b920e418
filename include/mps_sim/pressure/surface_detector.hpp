#pragma once
// Free-surface detection behind a small interface (as MPS-Basic): the default marks particles whose
// temporary number density is below beta n0 (Fig. 2, beta = 0.97).
#include <memory>
#include <vector>

#include "mps_sim/sim/world.hpp"

namespace mps {

class SurfaceDetector {
 public:
  virtual ~SurfaceDetector() = default;
  // Sets world.particles.on_surface from world.particles.number_density.
  virtual void detect(World& world) const = 0;
};

class NumberDensitySurface : public SurfaceDetector {
 public:
  explicit NumberDensitySurface(double beta) : beta_(beta) {}
  void detect(World& world) const override;

 private:
  double beta_;
};

}  // namespace mps
