#include "mps_sim/mps/reference_density.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/kernel.hpp"

namespace mps {

ReferenceDensity reference_density(int dimension, double spacing, const KernelRadii& radii) {
  if (dimension != 2 && dimension != 3) throw std::invalid_argument("dimension must be 2 or 3");
  if (spacing <= 0.0) throw std::invalid_argument("spacing must be positive");
  const double re_n = radii.number_density * spacing;
  const double re_g = radii.gradient * spacing;
  const double re_l = radii.laplacian * spacing;
  const int reach = static_cast<int>(std::ceil(radii.largest())) + 1;
  const int kz = dimension == 3 ? reach : 0;
  ReferenceDensity ref;
  double lambda_num = 0.0;
  for (int ix = -reach; ix <= reach; ++ix) {
    for (int iy = -reach; iy <= reach; ++iy) {
      for (int iz = -kz; iz <= kz; ++iz) {
        if (ix == 0 && iy == 0 && iz == 0) continue;
        const double r = spacing * std::sqrt(double(ix * ix + iy * iy + iz * iz));
        ref.n0_number_density += weight(r, re_n);
        ref.n0_gradient += weight(r, re_g);
        const double wl = weight(r, re_l);
        ref.n0_laplacian += wl;
        lambda_num += r * r * wl;
      }
    }
  }
  ref.lambda = lambda_num / ref.n0_laplacian;
  return ref;
}

double smooth_weight_lattice_sum(int dimension, double spacing, double re) {
  const int reach = static_cast<int>(std::ceil(re / spacing));
  const int kz = dimension == 3 ? reach : 0;
  double sum = 0.0;
  for (int ix = -reach; ix <= reach; ++ix) {
    for (int iy = -reach; iy <= reach; ++iy) {
      for (int iz = -kz; iz <= kz; ++iz) {
        if (ix == 0 && iy == 0 && iz == 0) continue;
        sum += smooth_weight(spacing * std::sqrt(double(ix * ix + iy * iy + iz * iz)), re);
      }
    }
  }
  return sum;
}

void update_reference_density(World& world) {
  world.reference = reference_density(world.dimension(), world.spacing, world.radii);
}

}  // namespace mps
