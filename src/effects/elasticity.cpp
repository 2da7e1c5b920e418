#include "mps_sim/effects/elasticity.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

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
}  // namespace

std::unique_ptr<Effect> Elasticity::create(const ParamReader& params, World& world) {
  params.expect_keys(
      {"type", "volumetric_strain", "gradient", "hourglass", "damping", "courant", "anchors"});
  Settings s;
  const std::string trace = params.text("volumetric_strain", "deformation_gradient");
  if (trace != "deformation_gradient" && trace != "number_density") {
    params.fail("volumetric_strain",
                "expected deformation_gradient or number_density (got '" + trace + "')");
  }
  s.strain_from_number_density = trace == "number_density";
  const std::string gradient = params.text("gradient", "quadratic");
  if (gradient != "quadratic" && gradient != "linear") {
    params.fail("gradient", "expected quadratic or linear (got '" + gradient + "')");
  }
  s.quadratic_gradient = gradient == "quadratic";
  s.hourglass = params.number("hourglass", s.hourglass);
  if (s.hourglass < 0.0) params.fail("hourglass", "must be >= 0");
  s.damping = params.number("damping", s.damping);
  if (s.damping < 0.0) params.fail("damping", "must be >= 0 (m^2/s)");
  s.courant = params.positive("courant", s.courant);
  if (s.courant > 1.0) params.fail("courant", "must be <= 1 (explicit elastic waves)");
  s.anchors = params.names("anchors");
  for (const auto& a : s.anchors) {
    const Index m = world.material_index(a);
    if (m < 0) params.fail("anchors", "unknown material '" + a + "'");
    if (world.materials[m].behaviour != Behaviour::FixedWall) {
      params.fail("anchors", "anchor material '" + a + "' must be a fixed_wall");
    }
  }
  bool any = false;
  for (const auto& m : world.materials) any = any || m.behaviour == Behaviour::ElasticSolid;
  if (!any) params.fail("type", "elasticity needs a material with behaviour elastic_solid");
  return std::make_unique<Elasticity>(world, std::move(s));
}

Elasticity::Elasticity(World& world, Settings settings) : settings_(std::move(settings)) {
  world.particles.add_scalar_field(kBondId, -1.0);
  world.particles.add_scalar_field(kVonMises, 0.0);
  world.particles.add_scalar_field(kStrain, 0.0);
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
    gradient_weights(static_cast<Index>(k), d);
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
  for (std::size_t b = 0; b < nb; ++b) {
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
  index_of_id_.resize(m);
  position_of_id_.resize(m);
  deformation_.assign(m, Mat3::Identity());
  piola_.assign(m, Mat3::Zero());
}

// The gradient weights c_ij of id k: F_k = sum_j x_kj c_kj^T reproduces the gradient of any
// field that is linear (option linear) or quadratic (quadratic, default) in the reference
// coordinates, by weighted least squares on the reference bonds. The linear form is the usual
// corrected kernel gradient c = w A^-1 X; it reads the strain at a surface particle from a
// one-sided neighbourhood centred about 0.6 l0 inside, so a bent plate of 8 particles comes out
// about 20 % too soft (measured); the quadratic fit removes that bias. A particle whose bonds do
// not determine the fit (too few, or all on one line) falls back to linear, then to none.
void Elasticity::gradient_weights(Index k, int d) {
  const int q = settings_.quadratic_gradient ? (d == 2 ? 3 : 6) : 0;
  const auto basis = [&](const Vec3& x, int terms) {
    Eigen::VectorXd b(d + terms);
    for (int a = 0; a < d; ++a) b[a] = x[a];
    int t = d;
    for (int a = 0; a < d && terms > 0; ++a) {
      for (int c = a; c < d; ++c) b[t++] = x[a] * x[c];
    }
    return b;
  };
  for (int terms : {q, 0}) {
    const int size = d + terms;
    Eigen::MatrixXd moment = Eigen::MatrixXd::Zero(size, size);
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      const Eigen::VectorXd v = basis(bonds_[b].X, terms);
      moment += bonds_[b].w * v * v.transpose();
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(moment);
    // Scale-free rank test: the quadratic columns are O(l0^2) against O(l0) for linear ones.
    if (bond_start_[k + 1] - bond_start_[k] < size || qr.rank() < size ||
        std::abs(qr.maxPivot()) <= 0.0) {
      if (terms == 0) break;
      continue;
    }
    Eigen::VectorXd e(size);
    bool ok = true;
    for (int b = bond_start_[k]; b < bond_start_[k + 1] && ok; ++b) {
      e = qr.solve(basis(bonds_[b].X, terms));
      ok = e.allFinite();
      bonds_[b].c = Vec3::Zero();
      for (int a = 0; a < d; ++a) bonds_[b].c[a] = bonds_[b].w * e[a];
    }
    if (ok) return;
  }
  for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) bonds_[b].c.setZero();
}

