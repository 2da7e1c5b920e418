#include "mps_sim/effects/viscoelastic/log_conformation.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace mps {

namespace {

// (k_j - k_i) / (e_j - e_i) with e = exp(k): the inverse logarithmic mean of e_i and e_j; its
// limit 1 / e_i where they meet, taken below a relative gap where the quotient loses digits.
double inverse_log_mean(double ki, double kj) {
  const double gap = kj - ki;
  if (std::abs(gap) < 1e-6) return std::exp(-0.5 * (ki + kj)) * (1.0 - gap * gap / 24.0);
  return gap / (std::exp(kj) - std::exp(ki));
}

}  // namespace

Mat3 stress_from_log_conformation(const ConstitutiveModel& model, const Mat3& psi) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(psi);
  const Mat3& Q = eig.eigenvectors();
  const Eigen::Vector3d e = eig.eigenvalues().array().exp();
  return model.modulus() * (Q * e.asDiagonal() * Q.transpose() - Mat3::Identity());
}

Mat3 log_conformation_rate(const ConstitutiveModel& model, const Mat3& psi, const Mat3& L) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(psi);
  const Mat3& Q = eig.eigenvectors();
  const Eigen::Vector3d& k = eig.eigenvalues();
  const Eigen::Vector3d e = k.array().exp();
  const double G = model.modulus();
  const Mat3 c = Q * e.asDiagonal() * Q.transpose();
  const Mat3 tau = G * (c - Mat3::Identity());
  const Mat3 D = 0.5 * (L + L.transpose());
  // R = upper-convected derivative of c from the model (see the header).
  const Mat3 R = (model.rate(tau, L) - L * tau - tau * L.transpose()) / G - 2.0 * D;

  const Mat3 M = Q.transpose() * L * Q;
  const Mat3 relax = Q.transpose() * R * Q * e.cwiseInverse().asDiagonal();  // (R c^-1) in Q
  Mat3 rate;                                                                 // in the eigenbasis
  for (int i = 0; i < 3; ++i) {
    rate(i, i) = 2.0 * M(i, i) + relax(i, i);
    for (int j = i + 1; j < 3; ++j) {
      const double convect = inverse_log_mean(k(i), k(j)) * (e(j) * M(i, j) + e(i) * M(j, i));
      rate(i, j) = rate(j, i) = convect + 0.5 * (relax(i, j) + relax(j, i));
    }
  }
  return Q * rate * Q.transpose();
}

Mat3 rk4_log_step(const ConstitutiveModel& model, const Mat3& psi, const Mat3& L, double dt) {
  const Mat3 k1 = log_conformation_rate(model, psi, L);
  const Mat3 k2 = log_conformation_rate(model, psi + 0.5 * dt * k1, L);
  const Mat3 k3 = log_conformation_rate(model, psi + 0.5 * dt * k2, L);
  const Mat3 k4 = log_conformation_rate(model, psi + dt * k3, L);
  return psi + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

Mat3 homogeneous_stress_log(const ConstitutiveModel& model, const Mat3& L, double t_end,
                            int n_steps) {
  Mat3 psi = Mat3::Zero();
  const double dt = t_end / n_steps;
  for (int s = 0; s < n_steps; ++s) psi = rk4_log_step(model, psi, L, dt);
  return stress_from_log_conformation(model, psi);
}

}  // namespace mps
