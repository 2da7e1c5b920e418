#pragma once
// The effects of one scene, in pipeline order (see EffectRegistry for the order), and the
// lookup of one of them by type.
#include <memory>
#include <vector>

#include "mps_sim/effects/effect.hpp"

namespace mps {

// The effects of one scene, in pipeline order.
using Pipeline = std::vector<std::unique_ptr<Effect>>;

// The pipeline's effect of type E (the first), or nullptr if the scene has none.
template <class E>
const E* find_effect(const Pipeline& pipeline) {
  for (const auto& e : pipeline) {
    if (const auto* found = dynamic_cast<const E*>(e.get())) return found;
  }
  return nullptr;
}

}  // namespace mps
