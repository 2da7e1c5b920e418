#pragma once
// The pressure Poisson equation (Eq. 28) as a sparse linear system A p = b.
// Rows are the fluid and wall particles not on the free surface. With the MPS Laplacian (Eq. 21),
// divided by the density, the sign-flipped operator
//   A_ij = -a w_ij / rho_ij (j != i),  A_ii = sum_j a w_ij / rho_ij + kappa / dt^2,  a = 2d/(lambda
//   n0)
// is symmetric positive definite; b_i = gamma / dt^2 (n*_i - n0) / n0 (gamma capped at dt / tau
// with a relaxation time tau). rho_ij is the mean density
// of i and j, which keeps A symmetric between phases of different density.
#include <Eigen/SparseCore>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/neighbor_search.hpp"
#include "mps_sim/mps/pair_distances.hpp"
#include "mps_sim/pressure/capillary_pressure.hpp"
#include "mps_sim/pressure/pressure_settings.hpp"

namespace mps {

// The system's storage is plain vectors that keep their capacity from step to step, and A, b and
// p are Eigen views of them: the number of rows changes with the free surface at every step, and
// an Eigen::SparseMatrix or VectorXd of a new size reallocates, while these allocate only when
// the system outgrows every earlier one (no allocation in the step loop).
struct PpeSystem {
  Index rows() const { return static_cast<Index>(particle_of_row.size()); }
  // Column-major, full symmetric pattern, rows sorted within each column.
  Eigen::Map<const Eigen::SparseMatrix<double>> A() const {
    return {rows(),           rows(),      column_start[rows()], column_start.data(),
            row_index.data(), value.data()};
  }
  Eigen::Map<const Eigen::VectorXd> b() const { return view(rhs); }
  Eigen::Map<Eigen::VectorXd> p() { return view(solution); }  // holds the warm start on entry
  // The capillary pressure's system (same A): b from the surface's prescribed pressures alone,
  // and its solution. Empty if the scene has no capillary pressure.
  bool has_capillary() const { return !rhs_capillary.empty(); }
  Eigen::Map<const Eigen::VectorXd> b_capillary() const { return view(rhs_capillary); }
  Eigen::Map<Eigen::VectorXd> p_capillary() { return view(solution_capillary); }

  std::vector<int> column_start{0};  // rows() + 1 entries
  std::vector<int> row_index;
  std::vector<double> value;
  std::vector<double> rhs;
  std::vector<double> solution;
  std::vector<double> rhs_capillary;
  std::vector<double> solution_capillary;
  std::vector<Index> row_of_particle;  // -1 for particles not in the system
  std::vector<Index> particle_of_row;

 private:
  static Eigen::Map<const Eigen::VectorXd> view(const std::vector<double>& v) {
    return {v.data(), static_cast<Eigen::Index>(v.size())};
  }
  static Eigen::Map<Eigen::VectorXd> view(std::vector<double>& v) {
    return {v.data(), static_cast<Eigen::Index>(v.size())};
  }
};

// Builds A and b from the temporary number density (particles.number_density) and surface flags,
// and fills p with the previous pressures as the warm start. OpenMP over rows. distances: |r_ij|
// of the neighbour lists at the particles' positions. density, if given,
// holds each particle's density (the smoothed density of a multiphase scene); otherwise each
// particle has its material's. surface_pressure, if given and any, is what free-surface
// particles are held at: it makes the capillary system's b.
void assemble_ppe(const World& world, const NeighborSearch& neighbors,
                  const PairDistances& distances, const PressureSettings& settings, double dt,
                  PpeSystem& system, const std::vector<double>* density = nullptr,
                  const PrescribedSurfacePressure* surface_pressure = nullptr);

}  // namespace mps
