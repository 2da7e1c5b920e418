#include "mps_sim/effects/elasticity.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mps_sim/mps/kernel.hpp"

namespace mps {

namespace {
using Mat3 = Elasticity::Mat3;

// Von Mises equivalent of a symmetric tensor's deviator: sqrt(3/2 s:s) (stress), and the
// matching strain measure sqrt(2/3 e:e).
double deviator_norm(const Mat3& t) {
  const Mat3 s = t - t.trace() / 3.0 * Mat3::Identity();
  return std::sqrt(s.cwiseAbs2().sum());
}
// The gradient weights c_j of one particle's bonds X_j (weights w_j): F = sum_j x_j c_j^T
// reproduces the gradient of any field that is linear (quadratic = false) or quadratic (default)
// in the reference coordinates, by weighted least squares on the reference bonds. The linear form
// is the usual corrected kernel gradient c = w A^-1 X; it reads the strain at a surface particle
// from a one-sided neighbourhood centred about 0.6 l0 inside, so a bent plate of 8 particles comes
// out about 20 % too soft (measured); the quadratic fit removes that bias. A particle whose bonds
// do not determine the fit (too few, or all on one line) falls back to linear, then to none.
// min_rcond > 0 (refits after bonds broke) also rejects a fit whose moment matrix, on bonds scaled
// to unit length, has a reciprocal condition number below it: a particle left with a few bonds
// nearly on one line would otherwise get huge weights, and a huge, noisy F.
void fit_gradient_weights(const std::vector<Vec3>& X_in, const std::vector<double>& w,
                          bool quadratic, int d, std::vector<Vec3>& c, double min_rcond = 0.0) {
  const int q = quadratic ? (d == 2 ? 3 : 6) : 0;
  const auto n = static_cast<int>(X_in.size());
  c.assign(X_in.size(), Vec3::Zero());
  double scale = 1.0;
  if (min_rcond > 0.0) {
    scale = 0.0;
    for (const auto& x : X_in) scale = std::max(scale, x.norm());
    if (!(scale > 0.0)) return;
  }
  std::vector<Vec3> X = X_in;
  for (auto& x : X) x /= scale;
  const auto basis = [&](const Vec3& x, int terms) {
    Eigen::VectorXd b(d + terms);
    for (int a = 0; a < d; ++a) b[a] = x[a];
    int t = d;
    for (int a = 0; a < d && terms > 0; ++a) {
      for (int k = a; k < d; ++k) b[t++] = x[a] * x[k];
    }
    return b;
  };
  for (int terms : {q, 0}) {
    const int size = d + terms;
    Eigen::MatrixXd moment = Eigen::MatrixXd::Zero(size, size);
    for (int b = 0; b < n; ++b) {
      const Eigen::VectorXd v = basis(X[b], terms);
      moment += w[b] * v * v.transpose();
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(moment);
    // Scale-free rank test: the quadratic columns are O(l0^2) against O(l0) for linear ones.
    bool conditioned = true;
    if (min_rcond > 0.0 && n >= size) {
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(moment);
      const auto& sv = svd.singularValues();
      conditioned = sv[0] > 0.0 && sv[size - 1] >= min_rcond * sv[0];
    }
    if (n < size || !conditioned || qr.rank() < size || std::abs(qr.maxPivot()) <= 0.0) {
      if (terms == 0) break;
      continue;
    }
    Eigen::VectorXd e(size);
    bool ok = true;
    for (int b = 0; b < n && ok; ++b) {
      e = qr.solve(basis(X[b], terms));
      ok = e.allFinite();
      c[b] = Vec3::Zero();
      for (int a = 0; a < d; ++a) c[b][a] = w[b] * e[a] / scale;
    }
    if (ok) return;
  }
  c.assign(X.size(), Vec3::Zero());
}

}  // namespace

Elasticity::Elasticity(World& world, Settings settings) : settings_(std::move(settings)) {
  world.particles.add_scalar_field(kBondId, -1.0);
  world.particles.add_scalar_field(kVonMises, 0.0);
  world.particles.add_scalar_field(kStrain, 0.0);
  world.particles.add_scalar_field(kDamage, 0.0);
}

TimeStepLimit Elasticity::solid_time_step_limit(const World& world) const {
  TimeStepLimit limit;
  limit.reason = "elastic_wave";
  for (const auto& m : world.materials) {
    if (m.behaviour != Behaviour::ElasticSolid) continue;
    // The hourglass springs add about `hourglass` E of stiffness.
    const double modulus =
        m.lame_lambda() + 2.0 * m.shear_modulus() + settings_.hourglass * m.youngs_modulus;
    const double c = std::sqrt(modulus / m.density);
    limit.dt = std::min(limit.dt, settings_.courant * world.spacing / c);
  }
  if (settings_.damping > 0.0) {
    limit.dt = std::min(
        limit.dt, 0.5 * world.reference.lambda / (2.0 * world.dimension() * settings_.damping));
  }
  return limit;
}

// The reference configuration, from the positions at the first sub-step: bonds between solid
// particles, and to anchor particles, within the gradient radius.
void Elasticity::build_bonds(World& world, const NeighborSearch& neighbors) {
  auto& p = world.particles;
  const auto n = static_cast<Index>(p.size());
  const double re = world.re_gradient();
  const int d = world.dimension();
  std::vector<char> anchor_material(world.materials.size(), 0);
  for (const auto& a : settings_.anchors) anchor_material[world.material_index(a)] = 1;
  const auto near = [&](Index i, Index j) {
    return world.domain.displacement(p.position[i], p.position[j]).norm() < re;
  };

  // Ids: every solid particle, then every anchor particle within re of a solid one.
  auto& id = p.scalar_field(kBondId);
  std::fill(id.begin(), id.end(), -1.0);
  std::vector<Index> particle_of_id;
  for (Index i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::Solid) continue;
    id[i] = static_cast<double>(particle_of_id.size());
    particle_of_id.push_back(i);
  }
  const std::size_t solids = particle_of_id.size();
  stress_material_.clear();
  for (std::size_t k = 0; k < solids; ++k)
    stress_material_.push_back(p.material[particle_of_id[k]]);
  for (std::size_t k = 0; k < solids; ++k) {
    const Index i = particle_of_id[k];
    for (const Index* jp = neighbors.begin(i); jp != neighbors.end(i); ++jp) {
      const Index j = *jp;
      if (id[j] >= 0.0 || !anchor_material[p.material[j]] || !near(i, j)) continue;
      id[j] = static_cast<double>(particle_of_id.size());
      particle_of_id.push_back(j);
      stress_material_.push_back(p.material[i]);  // an anchor carries the stress of its solid
    }
  }
  const std::size_t m = particle_of_id.size();
  moves_.assign(m, 0);
  std::fill(moves_.begin(), moves_.begin() + static_cast<std::ptrdiff_t>(solids), 1);

