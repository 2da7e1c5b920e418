#pragma once
// The simulated box: its bounds and which axes wrap around (periodic boundaries).
#include <array>
#include <cmath>

#include "mps_sim/core/types.hpp"

namespace mps {

struct Domain {
  int dimension = 2;
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
  std::array<bool, 3> periodic{false, false, false};

  double length(int axis) const { return max[axis] - min[axis]; }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }

  // r_j - r_i, with the minimum-image convention on periodic axes.
  Vec3 displacement(const Vec3& xi, const Vec3& xj) const {
    Vec3 d = xj - xi;
    if (any_periodic()) {
      for (int a = 0; a < 3; ++a) {
        if (periodic[a]) d[a] -= length(a) * std::nearbyint(d[a] / length(a));
      }
    }
    return d;
  }

  // Inside the box on every non-periodic axis (periodic axes always are, after wrap()).
  bool contains(const Vec3& x) const {
    for (int a = 0; a < dimension; ++a) {
      if (!periodic[a] && (x[a] < min[a] || x[a] > max[a])) return false;
    }
    return true;
  }

  // Wraps a position back into the box on periodic axes.
  void wrap(Vec3& x) const {
    for (int a = 0; a < 3; ++a) {
      if (!periodic[a]) continue;
      const double L = length(a);
      x[a] = min[a] + (x[a] - min[a]) - L * std::floor((x[a] - min[a]) / L);
    }
  }
};

}  // namespace mps
