// The implicit elastic solid (ImplicitSolid, elasticity integrator: implicit), on small blocks
// without fluid:
//  - its objective's gradient is the backward-Euler residual M (x - x^) / h^2 minus the force of
//    the explicit sub-steps (stress and contact) at the same state, its damping the explicit
//    damping inside the solid, and it is the derivative of the objective (central finite
//    differences, with hourglass and damping);
//  - a step without external work never increases the energy (kinetic + stored): backward Euler
//    on a convex energy dissipates;
//  - after a cut the broken bonds carry no force (moving one side of a full cut leaves the other
//    side's forces unchanged), and the preconditioner, downdated bond by bond or refactorised for
//    a new step size, solves what a fresh factorisation of the intact bonds solves;
//  - a bar hanging under its weight comes to rest at the elongation of uniaxial stress;
//  - bad keys are refused with the key's name.
#include "mps_sim/effects/elasticity/implicit_solid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "mps_sim/effects/contact.hpp"
#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

// A 3D block clamped at x < 0, a tool pressing on its top and moving down.
const char* kBlock3d = R"(
name: implicit_block
dimension: 3
spacing: 0.001
time_step: {mode: fixed, dt: 2.0e-3}
materials:
  gel: {behaviour: elastic_solid, density: 1100.0, youngs_modulus: 1.0e5, poisson_ratio: 0.45}
  clamp: {behaviour: fixed_wall}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: block, material: gel, shape: box, min: [0.0, 0.0, 0.0], max: [0.008, 0.004, 0.004]}
  - {name: clamp, material: clamp, shape: box, min: [-0.003, 0.0, 0.0], max: [0.0, 0.004, 0.004],
     fill: block}
tools:
  - name: probe
    material: steel
    shape: box
    min: [-0.002, 0.0, -0.002]
    max: [0.002, 0.002, 0.002]
    pose: {position: [0.005, 0.004, 0.002]}
    trajectory:
      - {t: 0.1, position: [0.005, 0.0, 0.002]}
effects:
  - {type: elasticity, anchors: [clamp], damping: 2.0e-3, hourglass: 0.3, integrator: implicit,
     max_iterations: 1000}
  - {type: contact}
domain: {min: [-0.02, -0.02, -0.02], max: [0.03, 0.03, 0.03]}
)";

// A free 2D block (plane strain); `keys` are the elasticity's.
std::string block_2d(const std::string& keys) {
  return R"(
name: implicit_free_block
dimension: 2
spacing: 0.001
time_step: {mode: fixed, dt: 1.0e-3}
materials:
  gel: {behaviour: elastic_solid, density: 1000.0, youngs_modulus: 1.0e5, poisson_ratio: 0.3}
bodies:
  - {name: block, material: gel, shape: box, min: [0.0, 0.0], max: [0.016, 0.008]}
effects:
  - {type: elasticity, )" +
         keys + R"(}
domain: {min: [-0.05, -0.05], max: [0.07, 0.07]}
)";
}

template <class E>
E& effect_of(Scene& s) {
  for (const auto& e : s.stepper->pipeline()) {
    if (auto* found = dynamic_cast<E*>(e.get())) return *found;
  }
  throw std::runtime_error("effect missing");
}

NeighborSearch neighbours_of(const World& w) {
  NeighborSearch n;
  n.build(w.particles.position, w.domain, (w.radii.largest() + 0.3) * w.spacing);
  return n;
}

// Positions (or velocities) of the bonded ids.
std::vector<Vec3> by_id(const Elasticity& el, const std::vector<Vec3>& field) {
  std::vector<Vec3> out(el.ids(), Vec3::Zero());
  for (Index k = 0; k < el.ids(); ++k) {
    if (el.particle_of_id(k) >= 0) out[k] = field[el.particle_of_id(k)];
  }
  return out;
}

