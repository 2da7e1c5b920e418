// The log-conformation formulation (log_conformation.hpp) against the plain stress formulation
// of the same models in homogeneous flows: both integrate the same ODE, written in different
// variables, so at fine steps they must agree to the RK4 truncation error (2000 steps per
// 2 relaxation times: ~1e-10 relative; 1e-7 is asserted). Where the velocity gradient is rough
// (a particle's L from noisy neighbours at a high Weissenberg number), the plain formulation's
// conformation loses positive definiteness; the log formulation's cannot.
#include "mps_sim/effects/viscoelastic/log_conformation.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <memory>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

namespace mps {
namespace {

constexpr double kLambda = 0.5, kMu0 = 2.0;

Mat3 shear(double rate) {
  Mat3 L = Mat3::Zero();
  L(0, 1) = rate;
  return L;
}

Mat3 extension(double rate) {
  Mat3 L = Mat3::Zero();
  L(0, 0) = rate;
  L(1, 1) = L(2, 2) = -0.5 * rate;
  return L;
}

std::vector<std::unique_ptr<ConstitutiveModel>> models() {
  std::vector<std::unique_ptr<ConstitutiveModel>> m;
  m.push_back(std::make_unique<UpperConvectedMaxwell>(kLambda, kMu0));
  m.push_back(std::make_unique<GiesekusModel>(kLambda, 0.3, kMu0));
  m.push_back(std::make_unique<LarsonModel>(kLambda, 0.3, 1.5, kMu0));  // G_Larson != mu0/lambda
  m.push_back(std::make_unique<PhanThienTannerModel>(kLambda, 0.25, kMu0));
  return m;
}

double smallest_conformation_eigenvalue(const ConstitutiveModel& m, const Mat3& tau) {
  const Mat3 c = Mat3::Identity() + tau / m.modulus();
  return Eigen::SelfAdjointEigenSolver<Mat3>(c).eigenvalues().minCoeff();
}

TEST(LogConformation, AgreesWithTheStressFormulationInShearAndExtension) {
  for (const auto& m : models()) {
    // UCM blows up in extension above Weissenberg 1/2: only the bounded rate for it.
    std::vector<Mat3> flows = {shear(6.0), extension(0.6), extension(-1.5)};
    if (m->name() != "ucm") flows.push_back(extension(4.0));
    for (const Mat3& L : flows) {
      const Mat3 plain = homogeneous_stress(*m, L, 1.0, 2000);
      const Mat3 log = homogeneous_stress_log(*m, L, 1.0, 2000);
      EXPECT_LT((log - plain).norm(), 1e-7 * plain.norm()) << m->name() << "\n" << L;
    }
  }
}

TEST(LogConformation, StartsFromTheIsotropicStateWithoutSpecialCases) {
  // psi = 0 has three equal eigenvalues: the rate there is 2 D + R(I) (= 2 D for every model).
  for (const auto& m : models()) {
    const Mat3 L = shear(3.0) + extension(1.0);
    const Mat3 rate = log_conformation_rate(*m, Mat3::Zero(), L);
    EXPECT_LT((rate - (L + L.transpose())).norm(), 1e-12) << m->name();
  }
}

TEST(LogConformation, StaysPositiveDefiniteWhereTheStressFormulationDoesNot) {
  // UCM at a Weissenberg number of 1e6 under a rough velocity gradient: a random traceless L with
  // |L| dt ~ 1 every step, as a particle sees near a splash. There the exact conformation is the
  // flow map's c = F F^T, F = prod exp(L dt): positive definite, with eigenvalues spread over
  // orders of magnitude. The plain RK4 step leaves the cone of positive definite conformations
  // (its smallest eigenvalue turns negative); the log step cannot, and its eigenvalues stay
  // close to the exact ones in the logarithm.
  const UpperConvectedMaxwell ucm(1e6, 1e6);  // G = 1: c = I + tau
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.5);
  Mat3 tau = Mat3::Zero(), psi = Mat3::Zero(), F = Mat3::Identity();
  double plain_min = 1.0, worst_log_error = 0.0;
  for (int s = 0; s < 12; ++s) {
    Mat3 L;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) L(a, b) = noise(rng);
    }
    L -= L.trace() / 3.0 * Mat3::Identity();
    tau = rk4_step(ucm, tau, L, 1.0);
    psi = rk4_log_step(ucm, psi, L, 1.0);
    F = L.exp() * F;
    const Mat3 exact = F * F.transpose();
    plain_min = std::min(plain_min, smallest_conformation_eigenvalue(ucm, tau));
    const Eigen::Vector3d k_exact =
        Eigen::SelfAdjointEigenSolver<Mat3>(exact).eigenvalues().array().log();
    const Eigen::Vector3d k_log = Eigen::SelfAdjointEigenSolver<Mat3>(psi).eigenvalues();
    worst_log_error = std::max(worst_log_error, (k_log - k_exact).cwiseAbs().maxCoeff());
  }
  // Measured: plain minimum -28 (first negative at step 5); log error at most 0.89 (a factor
  // of 2.4 in an eigenvalue that the flow has stretched by e^9: first-order in this rough flow,
  // but the right sign and magnitude).
  EXPECT_LT(plain_min, -1.0);
  EXPECT_LT(worst_log_error, 1.0);
}

}  // namespace
}  // namespace mps
