#pragma once
// The log-conformation formulation (Fattal & Kupferman 2004, J. Non-Newtonian Fluid Mech. 123,
// 281-285): instead of tau the particle carries psi = log c, the logarithm of the conformation
// tensor c = I + tau / G (G = mu0 / lambda). c = exp(psi) is symmetric positive definite by
// construction, however large the Weissenberg number or the step, where the plain stress
// formulation can lose positive definiteness and blow up.
//
// With psi = Q diag(k) Q^T, e = exp(k) the eigenvalues of c, and M = Q^T L Q, Fattal and
// Kupferman split L = Omega + B + N c^-1 and evolve
//   d psi / dt = Omega psi - psi Omega + 2 B + R(c) c^-1,
// B = Q diag(M_ii) Q^T, Omega = Q w Q^T with w_ij = (e_j M_ij + e_i M_ji) / (e_j - e_i).
// In the eigenbasis the first two terms are, for i != j,
//   (k_j - k_i) / (e_j - e_i) (e_j M_ij + e_i M_ji)
// which stays finite as e_j -> e_i (its limit is M_ij + M_ji, the symmetric part of L where c is
// isotropic); this form is used, so equal eigenvalues need no special case.
// R(c) is the model's relaxation term, the upper-convected derivative of c. It is taken from the
// model's own rate (constitutive_model.hpp), R = (rate(tau, L) - L tau - tau L^T) / G - 2 D, so
// every model works unchanged; for UCM, Giesekus, Larson and PTT it is a polynomial in c with
// scalar coefficients and commutes with c, as the formulation requires.
#include "mps_sim/effects/viscoelastic/constitutive_model.hpp"

namespace mps {

// d psi / dt under the velocity gradient L.
Mat3 log_conformation_rate(const ConstitutiveModel& model, const Mat3& psi, const Mat3& L);

// One RK4 step of d psi / dt with L held constant.
Mat3 rk4_log_step(const ConstitutiveModel& model, const Mat3& psi, const Mat3& L, double dt);

// tau = G (exp(psi) - I).
Mat3 stress_from_log_conformation(const ConstitutiveModel& model, const Mat3& psi);

// tau(t_end) from tau = 0 (psi = 0) in the homogeneous flow L, by RK4 in psi with n_steps steps.
Mat3 homogeneous_stress_log(const ConstitutiveModel& model, const Mat3& L, double t_end,
                            int n_steps);

}  // namespace mps
