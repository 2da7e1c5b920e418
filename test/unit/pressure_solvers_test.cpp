// The pressure Poisson system (Eq. 28): its matrix has the structure the solvers rely on, and the
// direct (CHOLMOD) and iterative (preconditioned CG) solvers give the same pressure.
//
// Tolerances. CG stops at a relative residual |b - A p| / |b| <= 1e-10 (set below); the error of
// p is then at most cond(A) times that. On this 12 x 20 particle column cond(A) is about 1e2
// (measured: 115; it grows like (size / l0)^2), so the bound is ~1e-8 relative and the measured
// difference ~1e-11; a 1e-6 bound is met with a wide margin while any solver or assembly
// difference (a dropped row, a wrong sign, a transposed pattern) shows at 1e-2 or worse.
// Over a few steps the two runs stay this close: the positions differ by dt^2/rho * grad(dp),
// ~1e-12 m, which changes the next system by far less than the solver tolerance.
#include <gtest/gtest.h>

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <map>

#include "mps_sim/mps/neighbor_search.hpp"
#include "mps_sim/mps/pair_distances.hpp"
#include "mps_sim/pressure/ppe_system.hpp"
#include "mps_sim/pressure/pressure_solver.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

// A 2D water column in an open tank (a dam break at its start): free surface on two sides,
// walls on two, so the system has both Dirichlet and wall rows.
const char* const kColumn = R"(name: column
dimension: 2
spacing: 0.025
time_step: {mode: fixed, dt: 0.001}
pressure: {solver: cg, preconditioner: incomplete_cholesky, tolerance: 1.0e-10}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.3, 0.5]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0], max: [0.6, 0.6], fill: hollow,
     open: [+y]}
effects:
  - {type: gravity, g: [0.0, -9.81]}
)";

Scene load(const std::vector<std::string>& overrides) {
  return load_scene_text(kColumn, "column.yaml", EffectRegistry::builtin(), overrides);
}

std::map<std::int64_t, double> pressure_by_id(const World& w) {
  std::map<std::int64_t, double> p;
  for (std::size_t i = 0; i < w.particles.size(); ++i)
    p[w.particles.id[i]] = w.particles.pressure[i];
  return p;
}

// max_i |p_i - q_i| / max_i |q_i| over the particles (matched by id); q must not be all zero.
double relative_difference(const std::map<std::int64_t, double>& p,
                           const std::map<std::int64_t, double>& q) {
  double diff = 0.0, scale = 0.0;
  for (const auto& [id, value] : q) {
    diff = std::max(diff, std::abs(p.at(id) - value));
    scale = std::max(scale, std::abs(value));
  }
  EXPECT_GT(scale, 0.0);
  return diff / scale;
}

// The PPE of the state after one step: n* and the surface flags are those the step computed.
struct AssembledSystem {
  Scene scene;
  NeighborSearch neighbors;
  PairDistances distances;
  PpeSystem ppe;
  explicit AssembledSystem(const std::vector<std::string>& overrides = {})
      : scene(load(overrides)) {
    scene.stepper->step();
    const World& w = *scene.world;
    const double radius = (w.radii.largest() + 0.3) * w.spacing;
    neighbors.build(w.particles.position, w.domain, radius);
    distances.compute(w.particles.position, w.domain, neighbors);
    assemble_ppe(w, neighbors, distances, scene.stepper->settings().pressure,
                 scene.stepper->settings().time_step.dt, ppe);
  }
};

TEST(PpeSystem, RowsAreTheNonSurfaceFluidAndWallParticles) {
  const AssembledSystem s;
  const Particles& p = s.scene.world->particles;
  Index rows = 0, surface = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool expected = p.kind[i] != ParticleKind::Dummy && !p.on_surface[i];
    const Index r = s.ppe.row_of_particle[i];
    EXPECT_EQ(r >= 0, expected) << "particle " << i;
    if (r >= 0) {
      EXPECT_EQ(s.ppe.particle_of_row[r], static_cast<Index>(i));
    }
    rows += expected;
    surface += p.kind[i] == ParticleKind::Fluid && p.on_surface[i];
  }
  EXPECT_EQ(s.ppe.A().rows(), rows);
  EXPECT_EQ(s.ppe.A().cols(), rows);
  EXPECT_GT(surface, 0);  // the column has a free surface
}

TEST(PpeSystem, IsSymmetricWithPositiveDominantDiagonal) {
  const AssembledSystem s;
  const Eigen::SparseMatrix<double> A = s.ppe.A();
  ASSERT_GT(A.rows(), 100);
  // Symmetric to rounding: A_ij and A_ji use the same |r_ij| and the same mean density. (Exact in
  // practice; 1e-14 relative allows a reordered sum.) CHOLMOD reads only the lower triangle, so an
  // asymmetric A would silently give a different answer than CG.
  const Eigen::SparseMatrix<double> At = A.transpose();
  EXPECT_LE((A - At).norm(), 1e-14 * A.norm());

  ASSERT_TRUE(A.isCompressed());
  for (int k = 0; k < A.outerSize(); ++k) {
    double diagonal = 0.0, off = 0.0;
    int previous_row = -1;
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, k); it; ++it) {
      ASSERT_GT(it.row(), previous_row) << "column " << k << " is not sorted";  // CHOLMOD needs it
      previous_row = it.row();
      if (it.row() == k) {
        diagonal = it.value();
      } else {
        EXPECT_LT(it.value(), 0.0);  // -a w_ij / rho_ij with w_ij > 0
        off += -it.value();
      }
    }
    EXPECT_GT(diagonal, 0.0) << "row " << k;
    // Diagonal = sum of the off-diagonal magnitudes + surface neighbours + kappa / dt^2.
    EXPECT_GE(diagonal, off * (1.0 - 1e-12)) << "row " << k;
  }
}