// The pressed 3D block after one implicit step, and a trial state near its solution with every
// term active: x (by id), the step's x_n and v_n (by id), and the objective's gradient at x.
struct PressedBlock {
  explicit PressedBlock(Scene s) : scene(std::move(s)) {}
  Scene scene;
  std::unique_ptr<ImplicitSolid> solid;
  NeighborSearch neighbors;
  std::vector<Vec3> x0, v0;  // every particle at the start of the step
  std::vector<Vec3> x, xn, vn, gradient;
  double objective = 0.0;
  static constexpr double kH = 2e-3;
};

PressedBlock pressed_block(const std::vector<std::string>& sets) {
  PressedBlock b(load_scene_text(kBlock3d, "implicit_block", EffectRegistry::builtin(), sets));
  World& w = *b.scene.world;
  Elasticity& el = effect_of<Elasticity>(b.scene);
  b.solid = ImplicitSolid::create(w, b.scene.stepper->pipeline());
  EXPECT_NE(b.solid, nullptr);
  EventLog events;
  w.tools.prepare_step(w, PressedBlock::kH, events);  // the probe moves down at 39 mm/s
  // A state with strain, motion and the probe pressing in: random displacements and velocities.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto& p = w.particles;
  const auto& tool_index = p.scalar_field(ToolSet::kToolIndex);
  for (std::size_t i = 0; i < p.size(); ++i) {
    // The probe 0.3 mm into reach of the block's top particles (a tool starts a spacing away).
    if (tool_index[i] >= 0.0) p.position[i].y() -= 3e-4;
    if (p.kind[i] != ParticleKind::Solid) continue;
    p.position[i] += 1e-5 * Vec3(u(rng), u(rng), u(rng));
    p.velocity[i] = 0.02 * Vec3(u(rng), u(rng), u(rng));
  }
  b.neighbors = neighbours_of(w);
  b.x0 = p.position;
  b.v0 = p.velocity;
  const ImplicitSolid::Report r = b.solid->advance(w, b.neighbors, PressedBlock::kH);
  EXPECT_TRUE(r.converged) << r.failure;
  b.xn = by_id(el, b.x0);
  b.vn = by_id(el, b.v0);
  b.x = by_id(el, p.position);
  for (Index k = 0; k < el.ids(); ++k) {
    if (el.moves(k)) b.x[k] += 5e-6 * Vec3(u(rng), u(rng), u(rng));
  }
  b.gradient.resize(el.ids());
  b.objective = b.solid->objective(w, b.x, b.gradient);
  return b;
}

// Without hourglass and damping the implicit step's elastic energy is the explicit sub-steps'
// stress on the same bonds: its gradient is the backward-Euler residual M (x - x^) / h^2 minus the
// explicit force (stress and contact) at the same state (solids at x with v = (x - x_n) / h, tools
// and anchors at the end of the step). Error budget: the explicit F sums x_ij c_ij with the
// single-precision c_ij (relative rounding 6e-8 on each of ~60 bonds of up to 2.1 l0: ~1e-6 in F),
// the implicit one (x_ij - X_ij) c_ij: against strains of ~1e-2 here, 1e-4 of the largest force.
TEST(ImplicitSolid, GradientIsTheExplicitStressAndContactForce) {
  PressedBlock b = pressed_block({"effects[0].hourglass=0", "effects[0].damping=0"});
  World& w = *b.scene.world;
  Elasticity& el = effect_of<Elasticity>(b.scene);
  Contact& contact = effect_of<Contact>(b.scene);
  const double h = PressedBlock::kH;
  auto& p = w.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == ParticleKind::Wall) p.position[i] = b.x0[i] + h * b.v0[i];
  }
  for (Index k = 0; k < el.ids(); ++k) {
    if (!el.moves(k)) continue;
    p.position[el.particle_of_id(k)] = b.x[k];
    p.velocity[el.particle_of_id(k)] = (b.x[k] - b.xn[k]) / h;
  }
  std::vector<Vec3> acc(p.size(), Vec3::Zero()), push(p.size(), Vec3::Zero());
  const SolidContext ctx{w, b.neighbors, h, h, 1, 2};  // not the first sub-step: no rebuild
  el.add_solid_acceleration(ctx, acc);
  contact.add_solid_acceleration(ctx, push);
  double largest = 0.0, worst = 0.0, largest_push = 0.0;
  for (Index k = 0; k < el.ids(); ++k) {
    if (!el.moves(k)) {
      EXPECT_EQ(b.gradient[k].norm(), 0.0);
      continue;
    }
    const double m = el.mass_of_id(w, k);
    const Index i = el.particle_of_id(k);
    const Vec3 force = m * (acc[i] + push[i]);
    largest_push = std::max(largest_push, m * push[i].norm());
    const Vec3 expected = m / (h * h) * (b.x[k] - (b.xn[k] + h * b.vn[k])) - force;
    largest = std::max(largest, force.norm());
    worst = std::max(worst, (b.gradient[k] - expected).norm());
  }
  std::printf("largest explicit force %.3g N (contact %.3g N), worst gradient difference %.3g N\n",
              largest, largest_push, worst);
  EXPECT_GT(largest_push, 1e-3);  // the probe presses
  EXPECT_LT(worst, 1e-4 * largest);
}