  bond_start_.assign(m + 1, 0);
  bonds_.clear();
  n_reference_.assign(m, 0.0);
  trace_calibration_.assign(m, 0.0);
  laplacian_coefficient_.assign(m, 0.0);
  for (std::size_t k = 0; k < m; ++k) {
    const Index i = particle_of_id[k];
    double n_i = 0.0, inverse_sum = 0.0, wr2 = 0.0;
    for (const Index* jp = neighbors.begin(i); jp != neighbors.end(i); ++jp) {
      const Index j = *jp;
      if (id[j] < 0.0 || j == i) continue;
      const Vec3 x = world.domain.displacement(p.position[i], p.position[j]);
      const double r = x.norm();
      const double w = weight(r, re);
      if (w <= 0.0) continue;
      bonds_.push_back({static_cast<Index>(id[j]), x, w, Vec3::Zero(), -1});
      n_i += w;
      inverse_sum += re / r;
      wr2 += w * r * r;
    }
    bond_start_[k + 1] = static_cast<int>(bonds_.size());
    {
      std::vector<Vec3> X, c;
      std::vector<double> w;
      for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
        X.push_back(bonds_[b].X);
        w.push_back(bonds_[b].w);
      }
      fit_gradient_weights(X, w, settings_.quadratic_gradient, d, c);
      for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) bonds_[b].c = c[b - bond_start_[k]];
    }
    n_reference_[k] = n_i;
    trace_calibration_[k] = inverse_sum > 0.0 ? d * n_i / inverse_sum : 0.0;
    laplacian_coefficient_[k] = wr2 > 0.0 ? 2.0 * d / wr2 : 0.0;
  }
  // Each bond's reverse (bonds are mutual: same radius, both ends bonded).
  for (std::size_t k = 0; k < m; ++k) {
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      const Index o = bonds_[b].other;
      for (int c = bond_start_[o]; c < bond_start_[o + 1]; ++c) {
        if (bonds_[c].other == static_cast<Index>(k)) bonds_[b].reverse = c;
      }
    }
  }
  // The hot loops stream the bonds every sub-step: compact arrays in single precision (half the
  // memory traffic; the relative error it adds to F, ~1e-7, is far below strains of interest).
  const std::size_t nb = bonds_.size();
  bond_other_.resize(nb);
  bond_c_.resize(nb);
  bond_c_reverse_.resize(nb);
  bond_x0_.resize(nb);
  bond_w_.resize(nb);
  bond_reverse_.resize(nb);
  bond_intact_.assign(nb, 1);
  broken_of_id_.assign(m, 0);
  broken_total_ = 0;
  for (std::size_t b = 0; b < nb; ++b) {
    bond_reverse_[b] = bonds_[b].reverse;
    bond_other_[b] = bonds_[b].other;
    bond_c_[b] = bonds_[b].c.cast<float>();
    // Bonds are mutual (the same distance test from both ends); a missing reverse is not
    // expected, and counts as no force from the other end rather than a bad index.
    const int rev = bonds_[b].reverse;
    bond_c_reverse_[b] =
        rev >= 0 ? Eigen::Vector3f(bonds_[rev].c.cast<float>()) : Eigen::Vector3f::Zero();
    bond_x0_[b] = bonds_[b].X.cast<float>();
    bond_w_[b] = static_cast<float>(bonds_[b].w);
  }
  bonds_.clear();
  bonds_.shrink_to_fit();
  gradient_weight_sum_.assign(m, Vec3::Zero());
  for (std::size_t k = 0; k < m; ++k) sum_gradient_weights(static_cast<Index>(k));
  index_of_id_.resize(m);
  position_of_id_.resize(m);
  velocity_of_id_.resize(m);
  deformation_.assign(m, Mat3::Identity());
  piola_.assign(m, Mat3::Zero());
  // energy()'s reference positions and pair coefficients.
  reference_position_.resize(m);
  for (std::size_t k = 0; k < m; ++k) reference_position_[k] = p.position[particle_of_id[k]];
  energy_gradient_f_.assign(m, Mat3::Zero());
  volume_ = std::pow(world.spacing, d);
  damping_coefficient_.assign(m, 0.0);
  hourglass_coefficient_.assign(m, 0.0);
  for (std::size_t k = 0; k < m; ++k) update_pair_coefficients(world, static_cast<Index>(k));
  reference_laplacian_coefficient_ = laplacian_coefficient_;
}

