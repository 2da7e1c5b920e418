// Particles::permute moves every per-particle array, the effects' fields included, so each value
// stays with its particle id. Every field is filled with a distinct function of the id, so after
// any permutation each field can be checked against the id now at that index (exact equality:
// values are only moved, never computed).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "mps_sim/core/particles.hpp"

namespace mps {
namespace {

constexpr int kCount = 257;

Vec3 position_of(std::int64_t id) {
  return Vec3(id, 2.0 * id, -0.5 * id);
}
Vec3 velocity_of(std::int64_t id) {
  return Vec3(-1.0 * id, 0.25 * id, 3.0);
}
Vec3 stress_of(std::int64_t id) {
  return Vec3(0.1 * id, id * id, -7.0 * id);
}
double damage_of(std::int64_t id) {
  return 1.0 / (1.0 + id);
}
ParticleKind kind_of(std::int64_t id) {
  return static_cast<ParticleKind>(id % 3);
}

// Half the particles exist before the effect fields are added and half after, as when an effect
// is constructed after the bodies are filled and particles are added later (inflow).
Particles make_particles() {
  Particles p;
  auto fill = [&p](Index i) {
    const std::int64_t id = p.id[i];
    p.velocity[i] = velocity_of(id);
    p.pressure[i] = 10.0 * id;
    p.number_density[i] = 0.01 * id;
    p.on_surface[i] = id % 2;
  };
  for (int k = 0; k < kCount / 2; ++k) {
    fill(p.add(position_of(k), kind_of(k), k % 5));
  }
  p.add_scalar_field("damage", -1.0);
  p.add_vector_field("stress", Vec3::Constant(-1.0));
  for (int k = kCount / 2; k < kCount; ++k) fill(p.add(position_of(k), kind_of(k), k % 5));
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.scalar_field("damage")[i] = damage_of(p.id[i]);
    p.vector_field("stress")[i] = stress_of(p.id[i]);
  }
  return p;
}

void expect_consistent(Particles& p) {
  ASSERT_EQ(p.size(), static_cast<std::size_t>(kCount));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::int64_t id = p.id[i];
    SCOPED_TRACE("index " + std::to_string(i) + " id " + std::to_string(id));
    EXPECT_EQ(p.position[i], position_of(id));
    EXPECT_EQ(p.velocity[i], velocity_of(id));
    EXPECT_EQ(p.pressure[i], 10.0 * id);
    EXPECT_EQ(p.number_density[i], 0.01 * id);
    EXPECT_EQ(p.kind[i], kind_of(id));
    EXPECT_EQ(p.material[i], id % 5);
    EXPECT_EQ(p.on_surface[i], id % 2);
    EXPECT_EQ(p.scalar_field("damage")[i], damage_of(id));
    EXPECT_EQ(p.vector_field("stress")[i], stress_of(id));
  }
  for (const auto& [name, f] : p.scalar_fields()) EXPECT_EQ(f.size(), p.size()) << name;
  for (const auto& [name, f] : p.vector_fields()) EXPECT_EQ(f.size(), p.size()) << name;
}

std::vector<Index> shuffled(std::size_t n, unsigned seed) {
  std::vector<Index> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  return order;
}

TEST(ParticlesPermute, FieldsFollowTheirIds) {
  Particles p = make_particles();
  expect_consistent(p);
  const std::vector<std::int64_t> ids_before = p.id;
  const std::vector<Index> order = shuffled(p.size(), 7);
  p.permute(order);
  // New index k holds old particle order[k].
  for (std::size_t k = 0; k < order.size(); ++k) EXPECT_EQ(p.id[k], ids_before[order[k]]);
  expect_consistent(p);
}