// With every term (hourglass, damping, contact) the gradient is the derivative of the objective:
// central differences along random directions, O(eps^2) truncation against the double-precision
// energy's rounding, ~1e-16 E / eps.
TEST(ImplicitSolid, GradientIsTheObjectivesDerivative) {
  PressedBlock b = pressed_block({});
  World& w = *b.scene.world;
  Elasticity& el = effect_of<Elasticity>(b.scene);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Vec3> dir(el.ids(), Vec3::Zero());
    for (Index k = 0; k < el.ids(); ++k) {
      if (el.moves(k)) dir[k] = Vec3(u(rng), u(rng), u(rng));
    }
    double slope = 0.0;
    for (Index k = 0; k < el.ids(); ++k) slope += b.gradient[k].dot(dir[k]);
    const double eps = 1e-8;
    std::vector<Vec3> xp = b.x, xm = b.x, scratch(el.ids());
    for (Index k = 0; k < el.ids(); ++k) {
      xp[k] += eps * dir[k];
      xm[k] -= eps * dir[k];
    }
    const double fd =
        (b.solid->objective(w, xp, scratch) - b.solid->objective(w, xm, scratch)) / (2.0 * eps);
    std::printf("direction %d: gradient %.9g, central difference %.9g (E = %.4g J)\n", trial, slope,
                fd, b.objective);
    EXPECT_NEAR(fd, slope, 1e-5 * std::abs(slope));
  }
}

