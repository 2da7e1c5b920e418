#pragma once
// The capillary pressure: a pressure that free-surface particles are held at (Laplace's gamma
// kappa, the polymer's n.tau.n), extended into the fluid by the pressure equation without source
// (PressureProjection). The effects that prescribe a surface pressure name their fields
// (Effect::surface_pressure_fields); the projection sums them.
#include <array>
#include <string>
#include <vector>

#include "mps_sim/core/particles.hpp"

namespace mps {

// Field of the capillary pressure that the projection solves for (Pa), created by the effects
// that prescribe a surface pressure. particles.pressure is then the sum of it and the pressure
// of Fig. 2.
inline constexpr const char* kCapillaryPressure = "capillary_pressure";

// The pressure a free-surface particle is held at: the sum of the prescribed surface-pressure
// fields the particles have, in the order given; none if the list is empty.
class PrescribedSurfacePressure {
 public:
  static constexpr std::size_t kMaxFields = 4;
  // Throws std::invalid_argument for more than kMaxFields fields.
  PrescribedSurfacePressure(const Particles& p, const std::vector<std::string>& fields);
  bool any() const { return count_ > 0; }
  double operator()(std::size_t i) const {
    double sum = 0.0;
    for (std::size_t k = 0; k < count_; ++k) sum += (*fields_[k])[i];
    return sum;
  }

 private:
  std::array<const std::vector<double>*, kMaxFields> fields_{};
  std::size_t count_ = 0;
};

}  // namespace mps
