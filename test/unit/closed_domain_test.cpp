// A fluid region with no free surface (a box closed by walls on every face, like blood inside an
// intact vessel). Without Dirichlet rows the pure-Neumann PPE matrix has the constant vector in
// its null space: with only wall and fluid neighbours every row sums to zero. The compressibility
// kappa adds kappa / dt^2 to the diagonal, so the row sums become exactly kappa / dt^2 > 0 and
// A is positive definite (diagonally dominant with a strictly positive excess). The test checks
// that premise (no surface rows, row sums = kappa / dt^2), then that both solvers step the box
// without NaN and agree.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <cmath>
#include <string>

#include "mps_sim/mps/neighbor_search.hpp"
#include "mps_sim/mps/pair_distances.hpp"
#include "mps_sim/pressure/ppe_system.hpp"
#include "mps_sim/pressure/pressure_solver.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

// A water box [0, 0.2]^d filled completely, inside walls (2 wall + 2 dummy layers) on every face.
const char* const kClosed2D = R"(name: closed_2d
dimension: 2
spacing: 0.02
time_step: {mode: fixed, dt: 0.001}
pressure: {solver: cholmod, compressibility: 0.45e-9}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  box: {behaviour: fixed_wall}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.2, 0.2]}
  - {name: box, material: box, shape: box, min: [0.0, 0.0], max: [0.2, 0.2], fill: hollow}
effects:
  - {type: gravity, g: [0.0, -9.81]}
)";

const char* const kClosed3D = R"(name: closed_3d
dimension: 3
spacing: 0.04
time_step: {mode: fixed, dt: 0.001}
pressure: {solver: cholmod, compressibility: 0.45e-9}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  box: {behaviour: fixed_wall}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0, 0.0], max: [0.2, 0.2, 0.2]}
  - {name: box, material: box, shape: box, min: [0.0, 0.0, 0.0], max: [0.2, 0.2, 0.2],
     fill: hollow}
effects:
  - {type: gravity, g: [0.0, 0.0, -9.81]}
)";

Scene load(int d, const std::vector<std::string>& overrides = {}) {
  return load_scene_text(d == 2 ? kClosed2D : kClosed3D, "closed.yaml", EffectRegistry::builtin(),
                         overrides);
}

void assemble(const Scene& s, PpeSystem& ppe, double compressibility) {
  const World& w = *s.world;
  NeighborSearch nb;
  nb.build(w.particles.position, w.domain, (w.radii.largest() + 0.3) * w.spacing);
  PairDistances distances;
  distances.compute(w.particles.position, w.domain, nb);
  PressureSettings settings = s.stepper->settings().pressure;
  settings.compressibility = compressibility;
  assemble_ppe(w, nb, distances, settings, s.stepper->settings().time_step.dt, ppe);
}

class ClosedDomain : public ::testing::TestWithParam<int> {};

TEST_P(ClosedDomain, HasNoSurfaceAndRowSumsAreTheCompressibility) {
  Scene s = load(GetParam());
  s.stepper->step();  // sets n* and the surface flags
  const Particles& p = s.world->particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::Dummy) {
      ASSERT_FALSE(p.on_surface[i]) << "particle " << i;
    }
  }

  const double dt = s.stepper->settings().time_step.dt;
  const double kappa = 0.45e-9;
  for (double k : {kappa, 0.0}) {
    PpeSystem ppe;
    assemble(s, ppe, k);
    ASSERT_EQ(ppe.A().rows(), static_cast<Index>(p.size() - s.world->count(ParticleKind::Dummy)));
    const Eigen::VectorXd row_sums = ppe.A() * Eigen::VectorXd::Ones(ppe.A().cols());
    // Rounding: a row sums ~30-80 terms of size ~0.1-1 that cancel, so ~1e-14 absolute, well
    // below kappa / dt^2 = 4.5e-4 (a 1e-10 bound separates "singular" from "regularised").
    EXPECT_NEAR(row_sums.minCoeff(), k / (dt * dt), 1e-10) << "kappa " << k;
    EXPECT_NEAR(row_sums.maxCoeff(), k / (dt * dt), 1e-10) << "kappa " << k;
  }
}

TEST_P(ClosedDomain, DirectAndIterativeSolveTheRegularisedSystem) {
  Scene s = load(GetParam());
  s.stepper->step();
  PpeSystem ppe;
  assemble(s, ppe, 0.45e-9);
  ASSERT_GT(ppe.b().norm(), 0.0);

  PressureSettings settings;
  settings.solver = PressureSettings::Solver::Cholmod;
  Eigen::VectorXd direct = Eigen::VectorXd::Zero(ppe.b().size());
  const SolveReport d = make_pressure_solver(settings)->solve(ppe.A(), ppe.b(), direct);
  ASSERT_TRUE(d.converged);  // the Cholesky factorisation exists: A is positive definite
  EXPECT_TRUE(direct.allFinite());
  EXPECT_LT(d.residual, 1e-10);

  // cond(A) ~ 2 max diag / (kappa / dt^2) ~ 1e4 (measured: 1.1e4 in 2D, 2.8e3 in 3D), so a 1e-12
  // residual bounds the relative error by ~1e-8 (measured ~1e-13); 1e-6 is a safe bound.
  settings.solver = PressureSettings::Solver::Cg;
  settings.tolerance = 1e-12;
  settings.max_iterations = 5000;
  Eigen::VectorXd iterative = Eigen::VectorXd::Zero(ppe.b().size());
  const SolveReport c = make_pressure_solver(settings)->solve(ppe.A(), ppe.b(), iterative);
  EXPECT_TRUE(c.converged);
  EXPECT_LE((iterative - direct).lpNorm<Eigen::Infinity>(),
            1e-6 * direct.lpNorm<Eigen::Infinity>());
}

TEST_P(ClosedDomain, StepsWithoutNaN) {
  for (const char* solver : {"cholmod", "cg"}) {
    Scene s = load(GetParam(), {std::string("pressure.solver=") + solver});
    const int steps = GetParam() == 2 ? 20 : 10;  // 3D: ~2200 particles, keep the suite fast
    for (int step = 0; step < steps; ++step) {
      const StepReport r = s.stepper->step();
      ASSERT_EQ(r.rollbacks, 0) << solver << " step " << step;
      EXPECT_GE(r.solver_iterations, 1) << solver << " step " << step;  // 0: failed solve
    }
    const Particles& p = s.world->particles;
    double pmax = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_TRUE(std::isfinite(p.pressure[i])) << solver << " particle " << i;
      ASSERT_TRUE(p.position[i].allFinite() && p.velocity[i].allFinite()) << solver;
      pmax = std::max(pmax, p.pressure[i]);
    }
    EXPECT_GT(pmax, 0.0) << solver;  // gravity compresses the box: pressure builds up
  }
}

INSTANTIATE_TEST_SUITE_P(Dimension, ClosedDomain, ::testing::Values(2, 3),
                         [](const auto& info) { return std::to_string(info.param) + "D"; });

}  // namespace
}  // namespace mps
