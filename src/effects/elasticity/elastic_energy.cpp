// Elasticity::energy, the stored energy the implicit solid minimises (see elasticity.hpp): St
// Venant-Kirchhoff on the reference bonds, the hourglass bonds and the damping's dissipation, with
// their exact gradient. The explicit sub-steps use add_solid_acceleration (elasticity.cpp).
#include <cmath>

#include "mps_sim/effects/elasticity.hpp"

namespace mps {

double Elasticity::energy(const World& world, const std::vector<Vec3>& x,
                          const std::vector<Vec3>* v, double h, std::vector<Vec3>& gradient) {
  const double strain_energy = deformation_and_stress(world, x);
  const double bond_energy = hourglass_and_damping(world, x, v, h, gradient);
  add_stress_gradient(gradient);
  return strain_energy + bond_energy;
}

// Pass 1: F_i, the Green-Lagrange strain, S and P = F S for every id; returns sum_i V Psi_i,
// Psi = G E:E + lambda/2 tr(E)^2 (Eq. 40-41 as St Venant-Kirchhoff). F_i = I + sum_j (x_ij -
// X_ij) c_ij^T (the fit reproduces linear fields, sum_j X_ij c_ij^T = I) with X_ij from the
// reference positions in double precision: F = I exactly at rest.
double Elasticity::deformation_and_stress(const World& world, const std::vector<Vec3>& x) {
  const auto m = static_cast<Index>(index_of_id_.size());
  const bool periodic = world.domain.any_periodic();
  double energy = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : energy)
  for (Index k = 0; k < m; ++k) {
    const Vec3& xi = x[k];
    const Vec3& ri = reference_position_[k];
    // F accumulated column by column (see update_deformation).
    Vec3 f0 = Vec3::Zero(), f1 = Vec3::Zero(), f2 = Vec3::Zero();
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      const Index o = bond_other_[b];
      const Vec3 r = periodic ? world.domain.displacement(xi, x[o]) : Vec3(x[o] - xi);
      const Vec3 u = r - (periodic ? world.domain.displacement(ri, reference_position_[o])
                                   : Vec3(reference_position_[o] - ri));
      const auto& c = bond_c_[b];  // c = 0 for a broken bond
      f0 += u * static_cast<double>(c[0]);
      f1 += u * static_cast<double>(c[1]);
      f2 += u * static_cast<double>(c[2]);
    }
    Mat3 f;
    f << f0, f1, f2;
    f += Mat3::Identity();
    const Mat3 e = 0.5 * (f.transpose() * f - Mat3::Identity());  // Green-Lagrange strain
    const double trace = e.trace();
    const Material& mat = world.materials[stress_material_[k]];
    const double lambda = mat.lame_lambda(), shear = mat.shear_modulus();
    const Mat3 s = lambda * trace * Mat3::Identity() + 2.0 * shear * e;
    deformation_[k] = f;
    piola_[k] = f * s;  // P = F S
    energy_gradient_f_[k] = volume_ * piola_[k];
    energy += volume_ * (shear * e.squaredNorm() + 0.5 * lambda * trace * trace);
  }
  return energy;
}

// Pass 2, per id k over its intact bonds: the hourglass energy of each bond (each pair is visited
// from both ends, so each visit counts half) with its direct gradient (through x_kj) and its share
// of dE/dF_k, and the damping's pair forces D_kj (v_j - v_k).
// With gamma = u.x / |x|^2 (g = gamma |x|): phi = C gamma^2 |x|^2 / 4, d phi / d x_k =
// (C/2) gamma ((2 + gamma) x - u), d phi / d F_k = (C/2) gamma x X^T, no square root.
double Elasticity::hourglass_and_damping(const World& world, const std::vector<Vec3>& x,
                                         const std::vector<Vec3>* v, double h,
                                         std::vector<Vec3>& gradient) {
  const auto m = static_cast<Index>(index_of_id_.size());
  const bool periodic = world.domain.any_periodic();
  const bool hourglass = settings_.hourglass > 0.0;
  const bool damped = settings_.damping > 0.0 && v != nullptr;
  const double damping = settings_.damping * volume_;
  double energy = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : energy)
  for (Index k = 0; k < m; ++k) {
    const Vec3& xi = x[k];
    Vec3 grad = Vec3::Zero();
    Mat3 dfdf = Mat3::Zero();
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      if (!bond_intact_[b]) continue;
      const Index o = bond_other_[b];
      if (hourglass) {
        const Vec3& xj = x[o];
        const Vec3 r = periodic ? world.domain.displacement(xi, xj) : Vec3(xj - xi);
        const double r2 = r.squaredNorm();
        if (r2 > 0.0) {
          const Vec3 x0 =
              periodic ? world.domain.displacement(reference_position_[k], reference_position_[o])
                       : Vec3(reference_position_[o] - reference_position_[k]);
          const Vec3 u =
              (deformation_[k] + deformation_[o] - 2.0 * Mat3::Identity()) * x0 - 2.0 * (r - x0);
          const double gamma = u.dot(r) / r2;
          const double c = 0.5 * (hourglass_coefficient_[k] + hourglass_coefficient_[o]) *
                           bond_w_[b] / x0.squaredNorm();
          energy += 0.125 * c * gamma * gamma * r2;  // half of phi: the pair is visited twice
          grad += (0.5 * c * gamma) * ((2.0 + gamma) * r - u);
          dfdf += (0.5 * c * gamma) * r * x0.transpose();
        }
      }
      if (damped) {
        const double coefficient =
            0.5 * damping * bond_w_[b] * (damping_coefficient_[k] + damping_coefficient_[o]);
        const Vec3 dv = (*v)[o] - (*v)[k];
        grad -= coefficient * dv;
        energy += 0.25 * h * coefficient * dv.squaredNorm();
      }
    }
    gradient[k] = grad;
    energy_gradient_f_[k] += dfdf;
  }
  return energy;
}

// Pass 3: the gradient through F, dE/dx_k = -G_k sum_j c_kj + sum_j G_j c_jk with G = dE/dF (the
// force f_k = V sum_j (P_k c_kj - P_j c_jk) of the stress alone).
void Elasticity::add_stress_gradient(std::vector<Vec3>& gradient) const {
  const auto m = static_cast<Index>(index_of_id_.size());
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) {
    if (!moves_[k]) continue;
    Vec3 g = -(energy_gradient_f_[k] * gradient_weight_sum_[k]);
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      g += energy_gradient_f_[bond_other_[b]] * bond_c_reverse_[b].cast<double>();
    }
    gradient[k] += g;
  }
}

}  // namespace mps