TEST(PpeSystem, SourceTermFollowsTheNumberDensity) {
  const AssembledSystem s;
  const World& w = *s.scene.world;
  const PressureSettings& ps = s.scene.stepper->settings().pressure;
  const double dt = s.scene.stepper->settings().time_step.dt;
  const double n0 = w.reference.n0_number_density;
  ASSERT_GT(s.ppe.b().norm(), 0.0);  // gravity compressed the column: the test is not trivial
  for (Index k = 0; k < s.ppe.b().size(); ++k) {
    const double n = w.particles.number_density[s.ppe.particle_of_row[k]];
    EXPECT_NEAR(s.ppe.b()[k], ps.relaxation / (dt * dt) * (n - n0) / n0, 1e-9 * s.ppe.b().norm());
  }
}

TEST(PressureSolvers, CholmodAndCgSolveTheSameSystem) {
  const AssembledSystem s;
  PressureSettings settings;
  settings.solver = PressureSettings::Solver::Cholmod;
  Eigen::VectorXd direct = Eigen::VectorXd::Zero(s.ppe.b().size());
  const SolveReport d = make_pressure_solver(settings)->solve(s.ppe.A(), s.ppe.b(), direct);
  ASSERT_TRUE(d.converged);
  EXPECT_LT(d.residual, 1e-12);  // a direct solve is exact to rounding
  ASSERT_GT(direct.norm(), 0.0);

  settings.solver = PressureSettings::Solver::Cg;
  settings.tolerance = 1e-10;
  using Preconditioner = PressureSettings::Preconditioner;
  for (const auto& [preconditioner, kind] :
       {std::pair{"incomplete_cholesky", Preconditioner::IncompleteCholesky},
        std::pair{"jacobi", Preconditioner::Jacobi}, std::pair{"amg", Preconditioner::Amg}}) {
    settings.preconditioner = kind;
    Eigen::VectorXd iterative = Eigen::VectorXd::Zero(s.ppe.b().size());
    const SolveReport c = make_pressure_solver(settings)->solve(s.ppe.A(), s.ppe.b(), iterative);
    EXPECT_TRUE(c.converged) << preconditioner;
    EXPECT_LE(c.residual, 1e-10) << preconditioner;
    EXPECT_LE((iterative - direct).lpNorm<Eigen::Infinity>(),
              1e-6 * direct.lpNorm<Eigen::Infinity>())
        << preconditioner;
  }
}

TEST(PressureSolvers, CholmodAndCgGiveTheSamePressureOverSteps) {
  // Negative pressures are kept: in the first step the column's pressure is negative almost
  // everywhere (n* < n0 next to the free surface, while gravity has barely compressed the bottom),
  // and clamping would compare zeros with zeros.
  const std::string keep = "pressure.clamp_negative=false";
  Scene cholmod = load({"pressure.solver=cholmod", keep});
  Scene cg = load({"pressure.solver=cg", "pressure.tolerance=1.0e-10", keep});
  ASSERT_EQ(cholmod.stepper->settings().pressure.solver, PressureSettings::Solver::Cholmod);
  ASSERT_EQ(cg.stepper->settings().pressure.solver, PressureSettings::Solver::Cg);
  for (int step = 1; step <= 5; ++step) {
    const StepReport a = cholmod.stepper->step();
    const StepReport b = cg.stepper->step();
    ASSERT_EQ(a.rollbacks, 0);
    ASSERT_EQ(b.rollbacks, 0);
    EXPECT_EQ(a.solver_iterations, 1);  // a direct solve (0 would mean a failed factorisation)
    EXPECT_LE(b.solver_residual, 1e-10);
    EXPECT_LE(relative_difference(pressure_by_id(*cg.world), pressure_by_id(*cholmod.world)), 1e-6)
        << "step " << step;
  }
}

// Multigrid's point: the iterations do not grow as the particles get finer. Jacobi-preconditioned
// CG needs iterations that grow like 1 / l0 (the condition number grows like 1 / l0^2). Refining
// the column from l0 to l0 / 4 (240 -> 3,840 particles) must multiply Jacobi's iterations by at
// least 2 (measured: 40 -> 146) and AMG's by at most 1.5 (measured: 10 -> 11).
TEST(PressureSolvers, MultigridIterationsStayFlatAsTheColumnIsRefined) {
  using Preconditioner = PressureSettings::Preconditioner;
  const auto iterations = [](double spacing, Preconditioner preconditioner) {
    AssembledSystem s({"spacing=" + std::to_string(spacing)});
    PressureSettings settings;
    settings.preconditioner = preconditioner;
    settings.tolerance = 1e-8;
    Eigen::VectorXd p = Eigen::VectorXd::Zero(s.ppe.b().size());
    const SolveReport r = make_pressure_solver(settings)->solve(s.ppe.A(), s.ppe.b(), p);
    EXPECT_TRUE(r.converged) << static_cast<int>(preconditioner) << " at l0 = " << spacing;
    return r.iterations;
  };
  const int jacobi_coarse = iterations(0.025, Preconditioner::Jacobi);
  const int jacobi_fine = iterations(0.00625, Preconditioner::Jacobi);
  const int amg_coarse = iterations(0.025, Preconditioner::Amg);
  const int amg_fine = iterations(0.00625, Preconditioner::Amg);
  EXPECT_GE(jacobi_fine, 2 * jacobi_coarse);
  EXPECT_LE(amg_fine, 1.5 * amg_coarse);
  EXPECT_LT(amg_fine, jacobi_fine / 4);
}

}  // namespace
}  // namespace mps
