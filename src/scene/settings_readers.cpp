#include "mps_sim/scene/settings_readers.hpp"

namespace mps {

namespace {

// The block `key` of the scene read into a settings struct (its defaults if absent).
template <class S>
S read_block(const ParamReader& scene, const char* key, const KeyTable<S>& keys) {
  S s;
  if (scene.has(key)) keys.read(scene.child(key), s);
  return s;
}

}  // namespace

const KeyTable<TimeStepSettings>& time_step_keys() {
  using S = TimeStepSettings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("time_step",
                  "The time step: fixed, or adaptive from the Courant number and the limits of the "
                  "listed effects (viscous, capillary, elastic, ...).");
    k.choice("mode", &S::adaptive, {{"fixed", false}, {"adaptive", true}},
             "fixed: dt every step; adaptive: the largest step every limit allows");
    k.number("dt", &S::dt, "s", Range::positive(), "the step (fixed), or the largest (adaptive)")
        .required_if([](const S& s) { return !s.adaptive; }, "mode: fixed");
    k.number("max_dt", &S::dt, "s", Range::positive(), "the largest step (instead of dt)")
        .when([](const S& s) { return s.adaptive; }, "mode: adaptive")
        .default_is("dt");
    k.number("courant", &S::courant, "", Range::positive_at_most(2.0),
             "adaptive: max|u| dt / l0 at most this, over fluid, solid and tool particles");
    k.number("min_dt", &S::min_dt, "s", Range::positive(),
             "a step that must shrink below this fails the run");
    return k;
  }();
  return keys;
}

const KeyTable<PressureSettings>& pressure_keys() {
  using S = PressureSettings;
  using Solver = PressureSettings::Solver;
  using Preconditioner = PressureSettings::Preconditioner;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("pressure",
                  "The pressure Poisson equation (Eq. 28), its solver and the usual MPS "
                  "stabilisers.");
    k.choice("solver", &S::solver, {{"cholmod", Solver::Cholmod}, {"cg", Solver::Cg}},
             "direct (SuiteSparse CHOLMOD) or conjugate gradient, warm-started");
    k.choice("preconditioner", &S::preconditioner,
             {{"jacobi", Preconditioner::Jacobi},
              {"incomplete_cholesky", Preconditioner::IncompleteCholesky},
              {"amg", Preconditioner::Amg}},
             "cg: diagonal, incomplete Cholesky or algebraic multigrid (hypre BoomerAMG)");
    k.number("tolerance", &S::tolerance, "", Range::positive(),
             "cg: relative residual |b - Ap| / |b|");
    k.integer("max_iterations", &S::max_iterations, Range::at_least(1), "cg: iteration limit");
    k.number("surface_threshold", &S::surface_threshold, "", Range::open(0.0, 1.0),
             "beta: n* < beta n0 marks a free-surface particle (p = 0)");
    k.choice("surface_detector", &S::surface_detector,
             {{"number_density", PressureSettings::Detector::NumberDensity},
              {"occupancy", PressureSettings::Detector::Occupancy}},
             "the chapter's n* < beta n0, or the occupancy of the neighbourhood");
    k.number(
        "surface_occupancy", &S::surface_occupancy, "", Range::open(0.0, 1.0),
        "occupancy: the share of a full neighbourhood below which a particle is on the surface");
    k.number("relaxation", &S::relaxation, "", Range::positive(),
             "gamma of the source term gamma / dt^2 (n* - n0) / n0");
    k.number("compressibility", &S::compressibility, "1/Pa", Range::at_least(0.0),
             "kappa / dt^2 on the diagonal (also makes closed fluid regions well posed)");
    k.flag("clamp_negative", &S::clamp_negative, "negative pressures set to 0 after the solve");
    k.flag("minimum_pressure_gradient", &S::minimum_pressure_gradient,
           "gradient of p_j - min_j p_j (stable) instead of p_j - p_i");
    k.choice("source", &S::source,
             {{"density", PressureSettings::Source::Density},
              {"mixed", PressureSettings::Source::Mixed}},
             "density: Eq. 28; mixed: adds -div(u*) / dt (use a small relaxation)");
    k.number("relaxation_time", &S::relaxation_time, "s", Range::at_least(0.0).because("0: off"),
             "caps gamma at dt / relaxation_time, so a density error's kick does not grow as dt "
             "shrinks");
    k.choice("multiphase_gradient", &S::multiphase_gradient,
             {{"smoothed", PressureSettings::MultiphaseGradient::Smoothed},
              {"pairwise", PressureSettings::MultiphaseGradient::Pairwise}},
             "fluids of different density: the smoothed density, or the PPE's pair density");
    return k;
  }();
  return keys;
}

