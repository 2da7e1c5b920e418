#include "mps_sim/pressure/capillary_pressure.hpp"

#include <stdexcept>

namespace mps {

PrescribedSurfacePressure::PrescribedSurfacePressure(const Particles& p,
                                                     const std::vector<std::string>& fields) {
  for (const auto& name : fields) {
    if (!p.has_field(name)) continue;
    if (count_ == kMaxFields) {
      throw std::invalid_argument("more than " + std::to_string(kMaxFields) +
                                  " prescribed surface-pressure fields");
    }
    fields_[count_++] = &p.scalar_field(name);
  }
}

}  // namespace mps