// The damping of energy() (pair-symmetric D_ij, from both ends' Laplacian coefficients) is the
// explicit sub-steps' nu_d a_i sum_j w_ij (v_j - v_i) wherever a_j = a_i: at the particles whose
// bonded neighbours all have a full neighbourhood, like their own. A 2D block at rest (no stress
// in energy(); the explicit force's stress is the same at both velocities and cancels) with random
// velocities: the same double arithmetic in another order, 1e-12 of the largest force.
TEST(ImplicitSolid, DampingIsTheExplicitDampingInsideTheSolid) {
  Scene s = load_scene_text(block_2d("hourglass: 0.0, damping: 2.0e-3"), "free",
                            EffectRegistry::builtin(),
                            {"bodies[0].max=[0.03, 0.02]", "domain.max=[0.08, 0.08]"});
  World& w = *s.world;
  Elasticity& el = effect_of<Elasticity>(s);
  const NeighborSearch neighbors = neighbours_of(w);
  el.begin_step(w, neighbors);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto& p = w.particles;
  std::vector<Vec3> v(p.size(), Vec3::Zero());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == ParticleKind::Solid) v[i] = 0.05 * Vec3(u(rng), u(rng), 0.0);
  }
  const double h = 1e-3;
  const auto explicit_acc = [&](const std::vector<Vec3>& velocity) {
    p.velocity = velocity;
    std::vector<Vec3> acc(p.size(), Vec3::Zero());
    el.add_solid_acceleration(SolidContext{w, neighbors, h, h, 1, 2}, acc);
    return acc;
  };
  const std::vector<Vec3> with = explicit_acc(v),
                          without = explicit_acc(std::vector<Vec3>(p.size(), Vec3::Zero()));
  std::vector<Vec3> g(el.ids());
  const std::vector<Vec3> x = by_id(el, p.position), v_id = by_id(el, v);
  el.energy(w, x, &v_id, h, g);
  const auto& start = el.bond_start();
  const auto& other = el.bond_other();
  int full = 0;
  for (Index k = 0; k < el.ids(); ++k) full = std::max(full, start[k + 1] - start[k]);
  double largest = 0.0, worst_inside = 0.0, worst_surface = 0.0;
  int inside = 0;
  for (Index k = 0; k < el.ids(); ++k) {
    const Index i = el.particle_of_id(k);
    const double m = el.mass_of_id(w, k);
    const Vec3 damping = m * (with[i] - without[i]);
    largest = std::max(largest, damping.norm());
    bool interior = start[k + 1] - start[k] == full;
    for (int b = start[k]; b < start[k + 1] && interior; ++b) {
      interior = start[other[b] + 1] - start[other[b]] == full;
    }
    const double difference = (damping + g[k]).norm();  // the force is minus the gradient
    if (interior) {
      worst_inside = std::max(worst_inside, difference);
      ++inside;
    } else {
      worst_surface = std::max(worst_surface, difference);
    }
  }
  std::printf(
      "damping: largest force %.3g N, %d interior particles differ by %.3g N, the "
      "surface ones by up to %.3g N\n",
      largest, inside, worst_inside, worst_surface);
  EXPECT_GT(inside, 50);
  EXPECT_LT(worst_inside, 1e-12 * largest);
}

// Kinetic plus stored energy of the block (stored: elasticity.energy without damping).
double total_energy(World& w, Elasticity& el) {
  const std::vector<Vec3> x = by_id(el, w.particles.position);
  std::vector<Vec3> scratch(el.ids());
  double e = el.energy(w, x, nullptr, 1.0, scratch);
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if (w.particles.kind[i] != ParticleKind::Solid) continue;
    e += 0.5 * w.materials[w.particles.material[i]].density * w.spacing * w.spacing *
         w.particles.velocity[i].squaredNorm();
  }
  return e;
}

TEST(ImplicitSolid, EnergyNeverIncreasesWithoutExternalWork) {
  Scene s =
      load_scene_text(block_2d("integrator: implicit, tolerance: 1.0e-4, max_iterations: 1000"),
                      "free", EffectRegistry::builtin(), {});
  World& w = *s.world;
  Elasticity& el = effect_of<Elasticity>(s);
  el.begin_step(w, neighbours_of(w));  // the reference bonds, at rest
  // Stretched 4 % along x, sheared, spinning: stored and kinetic energy, and rotation.
  const Vec3 centre(0.008, 0.004, 0.0);
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const Vec3 r = w.particles.position[i] - centre;
    w.particles.position[i] = centre + Vec3(1.04 * r.x() + 0.02 * r.y(), r.y(), 0.0);
    w.particles.velocity[i] = 3.0 * Vec3(-r.y(), r.x(), 0.0);
  }
  double before = total_energy(w, el);
  const double start = before;
  for (int step = 0; step < 30; ++step) {
    const StepReport r = s.stepper->step();
    ASSERT_EQ(r.rollbacks, 0) << r.failure;
    const double after = total_energy(w, el);
    // The solve's residual (1e-4 of the largest force) leaves ~1e-8 of this energy.
    EXPECT_LE(after, before * (1.0 + 1e-8)) << "step " << step;
    before = after;
  }
  std::printf("energy %.6g J -> %.6g J over 30 steps of 1 ms\n", start, before);
  EXPECT_LT(before, start);
}