const KeyTable<CollisionSettings>& collision_keys() {
  using S = CollisionSettings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("collision",
                  "Particle collision (Koshizuka's sample code): approaching pairs closer than a "
                  "distance exchange momentum.");
    k.flag("enabled", &S::enabled, "collide at all");
    k.number("distance", &S::distance, "l0", Range::positive(), "between fluid particles");
    k.number("solid_distance", &S::solid_distance, "l0", Range::positive(),
             "fluid against elastic-solid particles");
    k.number("light_distance", &S::light_distance, "l0",
             Range::at_least(0.0).because("0: distance"),
             "between particles of a fluid lighter than the heaviest");
    k.number("restitution", &S::restitution, "", Range::closed(0.0, 1.0),
             "coefficient of restitution");
    k.flag("wall_push_out", &S::wall_push_out,
           "move fluid particles closer than distance to a wall or tool back out");
    return k;
  }();
  return keys;
}

const KeyTable<ShiftingSettings>& shifting_keys() {
  using S = ShiftingSettings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("shifting",
                  "Fickian particle shifting (Lind et al. 2012) after the pressure correction.");
    k.choice(
        "method", &S::method,
        {{"none", ShiftingSettings::Method::None}, {"fickian", ShiftingSettings::Method::Fickian}},
        "none: no shift");
    k.number("coefficient", &S::coefficient, "",
             Range::positive_at_most(0.5).because("larger overshoots the lattice"),
             "A in dr = -A l0^2 grad C");
    k.number("max_shift", &S::max_shift, "l0", Range::positive_at_most(0.5),
             "cap of |dr| per step");
    k.flag("free_surface", &S::free_surface,
           "shift only tangentially on and next to the free surface");
    k.names("fields", &S::fields,
            "scalar fields carried by the shift's Taylor step (the velocity always is)")
        .default_is("every effect's state");
    return k;
  }();
  return keys;
}

const KeyTable<NeighborSettings>& neighbor_keys() {
  using S = NeighborSettings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("neighbors", "The neighbour lists (a cell grid), reused while valid.");
    k.number("skin", &S::skin, "l0", Range::at_least(0.0),
             "extra search radius; the lists are rebuilt once a particle moved half of it");
    k.integer("reorder_interval", &S::reorder_interval, Range::any(),
              "sort the particles by cell every this many steps (0: never)");
    return k;
  }();
  return keys;
}

const KeyTable<StabilitySettings>& stability_keys() {
  using S = StabilitySettings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("stability",
                  "A step that leaves these bounds (or NaN/Inf) is rolled back and retried with "
                  "half the time step.");
    k.number("max_courant", &S::max_courant, "", Range::positive(),
             "max|u| dt / l0 after a step at most this");
    k.number("max_speed", &S::max_speed, "m/s", Range::positive(),
             "no particle faster than this (also bounds the automatic domain)");
    k.integer("max_rollbacks", &S::max_rollbacks, Range::any(),
              "halvings of one step before the run fails");
    return k;
  }();
  return keys;
}

const KeyTable<KernelRadii>& kernel_keys() {
  using S = KernelRadii;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("kernel", "Radii of influence of the MPS operators (Eq. 17-22).");
    const Range more_than_one = Range::above(1.0);
    k.number("number_density_radius", &S::number_density, "l0", more_than_one,
             "number density, free surface, PPE source");
    k.number("gradient_radius", &S::gradient, "l0", more_than_one, "gradient (Eq. 19)");
    k.number("laplacian_radius", &S::laplacian, "l0", more_than_one,
             "Laplacian (Eq. 21), viscosity and PPE");
    return k;
  }();
  return keys;
}

StepperSettings read_stepper_settings(const ParamReader& scene) {
  StepperSettings settings;
  settings.time_step = read_block(scene, "time_step", time_step_keys());
  settings.pressure = read_block(scene, "pressure", pressure_keys());
  settings.collision = read_block(scene, "collision", collision_keys());
  settings.shifting = read_block(scene, "shifting", shifting_keys());
  if (scene.has("shifting") && scene.child("shifting").has("fields")) {
    settings.shifting.fields_from_effects = false;
  }
  settings.neighbors = read_block(scene, "neighbors", neighbor_keys());
  settings.stability = read_block(scene, "stability", stability_keys());
  return settings;
}

KernelRadii read_kernel(const ParamReader& scene) {
  return read_block(scene, "kernel", kernel_keys());
}

void write_settings_reference(std::ostream& out) {
  kernel_keys().write_docs(out, "## `kernel`");
  time_step_keys().write_docs(out, "## `time_step`");
  pressure_keys().write_docs(out, "## `pressure`");
  collision_keys().write_docs(out, "## `collision`");
  shifting_keys().write_docs(out, "## `shifting`");
  neighbor_keys().write_docs(out, "## `neighbors`");
  stability_keys().write_docs(out, "## `stability`");
}

}  // namespace mps
