#pragma once
// Weight functions of the MPS method.

namespace mps {

// Eq. 17: w(r) = re/r - 1 for 0 < r < re, else 0.
inline double weight(double r, double re) {
  return (r > 0.0 && r < re) ? re / r - 1.0 : 0.0;
}

// Eq. 30: the step weight used by the surface-tension density (1 inside re, else 0).
inline double step_weight(double r, double re) {
  return (r > 0.0 && r < re) ? 1.0 : 0.0;
}

}  // namespace mps
