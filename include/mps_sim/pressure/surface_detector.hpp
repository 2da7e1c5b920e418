#pragma once
// Free-surface detection behind a small interface (as MPS-Basic), chosen by the scene's
// pressure.surface_detector:
//  - "number_density" (default, Fig. 2): n* < beta n0 (beta = 0.97);
//  - "occupancy": the share of a full neighbourhood that is occupied, o_i = sum_j K(r_ij) / K0
//    with the smooth weight K over the largest kernel radius (every particle counts, of any
//    kind or phase), below a threshold (default 0.8). On a flat surface of the lattice the
//    surface row has o = 0.66 and the row below 0.97 (2D); the number density over 2.1 l0 swings
//    by more than 3 % inside a moving liquid, so that "number_density" marks interior particles
//    as surface now and then (p = 0 holes), which a bubble of light air does not survive.
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/neighbor_search.hpp"
#include "mps_sim/pressure/pressure_settings.hpp"

namespace mps {

class SurfaceDetector {
 public:
  virtual ~SurfaceDetector() = default;
  // Sets world.particles.on_surface (number_density holds n* of this step).
  virtual void detect(World& world, const NeighborSearch& neighbors) const = 0;
};

class NumberDensitySurface : public SurfaceDetector {
 public:
  explicit NumberDensitySurface(double beta) : beta_(beta) {}
  void detect(World& world, const NeighborSearch& neighbors) const override;

 private:
  double beta_;
};

class OccupancySurface : public SurfaceDetector {
 public:
  OccupancySurface(const World& world, double threshold);
  void detect(World& world, const NeighborSearch& neighbors) const override;

 private:
  double threshold_;
  double re_;
  double k0_;  // sum_j K(r_ij) over a full lattice
};

std::unique_ptr<SurfaceDetector> make_surface_detector(const PressureSettings& settings,
                                                       const World& world);

}  // namespace mps