TEST(ImplicitSolid, CutBondsCarryNoForceAndThePreconditionerFollows) {
  Scene s = load_scene_text(block_2d("integrator: implicit, damping: 1.0e-3"), "free",
                            EffectRegistry::builtin(), {});
  World& w = *s.world;
  Elasticity& el = effect_of<Elasticity>(s);
  const auto solid = ImplicitSolid::create(w, s.stepper->pipeline());
  const double h = 1e-3;
  const NeighborSearch neighbors = neighbours_of(w);
  {
    const auto r0 = solid->advance(w, neighbors, h);
    ASSERT_TRUE(r0.converged) << r0.failure;  // bonds, factor
  }
  // A full cut across the block at x = 8.3 mm: two balls that together cover the height.
  int broken = 0;
  for (double y = 0.0; y <= 0.008; y += 0.0005) broken += el.cut(w, Vec3(0.0083, y, 0.0), 0.0006);
  ASSERT_GT(broken, 20);
  ASSERT_TRUE(solid->advance(w, neighbors, h).converged);  // downdates

  // The preconditioner against a fresh factorisation of the intact bonds.
  const auto check_preconditioner = [&](double step) {
    std::vector<char> free(el.ids());
    for (Index k = 0; k < el.ids(); ++k) free[k] = el.moves(k);
    std::vector<double> diagonal, weight;
    solid->preconditioner_numbers(w, step, diagonal, weight);
    BondPreconditioner fresh;
    fresh.analyse(el.ids(), free, solid->preconditioner().pairs());
    ASSERT_TRUE(fresh.factorize(free, diagonal, weight));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Vec3> b(el.ids()), x1(el.ids()), x2(el.ids());
    for (auto& v : b) v = Vec3(u(rng), u(rng), 0.0);
    const_cast<BondPreconditioner&>(solid->preconditioner()).solve(b, x1);
    fresh.solve(b, x2);
    double diff = 0.0, size = 0.0;
    for (Index k = 0; k < el.ids(); ++k) {
      diff = std::max(diff, (x1[k] - x2[k]).norm());
      size = std::max(size, x2[k].norm());
    }
    EXPECT_LT(diff, 1e-10 * size) << "h = " << step;
  };
  check_preconditioner(h);
  ASSERT_TRUE(solid->advance(w, neighbors, 4.0 * h).converged);  // a new h: refactorised
  check_preconditioner(4.0 * h);

  // No force across the cut: moving the right half leaves the left half's gradient unchanged.
  std::vector<Vec3> x = by_id(el, w.particles.position), g1(el.ids()), g2(el.ids());
  el.energy(w, x, nullptr, h, g1);
  for (Index k = 0; k < el.ids(); ++k) {
    if (x[k].x() > 0.0083) x[k] += Vec3(0.002, 0.001, 0.0);
  }
  el.energy(w, x, nullptr, h, g2);
  int left = 0;
  for (Index k = 0; k < el.ids(); ++k) {
    if (x[k].x() > 0.0075) continue;
    EXPECT_EQ(g1[k], g2[k]) << "id " << k;
    ++left;
  }
  EXPECT_GT(left, 50);
}

