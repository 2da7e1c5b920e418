#include "mps_sim/effects/viscoelastic/constitutive_model.hpp"

namespace mps {

namespace {
// The upper-convected terms L tau + tau L^T of Eq. 37, moved to the right-hand side.
Mat3 convected(const Mat3& tau, const Mat3& L) {
  return L * tau + tau * L.transpose();
}
Mat3 rate_of_deformation(const Mat3& L) {
  return 0.5 * (L + L.transpose());
}  // Eq. 38
}  // namespace

Mat3 UpperConvectedMaxwell::rate(const Mat3& tau, const Mat3& L) const {
  return convected(tau, L) + (2.0 * mu0_ * rate_of_deformation(L) - tau) / lambda_;
}

Mat3 GiesekusModel::rate(const Mat3& tau, const Mat3& L) const {
  const Mat3 D = rate_of_deformation(L);
  return convected(tau, L) + (2.0 * mu0_ * D - tau - alpha_ * lambda_ / mu0_ * tau * tau) / lambda_;
}

Mat3 LarsonModel::rate(const Mat3& tau, const Mat3& L) const {
  const Mat3 D = rate_of_deformation(L);
  const double d_tau = (D.array() * tau.array()).sum();  // D : tau
  const Mat3 nonlinear = 2.0 * zeta_ * lambda_ / (3.0 * G_) * d_tau * (tau + G_ * Mat3::Identity());
  return convected(tau, L) + (2.0 * mu0_ * D - tau - nonlinear) / lambda_;
}

Mat3 PhanThienTannerModel::rate(const Mat3& tau, const Mat3& L) const {
  const double f = 1.0 + epsilon_ * lambda_ / mu0_ * tau.trace();
  return convected(tau, L) + (2.0 * mu0_ * rate_of_deformation(L) - f * tau) / lambda_;
}

Mat3 rk4_step(const ConstitutiveModel& model, const Mat3& tau, const Mat3& L, double dt) {
  const Mat3 k1 = model.rate(tau, L);
  const Mat3 k2 = model.rate(tau + 0.5 * dt * k1, L);
  const Mat3 k3 = model.rate(tau + 0.5 * dt * k2, L);
  const Mat3 k4 = model.rate(tau + dt * k3, L);
  return tau + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

Mat3 homogeneous_stress(const ConstitutiveModel& model, const Mat3& L, double t_end, int n_steps) {
  Mat3 tau = Mat3::Zero();
  const double dt = t_end / n_steps;
  for (int k = 0; k < n_steps; ++k) tau = rk4_step(model, tau, L, dt);
  return tau;
}

}  // namespace mps