double Elasticity::mass_of_id(const World& world, Index k) const {
  return world.materials[stress_material_[k]].density * volume_;
}

void Elasticity::update_pair_coefficients(const World& world, Index k) {
  const Material& mat = world.materials[stress_material_[k]];
  damping_coefficient_[k] = mat.density * laplacian_coefficient_[k];
  hourglass_coefficient_[k] =
      0.5 * settings_.hourglass * mat.youngs_modulus * volume_ / world.reference.n0_gradient;
}

void Elasticity::build_reference(World& world) {
  if (!bond_start_.empty()) return;
  NeighborSearch neighbors;
  neighbors.build(world.particles.position, world.domain, 1.001 * world.re_gradient());
  build_bonds(world, neighbors);
}

void Elasticity::begin_step(World& world, const NeighborSearch& neighbors) {
  if (bond_start_.empty()) build_bonds(world, neighbors);
  locate_ids(world);
  // Timed cuts due by the start of this step.
  for (; next_cut_ < settings_.cuts.size() && settings_.cuts[next_cut_].time <= world.time + 1e-12;
       ++next_cut_) {
    const auto& c = settings_.cuts[next_cut_];
    const int broken = cut(world, c.point, c.radius);
    pending_.push_back({world.time, "wall_cut",
                        "cut at t=" + std::to_string(c.time) + " s broke " +
                            std::to_string(broken) + " bond(s) within " +
                            std::to_string(1e3 * c.radius) + " mm",
                        c.point, static_cast<double>(broken)});
  }
}

