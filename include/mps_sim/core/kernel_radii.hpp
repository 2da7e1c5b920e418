#pragma once
// The radii of influence of the MPS operators and the reference values they are normalised by
// (Eq. 18, 22). The values come from mps/reference_density.hpp (a full lattice at the spacing).
#include <algorithm>

namespace mps {

// Radii of influence in units of the particle spacing l0.
struct KernelRadii {
  double number_density = 2.1;  // n_i, free surface, PPE source term
  double gradient = 2.1;        // pressure gradient, Eq. 19
  double laplacian = 3.1;       // viscosity and PPE, Eq. 21
  double largest() const { return std::max({number_density, gradient, laplacian}); }
};

struct ReferenceDensity {
  double n0_number_density = 0.0;  // n0 with the number-density radius
  double n0_gradient = 0.0;        // n0 with the gradient radius
  double n0_laplacian = 0.0;       // n0 with the Laplacian radius
  double lambda = 0.0;             // Eq. 22 with the Laplacian radius (in m^2)
};

}  // namespace mps
