#pragma once
// Options of the pressure step (Eq. 28) and the usual MPS stabilisers, with their defaults.

namespace mps {

struct PressureSettings {
  enum class Solver { Cholmod, Cg };
  enum class Preconditioner { Jacobi, IncompleteCholesky, Amg };
  enum class Detector { NumberDensity, Occupancy };
  enum class Source { Density, Mixed };
  enum class MultiphaseGradient { Smoothed, Pairwise };

  Solver solver = Solver::Cg;  // direct (CHOLMOD) or conjugate gradient
  // cg only: Jacobi (default: the same accuracy as incomplete Cholesky at about half the cost
  // on the shipped scenes, measured by mps_accuracy), incomplete Cholesky or AMG (hypre's
  // BoomerAMG: iterations nearly independent of the particle count, for large 3D scenes).
  Preconditioner preconditioner = Preconditioner::Jacobi;
  double tolerance = 1e-8;  // cg: relative residual |b - Ap| / |b|
  int max_iterations = 2000;
  // Free-surface threshold beta: n* < beta n0 => p = 0 (Dirichlet). Chapter and sample code: 0.97.
  double surface_threshold = 0.97;
  // Which detector (see SurfaceDetector): the chapter's number density or the occupancy, and
  // the latter's threshold.
  Detector surface_detector = Detector::NumberDensity;
  double surface_occupancy = 0.8;
  // Relaxation gamma of the source term, b = gamma/dt^2 (n* - n0)/n0. Koshizuka's sample code: 0.2.
  double relaxation = 0.2;
  // Relaxation time tau (s) of the density error: > 0 caps gamma at dt / tau, so that the
  // velocity a density error makes, about gamma l0 (n* - n0) / (n0 dt), no longer grows as dt
  // shrinks (a rollback made a light phase's kick larger). 0 (default): gamma alone.
  double relaxation_time = 0.0;
  // Compressibility kappa (1/Pa), adds kappa/dt^2 on the diagonal. Koshizuka's sample
  // code uses 0.45e-9 (water). It also makes closed fluid regions (no free surface) well posed.
  double compressibility = 0.45e-9;
  // Source term: Density is Eq. 28 of the chapter; Mixed adds the velocity divergence,
  // b = -div(u*)/dt + gamma/dt^2 (n* - n0)/n0 (Tanaka & Masunaga 2010), smoother pressure; use it
  // with a small relaxation (0.01-0.05).
  Source source = Source::Density;
  bool clamp_negative = true;             // p < 0 -> 0 after the solve (sample code)
  bool minimum_pressure_gradient = true;  // grad p with p_j - min_j p_j (sample code, stable)
  // Pressure force between fluids of different density: Smoothed (default) divides the
  // gradient by the particle's smoothed density; Pairwise divides each pair's term by the
  // PPE's pair density rho_ij (consistent with the Laplacian of Eq. 28 divided by the density)
  // and gives the minimum-pressure form to the heaviest fluid only, lighter fluids the plain
  // p_j - p_i (the stabiliser's water-scale push would fling air). Single-phase scenes: unused.
  MultiphaseGradient multiphase_gradient = MultiphaseGradient::Smoothed;
};

}  // namespace mps
