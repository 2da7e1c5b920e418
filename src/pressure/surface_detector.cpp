#include "mps_sim/pressure/surface_detector.hpp"

namespace mps {

void NumberDensitySurface::detect(World& world) const {
  auto& p = world.particles;
  const double threshold = beta_ * world.reference.n0_number_density;
  const auto n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    p.on_surface[i] = (p.kind[i] != ParticleKind::Dummy && p.number_density[i] < threshold) ? 1 : 0;
  }
}

}  // namespace mps
