#include "mps_sim/pressure/ppe_system.hpp"

#include <algorithm>

#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/mps/operators.hpp"

namespace mps {

void assemble_ppe(const World& world, const NeighborSearch& neighbors,
                  const PairDistances& distances, const PressureSettings& settings, double dt,
                  PpeSystem& system, const std::vector<double>* density,
                  const PrescribedSurfacePressure* prescribed) {
  const auto& p = world.particles;
  const auto n = static_cast<Index>(p.size());
  const double re = world.re_laplacian();
  const double n0 = world.reference.n0_number_density;
  const double a =
      2.0 * world.dimension() / (world.reference.lambda * world.reference.n0_laplacian);
  const double inv_dt2 = 1.0 / (dt * dt);
  const bool mixed = settings.source == PressureSettings::Source::Mixed;
  // The relaxation, capped at dt / tau if a relaxation time is given (see PressureSettings).
  const double gamma = settings.relaxation_time > 0.0
                           ? std::min(settings.relaxation, dt / settings.relaxation_time)
                           : settings.relaxation;
  const MpsOperators ops(world, neighbors);
  const auto rho = [&](Index i) {
    return density != nullptr ? (*density)[i] : world.materials[p.material[i]].density;
  };

  auto& row = system.row_of_particle;
  auto& part = system.particle_of_row;
  row.assign(n, -1);
  part.clear();
  for (Index i = 0; i < n; ++i) {
    if (in_pressure_equation(p.kind[i]) && !p.on_surface[i]) {
      row[i] = static_cast<Index>(part.size());
      part.push_back(i);
    }
  }
  const auto m = static_cast<Index>(part.size());

  // Column k of A is particle part[k]; its non-zeros are itself and its in-system neighbours
  // within the Laplacian radius. Neighbours on the free surface (p = 0) enter the diagonal only;
  // their prescribed pressure (Laplace's and the polymer's n.tau.n, if any) the capillary
  // system's b.
  // The compressed column storage is written directly: one thread per column, rows sorted.
  const PrescribedSurfacePressure none(p, {});
  const PrescribedSurfacePressure& surface_pressure = prescribed != nullptr ? *prescribed : none;
  const std::vector<double>* capillary =
      p.has_field(kCapillaryPressure) ? &p.scalar_field(kCapillaryPressure) : nullptr;
  // j's weight from i, if j is in the pressure equation and within the Laplacian radius; r: |r_ij|.
  auto in_system_neighbor = [&](Index j, double r, double& w) {
    if (!in_pressure_equation(p.kind[j])) return false;
    w = weight(r, re);
    return w > 0.0;
  };
  system.column_start.resize(m + 1);
  system.column_start[0] = 0;
#pragma omp parallel for schedule(dynamic, 256)
  for (Index k = 0; k < m; ++k) {
    const Index i = part[k];
    int c = 1;
    double w = 0.0;
    const double* r = distances.begin(i);
    for (const Index* jp = neighbors.begin(i); jp != neighbors.end(i); ++jp, ++r) {
      if (row[*jp] >= 0 && in_system_neighbor(*jp, *r, w)) ++c;
    }
    system.column_start[k + 1] = c;
  }
  for (Index k = 0; k < m; ++k) system.column_start[k + 1] += system.column_start[k];
  system.row_index.resize(system.column_start[m]);
  system.value.resize(system.column_start[m]);
  int* inner = system.row_index.data();
  double* value = system.value.data();
  system.rhs.resize(m);
  system.solution.resize(m);
  system.rhs_capillary.resize(surface_pressure.any() ? m : 0);
  system.solution_capillary.resize(surface_pressure.any() ? m : 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index k = 0; k < m; ++k) {
    const Index i = part[k];
    const double rho_i = rho(i);
    double diag = settings.compressibility * inv_dt2;  // same units as a w / rho (m/kg)
    int pos = system.column_start[k];
    const int diag_pos = pos++;
    double w = 0.0;
    double surface_term = 0.0;
    const double* r = distances.begin(i);
    for (const Index* jp = neighbors.begin(i); jp != neighbors.end(i); ++jp, ++r) {
      const Index j = *jp;
      if (!in_system_neighbor(j, *r, w)) continue;
      const double rho_ij = 0.5 * (rho_i + rho(j));
      const double c = a * w / rho_ij;
      diag += c;
      if (row[j] >= 0) {
        inner[pos] = row[j];
        value[pos++] = -c;
      } else if (surface_pressure.any()) {
        surface_term += c * surface_pressure(j);
      }
    }
    inner[diag_pos] = k;
    value[diag_pos] = diag;
    // Sort the column's entries by row (CHOLMOD and Eigen expect sorted columns).
    const int begin = system.column_start[k], end = system.column_start[k + 1];
    for (int x = begin + 1; x < end; ++x) {
      const int r = inner[x];
      const double v = value[x];
      int y = x - 1;
      for (; y >= begin && inner[y] > r; --y) {
        inner[y + 1] = inner[y];
        value[y + 1] = value[y];
      }
      inner[y + 1] = r;
      value[y + 1] = v;
    }
    system.rhs[k] = gamma * inv_dt2 * (p.number_density[i] - n0) / n0;
    if (mixed) system.rhs[k] -= ops.divergence(i, p.velocity) / dt;
    if (surface_pressure.any()) {
      system.rhs_capillary[k] = surface_term;
      system.solution_capillary[k] = capillary != nullptr ? (*capillary)[i] : 0.0;
    }
    system.solution[k] = p.pressure[i];
  }
}

}  // namespace mps