// F_i and the stress P_i for every bonded id; the output fields too if outputs is set.
void Elasticity::update_deformation(World& world, bool outputs) {
  auto& p = world.particles;
  const int d = world.dimension();
  const double re = world.re_gradient();
  // The output fields (von Mises stress, strain, damage) are written at the last sub-step only.
  std::vector<double>* const von_mises = outputs ? &p.scalar_field(kVonMises) : nullptr;
  std::vector<double>* const strain = outputs ? &p.scalar_field(kStrain) : nullptr;
  std::vector<double>* const damage = outputs ? &p.scalar_field(kDamage) : nullptr;
  const auto m = static_cast<Index>(index_of_id_.size());
  const bool periodic = world.domain.any_periodic();
  const bool damped = settings_.damping > 0.0;
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) {
    const Index i = index_of_id_[k];
    position_of_id_[k] = i >= 0 ? p.position[i] : Vec3::Zero();
    if (damped) velocity_of_id_[k] = i >= 0 ? p.velocity[i] : Vec3::Zero();
  }
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) {
    const Vec3& xi = position_of_id_[k];
    // F = sum_j x_ij c_ij^T, accumulated column by column: as one Mat3 outer product per bond
    // the compiler built the product in memory and read it back (a stalled store forward, 70 %
    // of this loop's time under perf).
    Vec3 f0 = Vec3::Zero(), f1 = Vec3::Zero(), f2 = Vec3::Zero();
    double n_i = 0.0;
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      const Vec3& xj = position_of_id_[bond_other_[b]];
      const Vec3 x = periodic ? world.domain.displacement(xi, xj) : Vec3(xj - xi);
      const auto& c = bond_c_[b];  // c = 0 for a broken bond
      f0 += x * static_cast<double>(c[0]);
      f1 += x * static_cast<double>(c[1]);
      f2 += x * static_cast<double>(c[2]);
      if (settings_.strain_from_number_density && bond_intact_[b]) n_i += weight(x.norm(), re);
    }
    Mat3 f;
    f << f0, f1, f2;
    if (d == 2) f(2, 2) = 1.0;
    const Mat3 e = 0.5 * (f.transpose() * f - Mat3::Identity());  // Green-Lagrange strain
    double trace = e.trace();
    if (settings_.strain_from_number_density) {
      // Eq. 42 with i's own reference density and the calibration c_i (see the header).
      trace = n_i > 0.0 ? -trace_calibration_[k] * (n_i - n_reference_[k]) / n_i : 0.0;
    }
    const Material& mat = world.materials[stress_material_[k]];
    const Mat3 s = mat.lame_lambda() * trace * Mat3::Identity() + 2.0 * mat.shear_modulus() * e;
    deformation_[k] = f;
    piola_[k] = f * s;  // P = F S
    if (outputs && moves_[k])
      write_output_fields_of(k, index_of_id_[k], *von_mises, *strain, *damage);
  }
}