// A 2D bar (plane strain, 8 x 80 mm, 8 x 80 particles) clamped at its top, hanging under its own
// weight, to rest by implicit steps of 5 ms (its axial period is 30 ms: backward Euler damps it
// out within the run). Uniaxial stress sigma_yy = rho g (L - y) with plane strain gives the
// elongation delta = rho g L^2 (1 - nu^2) / (2 E) = 0.286 mm (strain 0.8 %). Error budget: the
// clamp holds the top's lateral contraction, stiffening the top width (a tenth of the length,
// carrying a fifth of the elongation) by up to nu^2 / (1 - nu) = 13 %: up to 2.6 %; the particle
// clamp's compliance, about as much the other way (the cantilever's clamp: +2-6 %); Green-Lagrange
// strain at 0.8 %: 0.4 %. Within 5 %.
TEST(ImplicitSolid, HangingBarReachesTheUniaxialElongation) {
  constexpr double kL = 0.08, kW = 0.008, kE = 1.0e5, kNu = 0.3, kRho = 1000.0, kG = 9.81;
  char text[1024];
  std::snprintf(text, sizeof text, R"(
name: hanging_bar
dimension: 2
spacing: 0.001
time_step: {mode: fixed, dt: 5.0e-3}
materials:
  gel: {behaviour: elastic_solid, density: %g, youngs_modulus: %g, poisson_ratio: %g}
  clamp: {behaviour: fixed_wall}
bodies:
  - {name: bar, material: gel, shape: box, min: [0.0, -%g], max: [%g, 0.0]}
  - {name: clamp, material: clamp, shape: box, min: [-0.003, 0.0], max: [%g, 0.003], fill: block}
effects:
  - {type: gravity, g: [0.0, -%g]}
  - {type: elasticity, anchors: [clamp], integrator: implicit, tolerance: 1.0e-4,
     max_iterations: 400}
domain: {min: [-0.05, -0.15], max: [0.06, 0.05]}
)",
                kRho, kE, kNu, kL, kW, kW + 0.003, kG);
  Scene s = load_scene_text(text, "hanging_bar", EffectRegistry::builtin(), {});
  World& w = *s.world;
  const auto bottom = [&] {
    double sum = 0.0;
    int n = 0;
    const auto& x0 = w.particles.vector_field(kInitialPosition);
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      if (w.particles.kind[i] != ParticleKind::Solid || x0[i].y() > -kL + w.spacing) continue;
      sum += w.particles.position[i].y() - x0[i].y();
      ++n;
    }
    return -sum / n;
  };
  int iterations = 0, rollbacks = 0;
  double last = 0.0;
  while (w.time < 0.2 - 1e-9) {
    last = bottom();
    const StepReport r = s.stepper->step();
    iterations += r.solid_iterations;
    rollbacks += r.rollbacks;
  }
  const double delta = bottom();
  const double theory = kRho * kG * kL * kL * (1.0 - kNu * kNu) / (2.0 * kE);
  std::printf(
      "hanging bar: elongation %.4g m (theory %.4g), last step %.2g m, %lld steps, %d "
      "iterations, %d rollbacks\n",
      delta, theory, std::abs(delta - last), static_cast<long long>(w.step), iterations, rollbacks);
  EXPECT_EQ(rollbacks, 0);
  EXPECT_LT(std::abs(delta - last), 1e-3 * theory);  // at rest
  EXPECT_NEAR(delta, theory, 0.05 * theory);
}

TEST(ImplicitSolid, BadKeysAreRefusedWithTheirName) {
  const auto fails_with = [](const std::string& extra, const std::string& key) {
    try {
      load_scene_text(block_2d(extra), "free", EffectRegistry::builtin(), {});
      ADD_FAILURE() << extra << " was accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  fails_with("integrator: implicit, tolerance: 0.0", "tolerance");
  fails_with("integrator: implicit, tolerance: 0.5", "tolerance");
  fails_with("integrator: implicit, max_iterations: 0", "max_iterations");
  fails_with("integrator: implicit, history: 0", "history");
  fails_with("integrator: implicit, volumetric_strain: number_density", "integrator");
  fails_with("integrator: semi", "integrator");
  fails_with("tolerance: 1.0e-3", "tolerance");  // a setting of the implicit integrator only
}

}  // namespace
}  // namespace mps
