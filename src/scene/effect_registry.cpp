#include "mps_sim/scene/effect_registry.hpp"

#include <algorithm>
#include <stdexcept>

#include "mps_sim/scene/effect_readers.hpp"

namespace mps {

void EffectRegistry::add(const std::string& name, int rank, Creator creator, std::string help,
                         std::vector<KeyDoc> keys) {
  entries_[name] = Entry{rank, std::move(creator), std::move(help), std::move(keys)};
}

std::vector<std::pair<std::string, const EffectRegistry::Entry*>> EffectRegistry::by_rank() const {
  std::vector<std::pair<std::string, const Entry*>> out;
  for (const auto& [name, e] : entries_) out.emplace_back(name, &e);
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.second->rank < b.second->rank; });
  return out;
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
  r.add("gravity", 10, read_gravity, gravity_keys());
  r.add("viscosity", 20, read_viscosity, viscosity_keys());
  r.add("surface_tension", 25, read_surface_tension, surface_tension_keys());
  r.add("viscoelasticity", 30, read_viscoelasticity, viscoelasticity_keys());
  r.add("elasticity", 40, read_elasticity, elasticity_keys());
  r.add("contact", 50, read_contact, contact_keys());
  r.add("thread_break", 90, read_thread_break, thread_break_keys());
  r.add("bleeding", 95, read_bleeding, bleeding_keys());
  r.add("bubble", 96, read_bubble, bubble_keys());
  r.add("inflow", 97, read_inflow, inflow_keys());
  r.add("outflow", 98, read_outflow, outflow_keys());
  return r;
}

}  // namespace mps
