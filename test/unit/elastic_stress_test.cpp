// The elastic stress (Elasticity: Eq. 40-41 as St Venant-Kirchhoff, S = lambda tr(E) I + 2 G E
// with the Green-Lagrange strain E = (F^T F - I) / 2) on small blocks, by calling the effect's
// sub-step directly after its reference bonds were built at rest:
//  - frame invariance: the block turned rigidly by R (30 and 100 degrees in 2D, 70 degrees about
//    an oblique axis in 3D) has F = R, so E = 0: no stress (von Mises 0), no strain, and no force
//    on any particle;
//  - a homogeneous deformation x = F X (a uniaxial stretch of 2 % with the other directions held,
//    and a general F with shear): at every particle, surface included (its gradient weights are
//    corrected, so F is exact for a uniform deformation), the von Mises stress and equivalent
//    strain are those of the closed form, Cauchy sigma = F S F^T / det F with S as above; inside
//    the block (its neighbours' neighbourhoods full too) the uniform stress has no divergence, so
//    no force, while the faces are pulled back into the block.
// Error budget: the effect stores the bonds' gradient weights c_ij in single precision (relative
// 6e-8), so F = sum_j x_ij c_ij^T is exact only to about 1e-7: strains to 1e-6, stresses to
// 1e-6 E (0.1 Pa), accelerations to 1e-6 of the scale E / (rho l0) of a unit strain over one l0.
// Measured: strains 2-5e-8 off, stresses 2-6 mPa, accelerations 6e-8 of the scale.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

constexpr double kE = 1.0e5, kNu = 0.3, kRho = 1000.0, kL0 = 0.001;

std::string block_scene(int d) {
  const std::string max = d == 2 ? "[0.016, 0.010]" : "[0.008, 0.008, 0.008]";
  const std::string min = d == 2 ? "[0.0, 0.0]" : "[0.0, 0.0, 0.0]";
  const std::string lo = d == 2 ? "[-0.03, -0.03]" : "[-0.03, -0.03, -0.03]";
  const std::string hi = d == 2 ? "[0.05, 0.05]" : "[0.05, 0.05, 0.05]";
  return "name: block\ndimension: " + std::to_string(d) +
         "\nspacing: 0.001\ntime_step: {mode: fixed, dt: 1.0e-6}\nmaterials:\n"
         "  gel: {behaviour: elastic_solid, density: 1000.0, youngs_modulus: 1.0e5, "
         "poisson_ratio: 0.3}\nbodies:\n  - {name: block, material: gel, shape: box, min: " +
         min + ", max: " + max + "}\neffects:\n  - {type: elasticity}\ndomain: {min: " + lo +
         ", max: " + hi + "}\n";
}

Elasticity& elasticity_of(Scene& s) {
  for (const auto& e : s.stepper->pipeline()) {
    if (auto* el = dynamic_cast<Elasticity*>(e.get())) return *el;
  }
  throw std::runtime_error("no elasticity");
}

struct Block {
  Scene scene;
  NeighborSearch neighbors;
  std::vector<Vec3> X;  // reference positions
  Vec3 centre = Vec3::Zero();
};

// Loads the block and builds its reference bonds at rest (one sub-step call).
void load_block(Block& b, int d) {
  b.scene = load_scene_text(block_scene(d), "block", EffectRegistry::builtin());
  World& w = *b.scene.world;
  b.X = w.particles.position;
  for (const Vec3& x : b.X) b.centre += x / static_cast<double>(b.X.size());
  b.neighbors.build(w.particles.position, w.domain, 1.001 * w.re_gradient());
  std::vector<Vec3> acc(w.particles.size(), Vec3::Zero());
  elasticity_of(b.scene).add_solid_acceleration({w, b.neighbors, 1e-6, 1e-6, 0, 1}, acc);
}

// Moves every particle to centre + F (X - centre) at rest and returns the elastic acceleration.
std::vector<Vec3> deform(Block& b, const Eigen::Matrix3d& F) {
  World& w = *b.scene.world;
  for (std::size_t i = 0; i < b.X.size(); ++i) {
    w.particles.position[i] = b.centre + F * (b.X[i] - b.centre);
    w.particles.velocity[i].setZero();
  }
  std::vector<Vec3> acc(w.particles.size(), Vec3::Zero());
  elasticity_of(b.scene).add_solid_acceleration({w, b.neighbors, 1e-6, 1e-6, 0, 1}, acc);
  return acc;
}