TEST(ParticlesPermute, RepeatedPermutationsAndTheInverse) {
  Particles p = make_particles();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    p.permute(shuffled(p.size(), seed));  // reuses the scratch buffers
    expect_consistent(p);
  }
  // Sorting by id (the inverse of everything so far) gives back index == id.
  std::vector<Index> by_id(p.size());
  std::iota(by_id.begin(), by_id.end(), 0);
  std::sort(by_id.begin(), by_id.end(), [&p](Index a, Index b) { return p.id[a] < p.id[b]; });
  p.permute(by_id);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.id[i], static_cast<std::int64_t>(i));
  expect_consistent(p);
}

TEST(ParticlesPermute, AddAfterPermuteGivesAFreshIdAndSizedFields) {
  Particles p = make_particles();
  p.permute(shuffled(p.size(), 3));
  const Index i = p.add(Vec3::Zero(), ParticleKind::Fluid, 0);
  EXPECT_EQ(p.id[i], kCount);  // ids are never reused
  EXPECT_EQ(p.scalar_field("damage").size(), p.size());
  EXPECT_EQ(p.vector_field("stress").size(), p.size());
}

TEST(ParticlesPermute, WrongSizeIsRejected) {
  Particles p = make_particles();
  EXPECT_THROW(p.permute(std::vector<Index>(3, 0)), std::invalid_argument);
  expect_consistent(p);  // nothing moved
}

// A particle added after a field exists (an inlet's new blood) takes the field's initial value:
// -1 is "no solid" in the elasticity's elastic_id and "no tool" in tool_index, where 0 would
// make the new particle solid 0 or part of tool 0 (an inlet in the 3D aorta blew up that way).
TEST(ParticlesPermute, AddedParticleTakesTheFieldsInitialValue) {
  Particles p;
  p.add(Vec3::Zero(), ParticleKind::Solid, 0);
  p.add_scalar_field("elastic_id", -1.0)[0] = 0.0;
  p.add_vector_field("normal", Vec3(0.0, 0.0, 1.0));
  const Index i = p.add(Vec3::Ones(), ParticleKind::Fluid, 1);
  EXPECT_EQ(p.scalar_field("elastic_id")[i], -1.0);
  EXPECT_EQ(p.scalar_field("elastic_id")[0], 0.0);
  EXPECT_EQ(p.vector_field("normal")[i], Vec3(0.0, 0.0, 1.0));
}

TEST(ParticlesPermute, UnknownFieldIsAnError) {
  Particles p = make_particles();
  EXPECT_THROW(p.scalar_field("nope"), std::out_of_range);
  EXPECT_THROW(p.vector_field("nope"), std::out_of_range);
}

TEST(ParticlesLayout, ChangesOnEveryReindexingAndNeverReturns) {
  // Index-based structures (the stepper's neighbour lists) trust a layout value: it must change
  // when particles are added, removed, reordered or the whole set is assigned, and an assignment
  // back to an older copy (a rollback) must not bring back the older value.
  Particles p = make_particles();
  std::vector<std::uint64_t> seen = {p.layout()};
  const auto expect_new = [&](const char* what) {
    EXPECT_EQ(std::count(seen.begin(), seen.end(), p.layout()), 0) << what;
    seen.push_back(p.layout());
  };
  const Particles copy = p;  // a copy keeps the value
  EXPECT_EQ(copy.layout(), p.layout());
  p.permute(shuffled(p.size(), 3));
  expect_new("permute");
  p.add(Vec3::Zero(), ParticleKind::Fluid, 0);
  expect_new("add");
  std::vector<bool> keep(p.size(), true);
  keep[0] = false;
  p.keep_only(keep);
  expect_new("keep_only");
  p = copy;  // the rollback: the old particles, a new value
  expect_new("assignment");
  expect_consistent(p);  // every field copied (field by field: same names)
  Particles empty;
  empty = copy;  // different fields: the maps are copied whole
  expect_consistent(empty);
  const std::uint64_t before = p.layout();
  p.position[0].x() += 1.0;  // moving particles is not a new layout
  p.pressure[1] = 5.0;
  EXPECT_EQ(p.layout(), before);
}

}  // namespace
}  // namespace mps
