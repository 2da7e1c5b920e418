#pragma once
// Structure-of-arrays particle storage. One array per quantity, so hot loops stream one quantity;
// effects add their own per-particle fields here, so that reordering by cell moves them too.
#include <algorithm>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mps_sim/core/particle_kind.hpp"
#include "mps_sim/core/types.hpp"

namespace mps {

// Field of wall, dummy and tool particles: their distance behind the wall surface (m), set when the
// body is built; 0 for fluid. Used for the no-slip condition (Viscosity).
inline constexpr const char* kWallDistance = "wall_distance";
// Field of every particle: where it was when the scene was built (displacement = x - x0).
inline constexpr const char* kInitialPosition = "initial_position";

class Particles {
 public:
  std::vector<Vec3> position;
  std::vector<Vec3> velocity;
  std::vector<double> pressure;
  std::vector<double> number_density;  // n_i, Eq. 18 (radius of the number density)
  std::vector<ParticleKind> kind;
  std::vector<Index> material;           // index into World::materials
  std::vector<std::uint8_t> on_surface;  // free-surface flag (n* < beta n0)
  std::vector<std::int64_t> id;          // stable id, survives reordering

  Particles() = default;
  Particles(const Particles&) = default;
  Particles(Particles&&) = default;
  // Copies every field into this set's own storage: once the two sets have the same fields and
  // fit the capacity, a copy allocates nothing (the stepper saves and restores the state every
  // step). The scratch buffers are not copied.
  Particles& operator=(const Particles& other);
  Particles& operator=(Particles&&) = default;
  ~Particles() = default;

  std::size_t size() const { return position.size(); }

  // Appends one particle at rest; returns its index.
  Index add(const Vec3& x, ParticleKind k, Index material_index);

  // Per-particle fields owned by effects (conformation tensors, reference neighbours, damage...).
  // `initial` is the value of every particle now and of every particle added later (an inlet's
  // new blood gets elastic_id -1, "no solid", not 0). Returned references stay valid until the
  // next add_*_field call. The lookups take a string_view (the maps compare transparently), so
  // looking a field up by a constant name in the step loop builds no string and allocates nothing.
  template <typename T>
  using FieldMap = std::map<std::string, std::vector<T>, std::less<>>;
  std::vector<double>& add_scalar_field(const std::string& name, double initial = 0.0);
  std::vector<Vec3>& add_vector_field(const std::string& name, const Vec3& initial = Vec3::Zero());
  std::vector<double>& scalar_field(std::string_view name);
  std::vector<Vec3>& vector_field(std::string_view name);
  const std::vector<double>& scalar_field(std::string_view name) const;
  const std::vector<Vec3>& vector_field(std::string_view name) const;
  bool has_field(std::string_view name) const;
  const FieldMap<double>& scalar_fields() const { return scalars_; }
  const FieldMap<Vec3>& vector_fields() const { return vectors_; }

  // Reorders every per-particle array so that new index k holds old particle order[k].
  void permute(const std::vector<Index>& order);
  // Removes the particles whose keep[i] is false, from every array (ids of the rest are kept).
  void keep_only(const std::vector<bool>& keep);

  // The index layout: it changes whenever particles are added, removed or reordered, or the set
  // is assigned (a rollback), and never returns to an earlier value, so a structure indexed by
  // particle (the neighbour lists) built at one layout is known stale at any other.
  std::uint64_t layout() const { return layout_.value; }

 private:
  FieldMap<double> scalars_;
  FieldMap<Vec3> vectors_;
  std::map<std::string, double> scalar_initial_;  // the value of a particle added later
  std::map<std::string, Vec3> vector_initial_;
  std::int64_t next_id_ = 0;
  struct Layout {  // a copy keeps the value; an assignment moves past both sides' values
    std::uint64_t value = 0;
    Layout() = default;
    Layout(const Layout&) = default;
    Layout& operator=(const Layout& other) {
      value = std::max(value, other.value) + 1;
      return *this;
    }
    ~Layout() = default;
  } layout_;
  struct Scratch {
    std::vector<Vec3> vec;
    std::vector<double> scalar;
    std::vector<ParticleKind> kind;
    std::vector<Index> index;
    std::vector<std::uint8_t> flag;
    std::vector<std::int64_t> id;
  } scratch_;
};

}  // namespace mps
