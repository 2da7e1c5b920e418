#pragma once
// The renormalisation (corrective) matrix of the MPS gradient (Khayyer & Gotoh 2011; Randles &
// Libersky 1996): M_i = sum_j w_ij r_ij r_ij^T / |r_ij|^2 over a particle's neighbours, so that
// sum_j (phi_j - phi_i) w_ij r_ij / |r_ij|^2 = M_i grad phi for a linear phi. Its inverse makes
// the gradient exact for linear fields on any arrangement, where the plain MPS gradient (Eq. 19,
// d / n0 times the same sum) is exact only in a full, regular neighbourhood: at a free surface
// or in a thread a few particles across it is short by about the missing share of neighbours.
#include <Eigen/Eigenvalues>

#include "mps_sim/core/types.hpp"

namespace mps {

// Adds neighbour r (weight w, r2 = |r|^2) to M.
inline void add_to_renormalisation(Eigen::Matrix3d& m, const Vec3& r, double r2, double w) {
  m += (w / r2) * r * r.transpose();
}

// M^-1 into `inverse` and true where M is well-conditioned (its smallest eigenvalue at least
// 0.2 of its largest); false (inverse untouched) where the neighbours lie nearly in a plane or a
// line, or are too few, and the plain gradient must stand in. In 2D z plays no part (r_z = 0):
// M_zz is set to half the trace.
inline bool invert_renormalisation(Eigen::Matrix3d m, int dimension, Eigen::Matrix3d& inverse) {
  constexpr double kWellPosed = 0.2;
  if (dimension == 2) m(2, 2) = 0.5 * m.trace();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(m, Eigen::EigenvaluesOnly);
  const auto& ev = eig.eigenvalues();  // ascending
  if (!(ev(2) > 0.0 && ev(0) > kWellPosed * ev(2))) return false;
  inverse = m.inverse();
  return true;
}

}  // namespace mps