void Elasticity::write_output_fields_of(Index k, Index i, std::vector<double>& von_mises,
                                        std::vector<double>& strain,
                                        std::vector<double>& damage) const {
  const Mat3& f = deformation_[k];
  const double j = std::max(f.determinant(), 1e-12);
  const Mat3 cauchy = piola_[k] * f.transpose() / j;
  const Mat3 e = 0.5 * (f.transpose() * f - Mat3::Identity());
  von_mises[i] = std::sqrt(1.5) * deviator_norm(cauchy);
  strain[i] = std::sqrt(2.0 / 3.0) * deviator_norm(e);
  const int total = bond_start_[k + 1] - bond_start_[k];
  damage[i] = total > 0 ? static_cast<double>(broken_of_id_[k]) / total : 0.0;
}

void Elasticity::write_output_fields(World& world) const {
  auto& p = world.particles;
  auto& von_mises = p.scalar_field(kVonMises);
  auto& strain = p.scalar_field(kStrain);
  auto& damage = p.scalar_field(kDamage);
  const auto m = static_cast<Index>(index_of_id_.size());
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) {
    if (moves_[k]) write_output_fields_of(k, index_of_id_[k], von_mises, strain, damage);
  }
}

int Elasticity::break_overstretched_bonds(World& world) {
  if (!(settings_.rupture_strain > 0.0)) return 0;
  const std::vector<int> over = overstretched_bonds(world);
  if (over.empty()) return 0;
  const int broken = break_bonds(world, over, &ruptured_sum_);
  ruptured_in_step_ += broken;
  return broken;
}

void Elasticity::add_solid_acceleration(const SolidContext& ctx, std::vector<Vec3>& acc) {
  World& world = ctx.world;
  auto& p = world.particles;
  if (ctx.substep == 0 || bond_start_.empty()) begin_step(world, ctx.neighbors);
  break_overstretched_bonds(world);
  update_deformation(world, ctx.substep + 1 == ctx.substeps);

  const double n0 = world.reference.n0_gradient;
  const double hourglass = settings_.hourglass;
  const double damping = settings_.damping;
  const bool periodic = world.domain.any_periodic();
  const auto m = static_cast<Index>(index_of_id_.size());
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) {
    if (!moves_[k]) continue;
    const Index i = index_of_id_[k];
    const Vec3& xi = position_of_id_[k];
    const Material& mat = world.materials[p.material[i]];
    // f_i = V sum_j (P_i c_ij - P_j c_ji): minus the gradient of the stored energy; the first
    // sum is P_i sum_j c_ij, one product per particle instead of one per bond.
    Vec3 stress_force = piola_[k] * gradient_weight_sum_[k];
    Vec3 hourglass_force = Vec3::Zero(), damping_force = Vec3::Zero();
    const Vec3& vi = velocity_of_id_[k];
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      const Index o = bond_other_[b];
      stress_force -= piola_[o] * bond_c_reverse_[b].cast<double>();
      if (!bond_intact_[b]) continue;
      if (hourglass > 0.0) {
        // The bond's deviation from what the two deformation gradients predict, along the bond.
        const Vec3& xj = position_of_id_[o];
        const Vec3 x = periodic ? world.domain.displacement(xi, xj) : Vec3(xj - xi);
        // (gap . x / r) along x / r, over |X|^2: one division, no square root.
        const double r2 = x.squaredNorm();
        if (r2 > 0.0) {
          const Vec3 x0 = bond_x0_[b].cast<double>();
          const double gap = ((deformation_[k] + deformation_[o]) * x0 - 2.0 * x).dot(x);
          hourglass_force -= (bond_w_[b] * gap / (r2 * x0.squaredNorm())) * x;
        }
      }
      if (damping > 0.0) damping_force += bond_w_[b] * (velocity_of_id_[o] - vi);
    }
    acc[i] += stress_force / mat.density +
              (0.5 * hourglass * mat.youngs_modulus / (mat.density * n0)) * hourglass_force +
              (damping * laplacian_coefficient_[k]) * damping_force;
  }
}

