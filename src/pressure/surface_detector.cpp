#include "mps_sim/pressure/surface_detector.hpp"

#include <cmath>
#include <stdexcept>

#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/mps/reference_density.hpp"

namespace mps {

void NumberDensitySurface::detect(World& world, const NeighborSearch& neighbors) const {
  (void)neighbors;
  auto& p = world.particles;
  const double threshold = beta_ * world.reference.n0_number_density;
  const auto n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    p.on_surface[i] = (p.kind[i] != ParticleKind::Dummy && p.number_density[i] < threshold) ? 1 : 0;
  }
}

OccupancySurface::OccupancySurface(const World& world, double threshold)
    : threshold_(threshold),
      re_(world.radii.largest() * world.spacing),
      k0_(smooth_weight_lattice_sum(world.dimension(), world.spacing, re_)) {}

void OccupancySurface::detect(World& world, const NeighborSearch& neighbors) const {
  auto& p = world.particles;
  const auto n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    if (p.kind[i] == ParticleKind::Dummy) {
      p.on_surface[i] = 0;
      continue;
    }
    double occupied = 0.0;
    for (const Index* jp = neighbors.begin(i); jp != neighbors.end(i); ++jp) {
      occupied +=
          smooth_weight(world.domain.displacement(p.position[i], p.position[*jp]).norm(), re_);
    }
    p.on_surface[i] = occupied < threshold_ * k0_ ? 1 : 0;
  }
}

std::unique_ptr<SurfaceDetector> make_surface_detector(const PressureSettings& settings,
                                                       const World& world) {
  if (settings.surface_detector == PressureSettings::Detector::Occupancy) {
    return std::make_unique<OccupancySurface>(world, settings.surface_occupancy);
  }
  return std::make_unique<NumberDensitySurface>(settings.surface_threshold);
}

}  // namespace mps
