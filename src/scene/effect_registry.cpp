#include "mps_sim/scene/effect_registry.hpp"

#include <stdexcept>

#include "mps_sim/scene/effect_readers.hpp"

namespace mps {

void EffectRegistry::add(const std::string& name, int rank, Creator creator) {
  entries_[name] = Entry{rank, std::move(creator)};
}

int EffectRegistry::rank(const std::string& name) const {
  return entries_.at(name).rank;
}

std::vector<std::string> EffectRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [name, e] : entries_) out.push_back(name);
  return out;
}

std::unique_ptr<Effect> EffectRegistry::create(const std::string& name, const ParamReader& params,
                                               World& world) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) throw std::out_of_range("no effect '" + name + "'");
  return it->second.creator(params, world);
}

EffectRegistry EffectRegistry::builtin() {
  EffectRegistry r;
  r.add("gravity", 10, read_gravity);
  r.add("viscosity", 20, read_viscosity);
  r.add("surface_tension", 25, read_surface_tension);
  r.add("viscoelasticity", 30, read_viscoelasticity);
  r.add("elasticity", 40, read_elasticity);
  r.add("contact", 50, read_contact);
  r.add("no_penetration", 60, read_no_penetration);
  r.add("thread_break", 90, read_thread_break);
  r.add("bleeding", 95, read_bleeding);
  r.add("bubble", 96, read_bubble);
  r.add("inflow", 97, read_inflow);
  r.add("outflow", 98, read_outflow);
  return r;
}

}  // namespace mps