// F_i and the stress P_i for every bonded id; the output fields too if outputs is set.
void Elasticity::update_deformation(World& world, bool outputs) {
  auto& p = world.particles;
  const int d = world.dimension();
  const double re = world.re_gradient();
  auto& von_mises = p.scalar_field(kVonMises);
  auto& strain = p.scalar_field(kStrain);
  const auto m = static_cast<Index>(index_of_id_.size());
  const bool periodic = world.domain.any_periodic();
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) position_of_id_[k] = p.position[index_of_id_[k]];
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) {
    const Vec3& xi = position_of_id_[k];
    Mat3 sum = Mat3::Zero();
    double n_i = 0.0;
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      const Vec3& xj = position_of_id_[bond_other_[b]];
      const Vec3 x = periodic ? world.domain.displacement(xi, xj) : Vec3(xj - xi);
      sum += x * bond_c_[b].cast<double>().transpose();
      if (settings_.strain_from_number_density) n_i += weight(x.norm(), re);
    }
    Mat3 f = sum;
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
    if (outputs && moves_[k]) {
      const Index i = index_of_id_[k];
      const double j = std::max(f.determinant(), 1e-12);
      const Mat3 cauchy = piola_[k] * f.transpose() / j;
      von_mises[i] = std::sqrt(1.5) * deviator_norm(cauchy);
      strain[i] = std::sqrt(2.0 / 3.0) * deviator_norm(e);
    }
  }
}

void Elasticity::add_solid_acceleration(const SolidContext& ctx, std::vector<Vec3>& acc) {
  World& world = ctx.world;
  auto& p = world.particles;
  if (bond_start_.empty()) build_bonds(world, ctx.neighbors);
  if (ctx.substep == 0) {  // where each id is now (particles are reordered between steps)
    const auto& id = p.scalar_field(kBondId);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (id[i] >= 0.0) index_of_id_[static_cast<std::size_t>(id[i])] = static_cast<Index>(i);
    }
  }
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
    Vec3 stress_force = Vec3::Zero(), hourglass_force = Vec3::Zero(), damping_force = Vec3::Zero();
    for (int b = bond_start_[k]; b < bond_start_[k + 1]; ++b) {
      const Index o = bond_other_[b];
      // f_i = V sum_j (P_i c_ij - P_j c_ji): minus the gradient of the stored energy.
      stress_force +=
          piola_[k] * bond_c_[b].cast<double>() - piola_[o] * bond_c_reverse_[b].cast<double>();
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
      if (damping > 0.0)
        damping_force += bond_w_[b] * (p.velocity[index_of_id_[o]] - p.velocity[i]);
    }
    acc[i] += stress_force / mat.density +
              (0.5 * hourglass * mat.youngs_modulus / (mat.density * n0)) * hourglass_force +
              (damping * laplacian_coefficient_[k]) * damping_force;
  }
}

}  // namespace mps
