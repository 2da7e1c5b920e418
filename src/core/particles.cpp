#include "mps_sim/core/particles.hpp"

#include <algorithm>
#include <stdexcept>

namespace mps {

namespace {
// to = from for maps of fields: value by value when both hold the same names (std::map's own
// assignment rebuilds every entry, reallocating each field and each long name).
template <typename Map>
void assign_fields(Map& to, const Map& from) {
  const bool same_names = to.size() == from.size() && std::equal(to.begin(), to.end(), from.begin(),
                                                                 [](const auto& a, const auto& b) {
                                                                   return a.first == b.first;
                                                                 });
  if (!same_names) {
    to = from;
    return;
  }
  auto t = to.begin();
  for (const auto& entry : from) (t++)->second = entry.second;
}
}  // namespace

Particles& Particles::operator=(const Particles& other) {
  if (this == &other) return *this;
  position = other.position;
  velocity = other.velocity;
  pressure = other.pressure;
  number_density = other.number_density;
  kind = other.kind;
  material = other.material;
  on_surface = other.on_surface;
  id = other.id;
  assign_fields(scalars_, other.scalars_);
  assign_fields(vectors_, other.vectors_);
  assign_fields(scalar_initial_, other.scalar_initial_);
  assign_fields(vector_initial_, other.vector_initial_);
  next_id_ = other.next_id_;
  layout_ = other.layout_;
  return *this;
}

Index Particles::add(const Vec3& x, ParticleKind k, Index material_index) {
  position.push_back(x);
  velocity.push_back(Vec3::Zero());
  pressure.push_back(0.0);
  number_density.push_back(0.0);
  kind.push_back(k);
  material.push_back(material_index);
  on_surface.push_back(0);
  id.push_back(next_id_++);
  ++layout_.value;
  for (auto& [name, f] : scalars_) f.push_back(scalar_initial_.at(name));
  for (auto& [name, f] : vectors_) f.push_back(vector_initial_.at(name));
  return static_cast<Index>(size() - 1);
}

std::vector<double>& Particles::add_scalar_field(const std::string& name, double initial) {
  auto& f = scalars_[name];
  f.assign(size(), initial);
  scalar_initial_[name] = initial;
  return f;
}

std::vector<Vec3>& Particles::add_vector_field(const std::string& name, const Vec3& initial) {
  auto& f = vectors_[name];
  f.assign(size(), initial);
  vector_initial_[name] = initial;
  return f;
}

std::vector<double>& Particles::scalar_field(std::string_view name) {
  const auto it = scalars_.find(name);
  if (it == scalars_.end())
    throw std::out_of_range("no particle field '" + std::string(name) + "'");
  return it->second;
}

std::vector<Vec3>& Particles::vector_field(std::string_view name) {
  const auto it = vectors_.find(name);
  if (it == vectors_.end())
    throw std::out_of_range("no particle field '" + std::string(name) + "'");
  return it->second;
}

const std::vector<double>& Particles::scalar_field(std::string_view name) const {
  return const_cast<Particles*>(this)->scalar_field(name);
}

const std::vector<Vec3>& Particles::vector_field(std::string_view name) const {
  return const_cast<Particles*>(this)->vector_field(name);
}

bool Particles::has_field(std::string_view name) const {
  return scalars_.find(name) != scalars_.end() || vectors_.find(name) != vectors_.end();
}

namespace {
template <typename T>
void apply_order(std::vector<T>& v, const std::vector<Index>& order, std::vector<T>& scratch) {
  scratch.resize(v.size());
  const auto n = static_cast<Index>(order.size());
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < n; ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}
}  // namespace

void Particles::keep_only(const std::vector<bool>& keep) {
  if (keep.size() != size()) throw std::invalid_argument("Particles::keep_only: wrong mask size");
  std::vector<Index> order;
  order.reserve(size());
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (keep[i]) order.push_back(static_cast<Index>(i));
  }
  const auto gather = [&](auto& v) {
    auto copy = v;
    v.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) v[k] = copy[order[k]];
  };
  gather(position);
  gather(velocity);
  gather(pressure);
  gather(number_density);
  gather(kind);
  gather(material);
  gather(on_surface);
  gather(id);
  for (auto& [name, f] : scalars_) gather(f);
  for (auto& [name, f] : vectors_) gather(f);
  ++layout_.value;
}

void Particles::permute(const std::vector<Index>& order) {
  if (order.size() != size()) throw std::invalid_argument("Particles::permute: wrong order size");
  // Scratch buffers are members and swapped, so repeated reorders allocate nothing.
  auto& sv = scratch_.vec;
  auto& sd = scratch_.scalar;
  auto& sk = scratch_.kind;
  auto& si = scratch_.index;
  auto& su = scratch_.flag;
  auto& sl = scratch_.id;
  apply_order(position, order, sv);
  apply_order(velocity, order, sv);
  apply_order(pressure, order, sd);
  apply_order(number_density, order, sd);
  apply_order(kind, order, sk);
  apply_order(material, order, si);
  apply_order(on_surface, order, su);
  apply_order(id, order, sl);
  for (auto& [name, f] : scalars_) apply_order(f, order, sd);
  for (auto& [name, f] : vectors_) apply_order(f, order, sv);
  ++layout_.value;
}

}  // namespace mps