void Elasticity::locate_ids(World& world) {
  const auto& p = world.particles;
  const auto& id = p.scalar_field(kBondId);
  std::fill(index_of_id_.begin(), index_of_id_.end(), -1);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (id[i] >= 0.0) index_of_id_[static_cast<std::size_t>(id[i])] = static_cast<Index>(i);
  }
  // Particles that left the domain (Stepper::remove_escaped) are gone with their bonds.
  std::vector<int> lost;
  const auto m = static_cast<Index>(index_of_id_.size());
  for (Index k = 0; k < m; ++k) {
    if (index_of_id_[k] >= 0 || !moves_[k]) continue;
    moves_[k] = 0;
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      if (bond_intact_[b]) lost.push_back(b);
    }
  }
  if (!lost.empty()) break_bonds(world, lost, nullptr);
}

std::vector<int> Elasticity::overstretched_bonds(const World& world) const {
  const auto& x = world.particles.position;
  const auto m = static_cast<Index>(index_of_id_.size());
  const double limit2 = (1.0 + settings_.rupture_strain) * (1.0 + settings_.rupture_strain);
  const bool periodic = world.domain.any_periodic();
  bool any = false;
#pragma omp parallel for schedule(static) reduction(|| : any)
  for (Index k = 0; k < m; ++k) {
    if (index_of_id_[k] < 0) continue;  // gone: no intact bonds
    const Vec3& xi = x[index_of_id_[k]];
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      if (!bond_intact_[b]) continue;
      const Vec3& xj = x[index_of_id_[bond_other_[b]]];
      const double r2 =
          (periodic ? world.domain.displacement(xi, xj) : Vec3(xj - xi)).squaredNorm();
      any = any || r2 > limit2 * bond_x0_[b].cast<double>().squaredNorm();
    }
  }
  std::vector<int> over;
  if (!any) return over;
  for (Index k = 0; k < m; ++k) {  // rare: collect them serially
    if (index_of_id_[k] < 0) continue;
    const Vec3& xi = x[index_of_id_[k]];
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      if (!bond_intact_[b] || bond_other_[b] < k) continue;  // each bond once
      const Vec3& xj = x[index_of_id_[bond_other_[b]]];
      const double r2 =
          (periodic ? world.domain.displacement(xi, xj) : Vec3(xj - xi)).squaredNorm();
      if (r2 > limit2 * bond_x0_[b].cast<double>().squaredNorm()) over.push_back(b);
    }
  }
  return over;
}

int Elasticity::break_bonds(World& world, const std::vector<int>& list, Vec3* sum) {
  const auto& x = world.particles.position;
  std::vector<Index> touched;
  int broken = 0;
  for (const int b : list) {
    if (!bond_intact_[b]) continue;
    Index k = static_cast<Index>(std::upper_bound(bond_start_.begin(), bond_start_.end(), b) -
                                 bond_start_.begin()) -
              1;  // the id that owns bond b
    const Index o = bond_other_[b];
    bond_intact_[b] = 0;
    ++broken_of_id_[k];
    touched.push_back(k);
    const int rev = bond_reverse_[b];
    if (rev >= 0 && bond_intact_[rev]) {
      bond_intact_[rev] = 0;
      ++broken_of_id_[o];
    }
    touched.push_back(o);
    ++broken;
    if (sum) {
      const Vec3& xi = x[index_of_id_[k]];
      *sum += xi + 0.5 * world.domain.displacement(xi, x[index_of_id_[o]]);
    }
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  const int d = world.dimension();
  const double re = world.re_gradient();
  for (const Index k : touched) {
    refit(k, d, re);
    update_pair_coefficients(world, k);
  }
  // c_ji of every bond pointing at a refitted id.
  for (const Index k : touched) {
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      const int rev = bond_reverse_[b];
      if (rev >= 0) bond_c_reverse_[rev] = bond_c_[b];
    }
  }
  broken_total_ += static_cast<std::size_t>(broken);
  return broken;
}