// The closed form: von Mises of the Cauchy stress and the equivalent strain of F.
struct ClosedForm {
  double von_mises, strain;
};
ClosedForm closed_form(const Eigen::Matrix3d& F) {
  const double lambda = kNu * kE / ((1 + kNu) * (1 - 2 * kNu)), G = kE / (2 * (1 + kNu));
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d E = 0.5 * (F.transpose() * F - I);
  const Eigen::Matrix3d S = lambda * E.trace() * I + 2 * G * E;
  const Eigen::Matrix3d sigma = F * S * F.transpose() / F.determinant();
  const auto dev = [&](const Eigen::Matrix3d& t) { return (t - t.trace() / 3.0 * I).norm(); };
  return {std::sqrt(1.5) * dev(sigma), std::sqrt(2.0 / 3.0) * dev(E)};
}

const double kAccelerationScale = kE / (kRho * kL0);  // m/s^2 of a unit strain over one l0
constexpr double kTolerance = 1e-6;                   // single-precision weights (header)

TEST(ElasticStress, RigidRotationCarriesNoStressAndNoForce) {
  struct Case {
    int d;
    Eigen::Matrix3d R;
    const char* what;
  };
  const double deg = M_PI / 180.0;
  const std::vector<Case> cases = {
      {2, Eigen::AngleAxisd(30 * deg, Vec3::UnitZ()).toRotationMatrix(), "2D, 30 degrees"},
      {2, Eigen::AngleAxisd(100 * deg, Vec3::UnitZ()).toRotationMatrix(), "2D, 100 degrees"},
      {3, Eigen::AngleAxisd(70 * deg, Vec3(1, 2, 3).normalized()).toRotationMatrix(),
       "3D, 70 degrees about (1, 2, 3)"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    Block b;
    load_block(b, c.d);
    const std::vector<Vec3> acc = deform(b, c.R);
    const World& w = *b.scene.world;
    const auto& von_mises = w.particles.scalar_field(Elasticity::kVonMises);
    const auto& strain = w.particles.scalar_field(Elasticity::kStrain);
    double max_acc = 0.0, max_stress = 0.0, max_strain = 0.0;
    for (std::size_t i = 0; i < acc.size(); ++i) {
      max_acc = std::max(max_acc, acc[i].norm());
      max_stress = std::max(max_stress, von_mises[i]);
      max_strain = std::max(max_strain, strain[i]);
    }
    EXPECT_LT(max_acc, kTolerance * kAccelerationScale);
    EXPECT_LT(max_stress, kTolerance * kE);
    EXPECT_LT(max_strain, kTolerance);
  }
}

TEST(ElasticStress, HomogeneousDeformationMatchesStVenantKirchhoff) {
  Eigen::Matrix3d stretch = Eigen::Matrix3d::Identity();
  stretch(0, 0) = 1.02;  // 2 % along x, y and z held: uniaxial strain
  Eigen::Matrix3d general = Eigen::Matrix3d::Identity();
  general.topLeftCorner<2, 2>() << 1.02, 0.01, 0.005, 0.99;
  for (const auto& [F, what] :
       {std::pair<Eigen::Matrix3d, const char*>{stretch, "uniaxial strain 2 %"},
        std::pair<Eigen::Matrix3d, const char*>{general, "stretch and shear"}}) {
    SCOPED_TRACE(what);
    Block b;
    load_block(b, 2);
    const std::vector<Vec3> acc = deform(b, F);
    const World& w = *b.scene.world;
    const ClosedForm exact = closed_form(F);
    const auto& von_mises = w.particles.scalar_field(Elasticity::kVonMises);
    const auto& strain = w.particles.scalar_field(Elasticity::kStrain);
    // Beyond twice the gradient radius from the faces a particle and all its neighbours have full
    // neighbourhoods (f_i takes the neighbours' weights c_ji too).
    const double reach = 2.001 * w.re_gradient();
    double interior_acc = 0.0;
    int interior = 0;
    for (std::size_t i = 0; i < acc.size(); ++i) {
      EXPECT_NEAR(von_mises[i], exact.von_mises, kTolerance * kE) << "particle " << i;
      EXPECT_NEAR(strain[i], exact.strain, kTolerance) << "particle " << i;
      const Vec3& X = b.X[i];
      if (X.x() > reach && X.x() < 0.016 - reach && X.y() > reach && X.y() < 0.010 - reach) {
        interior_acc = std::max(interior_acc, acc[i].norm());
        ++interior;
      }
    }
    ASSERT_GT(interior, 10);
    EXPECT_LT(interior_acc, kTolerance * kAccelerationScale) << "no divergence of a uniform stress";
    if (F == stretch) {  // stretched along x: the end faces are pulled back in
      double left = 0.0, right = 0.0;
      for (std::size_t i = 0; i < acc.size(); ++i) {
        if (b.X[i].x() < kL0) left += acc[i].x();
        if (b.X[i].x() > 0.016 - kL0) right += acc[i].x();
      }
      EXPECT_GT(left, 0.0);
      EXPECT_LT(right, 0.0);
    }
  }
}

}  // namespace
}  // namespace mps