void Elasticity::refit(Index k, int d, double re) {
  std::vector<Vec3> X, c;
  std::vector<double> w;
  double n_i = 0.0, inverse_sum = 0.0, wr2 = 0.0;
  for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
    if (!bond_intact_[b]) continue;
    X.push_back(bond_x0_[b].cast<double>());
    w.push_back(bond_w_[b]);
    const double r = X.back().norm();
    n_i += w.back();
    inverse_sum += re / r;
    wr2 += w.back() * r * r;
  }
  fit_gradient_weights(X, w, settings_.quadratic_gradient, d, c, 1e-3);
  std::size_t q = 0;
  for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
    bond_c_[b] = bond_intact_[b] ? Eigen::Vector3f(c[q++].cast<float>()) : Eigen::Vector3f::Zero();
  }
  sum_gradient_weights(k);
  n_reference_[k] = n_i;
  trace_calibration_[k] = inverse_sum > 0.0 ? d * n_i / inverse_sum : 0.0;
  laplacian_coefficient_[k] = wr2 > 0.0 ? 2.0 * d / wr2 : 0.0;
}

void Elasticity::sum_gradient_weights(Index k) {
  Vec3 sum = Vec3::Zero();
  for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) sum += bond_c_[b].cast<double>();
  gradient_weight_sum_[k] = sum;
}

int Elasticity::cut(World& world, const Vec3& point, double radius) {
  if (!point.allFinite()) throw std::invalid_argument("cut point must be finite");
  if (!(radius > 0.0) || !std::isfinite(radius)) {
    throw std::invalid_argument("cut radius must be > 0 and finite");
  }
  build_reference(world);  // no step yet: the bonds of the configuration now
  locate_ids(world);
  Vec3 c = point;
  if (world.dimension() == 2) c.z() = 0.0;
  const auto& x = world.particles.position;
  const double r2 = radius * radius;
  std::vector<int> list;
  const auto m = static_cast<Index>(index_of_id_.size());
  for (Index k = 0; k < m; ++k) {
    if (index_of_id_[k] < 0) continue;
    const Vec3& xi = x[index_of_id_[k]];
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      if (!bond_intact_[b] || bond_other_[b] < k) continue;
      // The distance from the cut point to the bond's segment [x_i, x_j].
      const Vec3 to_c = world.domain.displacement(xi, c);
      const Vec3 bond = world.domain.displacement(xi, x[index_of_id_[bond_other_[b]]]);
      const double s = std::clamp(to_c.dot(bond) / bond.squaredNorm(), 0.0, 1.0);
      if ((to_c - s * bond).squaredNorm() <= r2) list.push_back(b);
    }
  }
  return break_bonds(world, list, nullptr);
}

void Elasticity::end_step(const EffectContext& ctx, EventLog& events) {
  const double t = ctx.world.time + ctx.dt;  // the state after this step
  for (const auto& e : pending_) events.emit(t, e.type, e.message, e.position, e.count);
  pending_.clear();
  if (ruptured_in_step_ > 0) {
    events.emit(t, "wall_ruptured",
                std::to_string(ruptured_in_step_) + " bond(s) stretched beyond rupture_strain " +
                    std::to_string(settings_.rupture_strain) + " broke",
                ruptured_sum_ / ruptured_in_step_, static_cast<double>(ruptured_in_step_));
  }
  ruptured_in_step_ = 0;
  ruptured_sum_.setZero();
}

}  // namespace mps
