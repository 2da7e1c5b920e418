// mps_accuracy: what accuracy costs in time (docs/validation.md).
//
//   mps_accuracy [--quick] [--out DIR] [--problem NAME]... [--threads N] [--scenes-dir DIR]
//                [--list]
//
// Runs reference problems over the dials that matter and writes DIR/accuracy.csv, one row per
// (problem, dial setting):
//   problem, dial, value, solver, tolerance, spacing, dt, courant, error, error_reference,
//   wall_time_per_sim_second, particles, cpu_time_per_sim_second, status
// scripts/figures/plot_accuracy.py turns it into error-vs-cost plots with the Pareto front.
//
//   * error_reference says what the error is measured against (and its unit).
//   * wall_time_per_sim_second = wall seconds of stepping (probe sampling excluded, no files are
//     written) per simulated second. Timings use --threads OpenMP threads (default 1: on a
//     shared, loaded machine one thread per run gives far steadier numbers than oversubscribed
//     OpenMP barriers; pass --threads 0 for the OpenMP default).
//   * cpu_time_per_sim_second: process CPU time (all threads) per simulated second; with one
//     thread it is what the wall time would be on an idle machine, and it is much less noisy.
//   * courant = U dt / l0 with the problem's velocity scale U = sqrt(2 g H), H = 0.5 m (the water
//     height of both problems; for the tank it is the speed a disturbance would reach).
//   * A run shorter than 2 s of wall time is repeated (up to 5 runs, 2 s in all) and the fastest
//     time is kept: short runs are noisy on a shared machine.
//   * Settings that occur under several dials (the baseline) are run once and reported under each.
//
// Problems (one function each; add a new one to problems()):
//   hydrostatic_2d  config/scenes/hydrostatic_2d.yaml, 1 s: relative error of the pressure at
//                   mid depth (0.25, 0.25), averaged over the second half of the run, vs rho g h.
//   vessel_force, vessel_deflection
//                   config/scenes/vessel_section_2d.yaml, 0.12 s: relative error of the jaw's force
//                   and of the wall's peak displacement in the hold, against a run at l0 = 0.5 mm;
//                   dials of their own (vessel_dials(): spacing, dt, elastic sub-step, tolerance);
//                   not in --quick (the reference takes about two minutes).
//   vessel3d_peak_deflection, vessel3d_deflection, vessel3d_force, vessel3d_pressure
//                   config/scenes/vessel.yaml, 0.4 s (the squeeze and the hold): relative error
//                   of the wall's peak deflection, and of the hold means of the wall's deflection,
//                   the jaw's force and the blood pressure at the centre, against the chapter-size
//                   run (the scene as shipped, l0 = 1 mm); dials of their own (vessel3d_dials():
//                   spacing, max_dt, tolerance, integrator); --quick: l0 = 1.45 mm only.
//   viscoelastic_shear_wave
//                   config/scenes/viscoelastic_shear_wave_2d.yaml, 2 s: the largest deviation of
//                   the wave's amplitude from its exact ODE, relative to A0; dials of its own
//                   (wave_dials(): spacing, dt, formulation stress | log_conformation).
//   bubble_rise, bubble_burst
//                   config/scenes/bubble_2d.yaml, 0.25 s: relative error of the bubble's mean rise
//                   velocity over t in [0.03, 0.12] s and of its burst time, against a run at
//                   l0 = 0.5 mm, dt = 1.25e-4 s; dials of their own (bubble_dials(): spacing, dt);
//                   not in --quick (the reference takes about two minutes).
//   thread_break    config/scenes/spinnability.yaml (Giesekus, grips parting at 0.1 m/s), until
//                   2 ms after the thread_broke event: relative error of the stretch length at
//                   break (and so of the break time) against a run at l0 = 1 mm; dials of its own
//                   (thread_dials(): spacing, and max_dt under the adaptive step's viscous limit);
//                   not in --quick (the reference takes about ten minutes). Where the reference
//                   does not break within the run (0.8 s), the rows say "reference unbroken"
//                   and give their own stretch.
//   thread_force    the same scene to 0.3 s: relative error of the mean axial force on the
//                   right grip over t in [0.05, 0.15] s against the run at l0 = 1 mm; the same
//                   dials; not in --quick.
//   thread_neck     the same runs: relative error of the mean neck area (the least cross-section
//                   of the thread, the neck_area probe) over t in [0.1, 0.3] s (a stretch of
//                   10-30 mm); not in --quick.
//   viscoelastic_channel
//                   config/scenes/viscoelastic_channel_2d.yaml as the Oldroyd-B channel of
//                   app/oldroyd_b_channel.hpp (lambda = 0.5 s, mu_p / mu0 = 0.9), 4 s:
//                   relative error of the steady mean velocity (average over t in [3, 4] s)
//                   against the exact start-up series' average over the same samples
//                   (~ rho g h^2 / (3 mu0)); dials of its own (channel_dials(): spacing, dt,
//                   formulation stress | log_conformation, and numerics: the clean lattice or the
//                   scene's particle shifting and jitter); --quick: l0 = 2 mm only.
//   dam_break_2d    config/scenes/dam_break_2d.yaml, 0.3 s: RMS over t in [0, 0.3] s of the front
//                   position x(t) (max x of the water + l0/2) minus that of a finely resolved run
//                   (l0 = 0.00625 m, dt scaled), computed once and cached as
//                   DIR/reference_dam_break_2d_l0_0.00625.csv (rerun if its settings change).
//
// Dials of the first two (the table in dial_settings(); baseline l0 = 0.025 m, dt = 1 ms, cg +
// incomplete Cholesky, tolerance 1e-8, as in the scene files):
//   spacing    0.05, 0.025, 0.0125 m with dt scaled with l0 (constant Courant number)
//   dt         2e-3, 1e-3, 5e-4 s at l0 = 0.025 m
//   solver     cholmod (direct); cg + jacobi; cg + incomplete_cholesky; cg + amg (tolerance 1e-8)
//   tolerance  cg relative residual 1e-4, 1e-6, 1e-8, with either preconditioner
//   radii      the operators' radii in l0 (number density / gradient / Laplacian): 2.1/2.1/3.1
//              (MPS-Basic's, the default), 2.1/2.1/2.1, 2.5/2.5/4.0, 3.1/3.1/3.1
//   variant    the method's optional variants, one at a time: the mixed source (divergence +
//              0.01 density, Tanaka & Masunaga 2010), the occupancy surface detector, Fickian
//              particle shifting (Lind et al. 2012, coefficient 0.1)
//   adaptive   (dam break only) the adaptive step at Courant 0.1, 0.2, 0.4 with max_dt 5 ms; the
//              CSV's dt is the mean step the run took
// There are no float rows: the engine computes in double only (single-precision elastic F and P
// were tried, gained nothing measurable and broke Newton's third law in unit_contact).
// --quick runs a subset (marked in the table) in about a minute, for CI; the reference run is
// shared with the full run through the cache.
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "mps_sim/app/oldroyd_b_channel.hpp"
#include "mps_sim/app/shear_wave.hpp"
#include "mps_sim/app/simulation_run.hpp"
#include "mps_sim/scene/scene.hpp"
#include "scenes_dir.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kG = 9.81;  // |g| of both scene files

std::string fmt(double x, const char* f = "%.6g") {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

// ---- dial settings
// --------------------------------------------------------------------------------

struct Setting {
  std::string dial, value;  // e.g. "spacing", "0.0125"
  double spacing = 0.025;
  double dt = 1e-3;
  std::string solver = "cg";
  std::string preconditioner = "incomplete_cholesky";
  double tolerance = 1e-8;
  std::vector<std::string> extra;  // scene-specific overrides of a problem's own dials
  bool quick = false;              // part of the --quick subset

  // Whether the step is adaptive (an extra override sets time_step.mode=adaptive; dt is then
  // the largest step).
  bool adaptive() const {
    return std::find(extra.begin(), extra.end(), "time_step.mode=adaptive") != extra.end();
  }
  std::string solver_label() const {
    return solver == "cholmod" ? "cholmod" : "cg+" + preconditioner;
  }
  // --set style overrides; every dial is set explicitly, so the scene files' values don't matter.
  std::vector<std::string> overrides() const {
    std::vector<std::string> o{"spacing=" + fmt(spacing, "%.12g"), "time_step.mode=fixed",
                               "time_step.dt=" + fmt(dt, "%.12g"), "pressure.solver=" + solver};
    if (solver == "cg") {
      o.push_back("pressure.preconditioner=" + preconditioner);
      o.push_back("pressure.tolerance=" + fmt(tolerance, "%.12g"));
    }
    o.insert(o.end(), extra.begin(), extra.end());
    return o;
  }
};

Setting baseline() {
  return Setting{};
}

// s, labelled as the setting `value` of `dial` (and whether --quick runs it).
Setting on_dial(Setting s, const std::string& dial, const std::string& value, bool quick = false) {
  s.dial = dial;
  s.value = value;
  s.quick = quick;
  return s;
}

// The table of dial settings. A new dial is a new block here (and, if it needs a scene key
// that Setting doesn't know, a field in Setting and a line in Setting::overrides()).
std::vector<Setting> dial_settings() {
  std::vector<Setting> t;
  for (double l0 : {0.05, 0.025, 0.0125}) {
    Setting s = baseline();
    s.dial = "spacing";
    s.value = fmt(l0);
    s.spacing = l0;
    s.dt = baseline().dt * l0 / baseline().spacing;  // constant Courant number
    s.quick = l0 >= 0.025;
    t.push_back(s);
  }
  for (double dt : {2e-3, 1e-3, 5e-4}) {
    Setting s = baseline();
    s.dial = "dt";
    s.value = fmt(dt);
    s.dt = dt;
    s.quick = dt >= 1e-3;
    t.push_back(s);
  }
  for (const char* solver : {"cholmod", "cg+jacobi", "cg+incomplete_cholesky", "cg+amg"}) {
    Setting s = baseline();
    s.dial = "solver";
    s.value = solver;
    if (std::string(solver) == "cholmod") {
      s.solver = "cholmod";
    } else {
      s.solver = "cg";
      s.preconditioner = std::string(solver).substr(3);
    }
    s.quick = std::string(solver) == "cholmod" || std::string(solver) == "cg+incomplete_cholesky";
    t.push_back(s);
  }
  for (const char* pre : {"incomplete_cholesky", "jacobi"}) {
    for (double tol : {1e-4, 1e-6, 1e-8}) {
      Setting s = baseline();
      s.dial = "tolerance";
      s.value = fmt(tol) + " (" + pre + ")";
      s.preconditioner = pre;
      s.tolerance = tol;
      s.quick = std::string(pre) == "incomplete_cholesky" && tol != 1e-6;
      t.push_back(s);
    }
  }
  struct Radii {
    const char* label;
    double number_density, gradient, laplacian;
  };
  for (const Radii& r :
       {Radii{"2.1/2.1/3.1", 2.1, 2.1, 3.1}, Radii{"2.1/2.1/2.1", 2.1, 2.1, 2.1},
        Radii{"2.5/2.5/4.0", 2.5, 2.5, 4.0}, Radii{"3.1/3.1/3.1", 3.1, 3.1, 3.1}}) {
    Setting s = on_dial(baseline(), "radii", r.label);
    s.extra = {"kernel.number_density_radius=" + fmt(r.number_density),
               "kernel.gradient_radius=" + fmt(r.gradient),
               "kernel.laplacian_radius=" + fmt(r.laplacian)};
    t.push_back(s);
  }
  t.push_back(on_dial(baseline(), "variant", "standard"));
  Setting mixed = on_dial(baseline(), "variant", "mixed source");
  mixed.extra = {"pressure.source=mixed", "pressure.relaxation=0.01"};
  t.push_back(mixed);
  Setting occupancy = on_dial(baseline(), "variant", "occupancy surface");
  occupancy.extra = {"pressure.surface_detector=occupancy"};
  t.push_back(occupancy);
  Setting shifting = on_dial(baseline(), "variant", "particle shifting");
  shifting.extra = {"shifting.method=fickian", "shifting.coefficient=0.1"};
  t.push_back(shifting);
  return t;
}

// ---- running a scene ----------------------------------------------------------------------------

struct Simulated {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  mps::RunSummary summary;
  double t_start = 0.0;
  double stepping_wall = 0.0;  // s, probe sampling excluded
  double cpu = 0.0;            // s of process CPU time over the run (all threads)
  long particles = 0;
  double fluid_density = 0.0;
  struct Event {
    double time;
    std::string type;
    double value;
  };
  std::vector<Event> events;  // every engine event (time, type, value)
};

struct Series {
  std::vector<double> t, x;
  double at(double time) const {  // linear interpolation, clamped
    if (t.empty()) return kNaN;
    if (time <= t.front()) return x.front();
    if (time >= t.back()) return x.back();
    const auto k = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
    const double w = (time - t[k - 1]) / (t[k] - t[k - 1]);
    return (1 - w) * x[k - 1] + w * x[k];
  }
};

struct Context {
  std::string scenes_dir, out_dir;
  // Short runs are noisy on a shared machine: a run is repeated (same result, it is
  // deterministic) until this many wall seconds are spent on it, at most max_repeats times, and
  // the fastest stepping time is kept.
  double timing_seconds = 2.0;
  int max_repeats = 5;
  // Runs shared between problems and dials, kept for the whole invocation.
  std::optional<Series> dam_reference;    // the dam break's converged front
  std::map<std::string, Simulated> runs;  // vessel section runs, keyed by their overrides
};

// What a problem may do to a run besides its overrides: set an initial field before the first
// step (prepare), look at the world after every step (watch), and end the run stop_delay s of
// simulated time after the first engine event of type stop_event (as mps_run --stop-after).
struct RunHooks {
  std::function<void(mps::World&)> prepare;
  std::function<void(const mps::World&)> watch;
  std::string stop_event;
  double stop_delay = 0.0;
};

Simulated simulate_once(const std::string& scene_file, const std::vector<std::string>& overrides,
                        double duration, const RunHooks& hooks = {}) {
  const auto registry = mps::EffectRegistry::builtin();
  mps::Scene scene = mps::load_scene(scene_file, registry, overrides);
  if (hooks.prepare) hooks.prepare(*scene.world);
  Simulated out;
  out.particles = static_cast<long>(scene.world->particles.size());
  out.t_start = scene.world->time;
  for (const auto& m : scene.world->materials) {
    if (m.behaviour == mps::Behaviour::Fluid) {
      out.fluid_density = m.density;
      break;
    }
  }
  mps::RunOptions options;
  options.duration = duration;  // out_dir empty: no files
  mps::SimulationRun run(scene, options);
  const std::clock_t c0 = std::clock();
  mps::SimulationRun::StepObserver observer;
  double stop_at = -1.0;  // simulated time to stop at, once stop_event has come
  std::size_t events_seen = 0;
  if (hooks.watch || !hooks.stop_event.empty()) {
    observer = [&](const mps::StepReport&) {
      if (hooks.watch) hooks.watch(*scene.world);
      if (hooks.stop_event.empty()) return true;
      const auto& events = scene.stepper->events().all();
      for (; stop_at < 0.0 && events_seen < events.size(); ++events_seen) {
        if (events[events_seen].type == hooks.stop_event) {
          stop_at = events[events_seen].time + hooks.stop_delay;
        }
      }
      return !(stop_at >= 0.0 && scene.world->time >= stop_at - 1e-12);
    };
  }
  out.summary = run.run(observer);
  for (const auto& e : scene.stepper->events().all()) {
    out.events.push_back({e.time, e.type, e.value});
  }
  out.cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  out.columns = run.probe_columns();
  out.rows = run.probe_rows();
  out.stepping_wall = out.summary.wall_time - out.summary.output_time - out.summary.phase.surface;
  return out;
}

Simulated simulate(const Context& ctx, const std::string& scene_file,
                   const std::vector<std::string>& overrides, double duration,
                   const RunHooks& hooks = {}) {
  Simulated best = simulate_once(scene_file, overrides, duration, hooks);
  double spent = best.summary.wall_time;
  for (int k = 1; k < ctx.max_repeats && spent < ctx.timing_seconds && best.summary.failure.empty();
       ++k) {
    const Simulated again = simulate_once(scene_file, overrides, duration, hooks);
    spent += again.summary.wall_time;
    best.stepping_wall = std::min(best.stepping_wall, again.stepping_wall);
    best.cpu = std::min(best.cpu, again.cpu);
  }
  return best;
}

std::size_t column(const Simulated& s, const std::string& name) {
  const auto it = std::find(s.columns.begin(), s.columns.end(), name);
  if (it == s.columns.end()) throw std::runtime_error("probe column '" + name + "' missing");
  return static_cast<std::size_t>(it - s.columns.begin());
}

// ---- problems
// -----------------------------------------------------------------------------------------

struct Outcome {
  double error = kNaN;
  std::string reference;  // what error is compared with, and its unit
  double wall_per_sim_second = kNaN;
  double cpu_per_sim_second = kNaN;
  long particles = 0;
  double dt = kNaN;  // the mean step taken, where it is not the setting's (adaptive steps)
  std::string status = "ok";
};

Outcome finish(const Simulated& s, double duration) {
  Outcome o;
  o.particles = s.particles;
  const double simulated = std::max(1e-12, s.summary.sim_time - s.t_start);
  o.wall_per_sim_second = s.stepping_wall / simulated;
  o.cpu_per_sim_second = s.cpu / simulated;
  if (!s.summary.failure.empty()) o.status = "failed: " + s.summary.failure;
  if (s.summary.sim_time - s.t_start < duration - 1e-9 && o.status == "ok") o.status = "incomplete";
  return o;
}

// (a) Hydrostatic tank: time-averaged pressure at mid depth vs rho g h.
Outcome hydrostatic_2d(const Setting& setting, Context& ctx) {
  const double duration = 1.0, depth = 0.25;  // probe at (0.25, 0.25), water surface at y = 0.5
  auto ov = setting.overrides();
  ov.push_back("probes=[{type: pressure_at, name: p_mid, point: [0.25, 0.25]}]");
  ov.push_back("output.probe_every=1");
  const Simulated s = simulate(ctx, ctx.scenes_dir + "/hydrostatic_2d.yaml", ov, duration);
  Outcome o = finish(s, duration);
  const double expected = s.fluid_density * kG * depth;
  o.reference = "rho g h = " + fmt(expected, "%.1f") +
                " Pa at mid depth h=0.25 m; relative error of the mean over the second half";
  const std::size_t c = column(s, "p_mid");
  double sum = 0.0;
  long n = 0;
  const double t_half = s.t_start + 0.5 * (s.summary.sim_time - s.t_start);
  for (const auto& row : s.rows) {
    if (row[0] >= t_half - 1e-12) {
      sum += row[c];
      ++n;
    }
  }
  if (n > 0 && o.status == "ok") o.error = std::abs(sum / n - expected) / expected;
  return o;
}

// (b) Dam break front: RMS of x(t) - x_ref(t) over [0, 0.3] s.

constexpr double kDamDuration = 0.3;
const std::string kFrontProbe =
    "probes=[{type: max_coordinate, name: front_x, material: water, axis: x}]";

// The front probe gives the largest particle centre; a particle stands for a cell of width l0,
// so the water ends l0/2 further (x(0) = 0.25 m = a at every spacing). Without this the spacing
// dial would mostly measure the lattice offset l0/2 - l0_ref/2 rather than the dynamics.
Series dam_front(const Simulated& s, double spacing) {
  Series f;
  const std::size_t c = column(s, "front_x");
  for (const auto& row : s.rows) {
    f.t.push_back(row[0] - s.t_start);
    f.x.push_back(row[c] + 0.5 * spacing);
  }
  return f;
}

Setting dam_reference_setting() {
  Setting s = baseline();
  s.spacing = 0.00625;
  s.dt = baseline().dt * s.spacing / baseline().spacing;
  return s;
}

const Series& dam_reference(Context& ctx) {
  if (ctx.dam_reference) return *ctx.dam_reference;
  Series ref;
  const Setting rs = dam_reference_setting();
  auto ov = rs.overrides();
  ov.push_back(kFrontProbe);
  ov.push_back("output.probe_every=1");
  // The cache stores the front with the l0/2 of dam_front included.
  std::string key =
      "# reference front (max x + l0/2): dam_break_2d.yaml duration " + fmt(kDamDuration);
  for (const auto& s : ov) key += " --set " + s;
  const std::string path = ctx.out_dir + "/reference_dam_break_2d_l0_0.00625.csv";
  {
    std::ifstream in(path);
    std::string first, header, line;
    if (in && std::getline(in, first) && first == key && std::getline(in, header)) {
      while (std::getline(in, line)) {
        double t = 0, x = 0;
        if (std::sscanf(line.c_str(), "%lf,%lf", &t, &x) == 2) {
          ref.t.push_back(t);
          ref.x.push_back(x);
        }
      }
      if (!ref.t.empty() && ref.t.back() >= kDamDuration - 1e-9) {
        std::fprintf(stderr, "  reference: cached %s (%zu samples)\n", path.c_str(), ref.t.size());
        return *(ctx.dam_reference = std::move(ref));
      }
      ref = Series{};
    }
  }
  std::fprintf(stderr, "  reference: running dam_break_2d at l0=0.00625, dt=%g ... ", rs.dt);
  const auto t0 = Clock::now();
  const Simulated s = simulate_once(ctx.scenes_dir + "/dam_break_2d.yaml", ov, kDamDuration);
  if (!s.summary.failure.empty()) {
    throw std::runtime_error("dam break reference run failed: " + s.summary.failure);
  }
  ref = dam_front(s, rs.spacing);
  std::fprintf(stderr, "%.1f s, %ld particles\n", since(t0), s.particles);
  std::ofstream out(path);
  out << key << "\ntime,front_x\n";
  for (std::size_t k = 0; k < ref.t.size(); ++k)
    out << fmt(ref.t[k], "%.9g") << "," << fmt(ref.x[k], "%.9g") << "\n";
  return *(ctx.dam_reference = std::move(ref));
}

Outcome dam_break_2d(const Setting& setting, Context& ctx) {
  const Series& ref = dam_reference(ctx);
  auto ov = setting.overrides();
  ov.push_back(kFrontProbe);
  ov.push_back("output.probe_every=1");
  const Simulated s = simulate(ctx, ctx.scenes_dir + "/dam_break_2d.yaml", ov, kDamDuration);
  Outcome o = finish(s, kDamDuration);
  o.reference =
      "converged run l0=0.00625 (dt " + fmt(dam_reference_setting().dt) +
      " s); RMS of front x(t) - x_ref(t) in m over t in [0, 0.3] s; front = max x of water + l0/2";
  const Series f = dam_front(s, setting.spacing);
  double sum = 0.0;
  long n = 0;
  for (std::size_t k = 0; k < f.t.size(); ++k) {
    if (f.t[k] > kDamDuration + 1e-9) break;
    const double d = f.x[k] - ref.at(f.t[k]);
    sum += d * d;
    ++n;
  }
  if (n > 0 && o.status == "ok") o.error = std::sqrt(sum / n);
  if (setting.adaptive() && s.summary.steps > 0) {
    o.dt = (s.summary.sim_time - s.t_start) / double(s.summary.steps);
  }
  return o;
}

// The dam break's dials: those of dial_settings(), and the adaptive step at Courant 0.1, 0.2
// and 0.4 (max|u| dt / l0 over the fluid) with max_dt 5 ms: the step at the flow's own limit.
std::vector<Setting> dam_break_dials() {
  std::vector<Setting> t = dial_settings();
  for (double c : {0.1, 0.2, 0.4}) {
    Setting s = on_dial(baseline(), "adaptive", "courant " + fmt(c) + ", max_dt 5 ms");
    s.dt = 5e-3;
    s.extra = {"time_step.mode=adaptive", "time_step.courant=" + fmt(c)};
    t.push_back(s);
  }
  return t;
}

// (c) The vessel's cross-section (vessel_section_2d.yaml: a blood-filled elastic ring squeezed
// 3 mm by a jaw in 0.1 s, then held): the jaw's force and the wall's peak displacement, each
// averaged over the hold t in [0.10, 0.12] s, relative to a finely resolved run. Dials of its
// own: spacing (dt scaled), dt, the elastic sub-step (elasticity.courant) and the CG tolerance.
constexpr double kVesselDuration = 0.12, kHoldStart = 0.10;
const std::string kVesselScene = "/vessel_section_2d.yaml";

Setting vessel_baseline() {
  Setting s;
  s.spacing = 0.001;
  s.dt = 5e-4;
  s.preconditioner = "jacobi";
  s.extra = {"effects[0].courant=0.5"};
  return s;
}

std::vector<Setting> vessel_dials() {
  std::vector<Setting> t;
  auto add = [&](const std::string& dial, const std::string& value, const Setting& s) {
    t.push_back(on_dial(s, dial, value));
  };
  for (double l0 : {0.0015, 0.001, 0.00075}) {
    Setting s = vessel_baseline();
    s.spacing = l0;
    s.dt = vessel_baseline().dt * l0 / vessel_baseline().spacing;
    add("spacing", fmt(l0), s);
  }
  for (double dt : {1e-3, 5e-4, 2.5e-4}) {
    Setting s = vessel_baseline();
    s.dt = dt;
    add("dt", fmt(dt), s);
  }
  for (double c : {0.25, 0.5, 0.7}) {
    Setting s = vessel_baseline();
    s.extra = {"effects[0].courant=" + fmt(c)};
    add("substep", "elastic courant " + fmt(c), s);
  }
  {
    // The choice sub-cycling avoids: the whole simulation at the elastic step (0.5 l0 / c_p with
    // c_p = 26.6 m/s for this wall), one sub-step per fluid step.
    Setting s = vessel_baseline();
    s.dt = 1.875e-5;
    add("substep", "none: fluid dt = elastic dt", s);
  }
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    Setting s = vessel_baseline();
    s.tolerance = tol;
    add("tolerance", fmt(tol) + " (jacobi)", s);
  }
  return t;
}

struct HoldMeans {
  double force = kNaN, deflection = kNaN;
};

HoldMeans hold_means(const Simulated& s) {
  const std::size_t f = column(s, "jaw_fy"), d = column(s, "wall_deflection");
  HoldMeans m{0.0, 0.0};
  long n = 0;
  for (const auto& row : s.rows) {
    if (row[0] < kHoldStart - 1e-12) continue;
    m.force += row[f];
    m.deflection += row[d];
    ++n;
  }
  if (n == 0) return {};
  m.force /= n;
  m.deflection /= n;
  return m;
}

// A run of `scene` (under the scenes directory) shared by every problem and dial that needs it
// (a reference serves every row of its problem), cached by the scene and its overrides; *created
// says whether this call ran it.
const Simulated& cached_run(Context& ctx, const std::string& scene,
                            const std::vector<std::string>& overrides, double duration,
                            const RunHooks& hooks = {}, bool* created = nullptr) {
  std::string key = scene + ";";
  for (const auto& o : overrides) key += o + ";";
  auto it = ctx.runs.find(key);
  if (created != nullptr) *created = it == ctx.runs.end();
  if (it == ctx.runs.end()) {
    it = ctx.runs.emplace(key, simulate(ctx, ctx.scenes_dir + scene, overrides, duration, hooks))
             .first;
  }
  return it->second;
}

// Runs shared by the two vessel problems (and the reference).
const Simulated& vessel_run(const Setting& setting, Context& ctx) {
  auto ov = setting.overrides();
  ov.push_back("output.probe_every=1");
  return cached_run(ctx, kVesselScene, ov, kVesselDuration);
}

Setting vessel_reference_setting() {
  Setting s = vessel_baseline();
  s.spacing = 0.0005;
  s.dt = 1.25e-4;
  s.extra = {"effects[0].courant=0.25"};
  return s;
}

Outcome vessel_section(const Setting& setting, Context& ctx, bool force) {
  const Simulated& ref_run = vessel_run(vessel_reference_setting(), ctx);
  if (!ref_run.summary.failure.empty()) {
    throw std::runtime_error("vessel reference run failed: " + ref_run.summary.failure);
  }
  const HoldMeans ref = hold_means(ref_run);
  const Simulated& s = vessel_run(setting, ctx);
  Outcome o = finish(s, kVesselDuration);
  const HoldMeans m = hold_means(s);
  o.reference = std::string("converged run l0=0.0005, dt 1.25e-4, elastic courant 0.25 (") +
                (force ? "jaw force " + fmt(ref.force, "%.4g") + " N/m"
                       : "wall deflection " + fmt(1e3 * ref.deflection, "%.4g") + " mm") +
                "); relative error of the mean over the hold t in [0.10, 0.12] s";
  if (o.status == "ok") {
    o.error = force ? std::abs(m.force - ref.force) / std::abs(ref.force)
                    : std::abs(m.deflection - ref.deflection) / ref.deflection;
  }
  return o;
}
Outcome vessel_force(const Setting& s, Context& ctx) {
  return vessel_section(s, ctx, true);
}
Outcome vessel_deflection(const Setting& s, Context& ctx) {
  return vessel_section(s, ctx, false);
}

// (c') The 3D vessel (vessel.yaml, the chapter's Fig. 10: a blood-filled elastic tube squeezed
// 6 mm by a jaw at 20 mm/s until t = 0.3 s, then held until 0.4 s): the wall's peak deflection
// over the run, and the wall's deflection, the jaw's force and the blood pressure at the centre,
// each averaged over the hold t in [0.32, 0.40] s (from 20 ms after the stop), relative to the
// chapter-size run (the scene as shipped: l0 = 1 mm, adaptive step up to 1 ms, cg + jacobi at
// 1e-6). Dials of their own (vessel3d_dials(): spacing, max_dt, tolerance and the wall's
// integrator at l0 = 1.45 mm, the coarsest spacing with the 2.9 mm wall two particles thick).
// --quick: l0 = 1.45 mm, the CI-sized regression of the scene against the chapter-size run
// (about 3 minutes on one thread).
constexpr double kVessel3dDuration = 0.4, kVessel3dHoldStart = 0.32;

Setting vessel3d_setting(double spacing, double max_dt, double tolerance) {
  Setting s;
  s.spacing = spacing;
  s.dt = max_dt;
  s.preconditioner = "jacobi";
  s.tolerance = tolerance;
  s.extra = {"time_step.mode=adaptive", "time_step.max_dt=" + fmt(max_dt), "time_step.courant=0.2"};
  return s;
}

std::vector<Setting> vessel3d_dials() {
  constexpr double kCoarse = 0.00145;
  std::vector<Setting> t;
  for (double l0 : {0.002, kCoarse, 0.0012}) {
    t.push_back(on_dial(vessel3d_setting(l0, 1e-3, 1e-6), "spacing", fmt(l0), l0 == kCoarse));
  }
  // Up to 8 ms: the jaw's 20 mm/s would allow 0.2 l0 / u = 14.5 ms, so from 4 ms on the flow's
  // Courant bound and the effects' limits set the step rather than max_dt.
  for (double dt : {8e-3, 4e-3, 2e-3, 1e-3, 5e-4}) {
    t.push_back(on_dial(vessel3d_setting(kCoarse, dt, 1e-6), "dt", "max_dt " + fmt(dt)));
  }
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    t.push_back(on_dial(vessel3d_setting(kCoarse, 1e-3, tol), "tolerance", fmt(tol) + " (jacobi)"));
  }
  // The elastic wall's integrator: the scene's explicit sub-steps, or one implicit step per fluid
  // step (at the scene's max_dt, twice and four times it).
  t.push_back(on_dial(vessel3d_setting(kCoarse, 1e-3, 1e-6), "integrator", "explicit"));
  for (double dt : {1e-3, 2e-3, 4e-3}) {
    Setting s = vessel3d_setting(kCoarse, dt, 1e-6);
    s.extra.push_back("effects[1].integrator=implicit");
    t.push_back(on_dial(s, "integrator", "implicit, max_dt " + fmt(dt)));
  }
  return t;
}

struct Vessel3dMeasures {
  double peak_deflection = kNaN, deflection = kNaN, force = kNaN, pressure = kNaN;
};

Vessel3dMeasures vessel3d_measures(const Simulated& s) {
  const std::size_t d = column(s, "wall_deflection"), f = column(s, "jaw_fy"),
                    p = column(s, "blood_pressure");
  Vessel3dMeasures m{0.0, 0.0, 0.0, 0.0};
  long n = 0;
  for (const auto& row : s.rows) {
    m.peak_deflection = std::max(m.peak_deflection, row[d]);
    if (row[0] < kVessel3dHoldStart - 1e-12) continue;
    m.deflection += row[d];
    m.force += row[f];
    m.pressure += row[p];
    ++n;
  }
  if (n == 0) return {};
  m.deflection /= n;
  m.force /= n;
  m.pressure /= n;
  return m;
}

enum class Vessel3dMeasure { PeakDeflection, Deflection, Force, Pressure };

Outcome vessel3d(const Setting& setting, Context& ctx, Vessel3dMeasure which) {
  const auto run = [&](const Setting& s) -> const Simulated& {
    auto ov = s.overrides();
    ov.push_back("output.probe_every=1");
    return cached_run(ctx, "/vessel.yaml", ov, kVessel3dDuration);
  };
  const Simulated& ref_run = run(vessel3d_setting(0.001, 1e-3, 1e-6));
  if (!ref_run.summary.failure.empty()) {
    throw std::runtime_error("3D vessel reference run failed: " + ref_run.summary.failure);
  }
  const Simulated& s = run(setting);
  Outcome o = finish(s, kVessel3dDuration);
  if (s.summary.steps > 0) o.dt = (s.summary.sim_time - s.t_start) / double(s.summary.steps);
  const Vessel3dMeasures ref = vessel3d_measures(ref_run), m = vessel3d_measures(s);
  double ref_value = kNaN, value = kNaN;
  std::string what;
  switch (which) {
    case Vessel3dMeasure::PeakDeflection:
      ref_value = ref.peak_deflection, value = m.peak_deflection;
      what = "peak wall deflection " + fmt(1e3 * ref_value, "%.4g") + " mm";
      break;
    case Vessel3dMeasure::Deflection:
      ref_value = ref.deflection, value = m.deflection;
      what = "hold wall deflection " + fmt(1e3 * ref_value, "%.4g") + " mm";
      break;
    case Vessel3dMeasure::Force:
      ref_value = ref.force, value = m.force;
      what = "hold jaw force " + fmt(ref_value, "%.4g") + " N";
      break;
    case Vessel3dMeasure::Pressure:
      ref_value = ref.pressure, value = m.pressure;
      what = "hold centre pressure " + fmt(ref_value, "%.4g") + " Pa";
      break;
  }
  o.reference =
      "chapter-size run l0=0.001, max_dt 1e-3 (" + what + "); relative error" +
      (which == Vessel3dMeasure::PeakDeflection ? " of the largest over t in [0, 0.4] s"
                                                : " of the mean over the hold t in [0.32, 0.40] s");
  if (o.status == "ok") o.error = std::abs(value - ref_value) / std::abs(ref_value);
  return o;
}
Outcome vessel3d_peak_deflection(const Setting& s, Context& ctx) {
  return vessel3d(s, ctx, Vessel3dMeasure::PeakDeflection);
}
Outcome vessel3d_deflection(const Setting& s, Context& ctx) {
  return vessel3d(s, ctx, Vessel3dMeasure::Deflection);
}
Outcome vessel3d_force(const Setting& s, Context& ctx) {
  return vessel3d(s, ctx, Vessel3dMeasure::Force);
}
Outcome vessel3d_pressure(const Setting& s, Context& ctx) {
  return vessel3d(s, ctx, Vessel3dMeasure::Pressure);
}

// (d) The Oldroyd-B shear wave (viscoelastic_shear_wave_2d.yaml; app/shear_wave.hpp):
// the largest |A - A_exact| / A0 over t in [0, 2] s, sampled every 0.25 s. Dials of its own:
// spacing (dt fixed: the wave is slow), dt, and the formulation of the polymer stress, whose
// cost is the point of that dial.
constexpr double kWaveDuration = 2.0;

Setting wave_baseline() {
  Setting s;
  s.spacing = 0.0025;
  s.dt = 0.005;
  s.preconditioner = "jacobi";
  s.tolerance = 1e-10;
  s.extra = {"effects[1].formulation=stress"};
  return s;
}

std::vector<Setting> wave_dials() {
  std::vector<Setting> t;
  auto add = [&](const std::string& dial, const std::string& value, const Setting& s, bool quick) {
    t.push_back(on_dial(s, dial, value, quick));
  };
  for (double l0 : {0.005, 0.0025, 0.00125}) {
    Setting s = wave_baseline();
    s.spacing = l0;
    add("spacing", fmt(l0), s, l0 >= 0.0025);
  }
  for (double dt : {0.01, 0.005, 0.0025}) {
    Setting s = wave_baseline();
    s.dt = dt;
    add("dt", fmt(dt), s, false);
  }
  for (const char* f : {"stress", "log_conformation"}) {
    Setting s = wave_baseline();
    s.extra = {std::string("effects[1].formulation=") + f};
    add("formulation", f, s, true);
  }
  return t;
}

Outcome shear_wave(const Setting& setting, Context& ctx) {
  const mps::OldroydBShearWave wave;
  double worst = 0.0, next_check = 0.25;  // |A - A_exact|, sampled every 0.25 s
  RunHooks hooks;
  hooks.prepare = [&](mps::World& w) {
    wave.start(w);
    next_check = 0.25;  // a repeated (timing) run samples again; the max is the same
  };
  hooks.watch = [&](const mps::World& w) {
    if (w.time < next_check - 1e-9) return;
    worst = std::max(worst, std::abs(wave.amplitude(w) - wave.exact_amplitude(w.time)));
    next_check += 0.25;
  };
  const Simulated s = simulate(ctx, ctx.scenes_dir + "/viscoelastic_shear_wave_2d.yaml",
                               setting.overrides(), kWaveDuration, hooks);
  Outcome o = finish(s, kWaveDuration);
  o.reference = "exact Oldroyd-B shear-wave ODE; max |A - A_exact| / A0 over t in [0, 2] s";
  if (o.status == "ok") o.error = worst / wave.amplitude0;
  return o;
}

// (d') The Oldroyd-B channel (viscoelastic_channel_2d.yaml through
// OldroydBChannel::scene_overrides; app/oldroyd_b_channel.hpp): the polymer stress beside
// walls. The relative error of the fluid's mean velocity averaged over the steady window
// t in [3, 4] s (sampled every 10 ms) against the series' average over the same samples. Dials
// of its own: spacing 2, 1, 0.5 mm (10, 20, 40 rows across; dt with l0), dt at l0 = 1 mm, the
// formulation, and the numerics (the clean lattice of the validation, or the scene file's
// Fickian shifting on a jittered lattice).
constexpr double kChannelDuration = 4.0, kChannelSteadyFrom = 3.0, kChannelSample = 0.01;

Setting channel_setting(double spacing, double dt, const std::string& formulation, bool shifting) {
  Setting s;
  s.spacing = spacing;
  s.dt = dt;
  s.preconditioner = "jacobi";
  s.tolerance = 1e-8;
  // The scene steps adaptively; the dials fix the step, so its adaptive keys go.
  s.extra = {"time_step.max_dt=~", "time_step.courant=~"};
  const auto channel = mps::OldroydBChannel{}.scene_overrides(spacing);
  s.extra.insert(s.extra.end(), channel.begin(), channel.end());
  s.extra.push_back("effects[2].formulation=" + formulation);
  if (shifting) {
    s.extra.insert(s.extra.end(), {"shifting.method=fickian", "shifting.coefficient=0.1",
                                   "bodies[0].jitter=0.02"});
  }
  return s;
}

std::vector<Setting> channel_dials() {
  std::vector<Setting> t;
  for (double l0 : {0.002, 0.001, 0.0005}) {
    t.push_back(on_dial(channel_setting(l0, l0, "stress", false), "spacing", fmt(l0), l0 > 0.001));
  }
  for (double dt : {2e-3, 1e-3, 5e-4}) {
    t.push_back(on_dial(channel_setting(0.001, dt, "stress", false), "dt", fmt(dt)));
  }
  for (const char* f : {"stress", "log_conformation"}) {
    t.push_back(on_dial(channel_setting(0.001, 1e-3, f, false), "formulation", f));
  }
  t.push_back(
      on_dial(channel_setting(0.001, 1e-3, "log_conformation", false), "numerics", "lattice"));
  t.push_back(on_dial(channel_setting(0.001, 1e-3, "log_conformation", true), "numerics",
                      "shifting + jitter (scene)"));
  return t;
}

Outcome viscoelastic_channel(const Setting& setting, Context& ctx) {
  const mps::OldroydBChannel channel;
  double simulated = 0.0, exact = 0.0, next_sample = kChannelSteadyFrom;
  RunHooks hooks;
  hooks.prepare = [&](mps::World&) {
    simulated = exact = 0.0;  // a repeated (timing) run samples again
    next_sample = kChannelSteadyFrom;
  };
  hooks.watch = [&](const mps::World& w) {
    if (w.time < next_sample - 1e-9) return;
    simulated += mps::OldroydBChannel::mean_fluid_velocity(w);
    exact += channel.mean_velocity(w.time);
    next_sample += kChannelSample;
  };
  const Simulated s = simulate(ctx, ctx.scenes_dir + "/viscoelastic_channel_2d.yaml",
                               setting.overrides(), kChannelDuration, hooks);
  Outcome o = finish(s, kChannelDuration);
  o.reference = "exact start-up series (Waters & King 1970), its mean over t in [3, 4] s (" +
                fmt(1e3 * channel.steady_mean_velocity(), "%.4g") +
                " mm/s steady); relative error of the simulated mean";
  if (o.status == "ok" && exact > 0.0) o.error = std::abs(simulated / exact - 1.0);
  return o;
}

// (e) The rising bubble (bubble_2d.yaml, section 4): its mean rise velocity over t in
// [0.03, 0.12] s (after the start-up, before it nears the surface) and the time of its burst,
// each against a converged run (l0 = 0.5 mm, dt = 1.25e-4 s). The chapter gives no numbers, and
// a 2D bubble has no closed form at this size (its Bond number is about 3), so the reference is
// the refined run.
constexpr double kBubbleDuration = 0.25;

// Ten times the viscosity of water (and air) in every bubble run: with water's own, the reference
// at l0 = 0.5 mm throws water out of the tank (measured), as parasitic currents at the interface
// grow when the resolution does; 1e-5 m^2/s runs at every setting below.
Setting bubble_baseline() {
  Setting s;
  s.spacing = 0.001;
  s.dt = 5e-4;
  s.preconditioner = "jacobi";
  s.extra = {"materials.water.viscosity=1e-5", "materials.air.viscosity=1e-4"};
  return s;
}

Setting bubble_reference_setting() {
  Setting s = bubble_baseline();
  s.spacing = 0.0005;
  s.dt = 1.25e-4;
  return s;
}

std::vector<Setting> bubble_dials() {
  std::vector<Setting> t;
  for (double l0 : {0.001, 0.0008, 0.000667}) {
    Setting s = bubble_baseline();
    s.spacing = l0;
    s.dt = std::min(5e-4, 5e-4 * l0 / 0.001);
    t.push_back(on_dial(s, "spacing", fmt(l0)));
  }
  for (double dt : {5e-4, 2.5e-4, 1.25e-4}) {
    Setting s = bubble_baseline();
    s.dt = dt;
    t.push_back(on_dial(s, "dt", fmt(dt)));
  }
  return t;
}

struct BubbleMeasures {
  double rise = kNaN;   // m/s
  double burst = kNaN;  // s
};

BubbleMeasures bubble_measures(const Simulated& s) {
  BubbleMeasures m;
  const std::size_t rise = column(s, "rise_y");
  double sum = 0.0;
  int n = 0;
  for (const auto& row : s.rows) {
    if (row[0] < 0.03 || row[0] > 0.12) continue;
    sum += row[rise];
    ++n;
  }
  if (n > 0) m.rise = sum / n;
  for (const auto& e : s.events) {
    if (e.type == "bubble_burst") {
      m.burst = e.time;
      break;
    }
  }
  return m;
}

const Simulated& bubble_run(const Setting& setting, Context& ctx) {
  auto ov = setting.overrides();
  ov.push_back("output.probe_every=2");
  return cached_run(ctx, "/bubble_2d.yaml", ov, kBubbleDuration);
}

Outcome bubble(const Setting& setting, Context& ctx, bool burst) {
  const Simulated& ref_run = bubble_run(bubble_reference_setting(), ctx);
  const BubbleMeasures ref = bubble_measures(ref_run);
  if (!std::isfinite(ref.rise) || !std::isfinite(ref.burst)) {
    throw std::runtime_error("bubble reference run did not rise and burst: " +
                             ref_run.summary.failure);
  }
  const Simulated& s = bubble_run(setting, ctx);
  Outcome o = finish(s, kBubbleDuration);
  const BubbleMeasures m = bubble_measures(s);
  o.reference = std::string("converged run l0=0.0005, dt 1.25e-4 (") +
                (burst ? "burst at " + fmt(ref.burst, "%.4g") + " s"
                       : "rise velocity " + fmt(ref.rise, "%.4g") +
                             " m/s, mean over t in "
                             "[0.03, 0.12] s") +
                "); relative error";
  if (o.status == "ok") {
    o.error =
        burst ? std::abs(m.burst - ref.burst) / ref.burst : std::abs(m.rise - ref.rise) / ref.rise;
  }
  return o;
}
Outcome bubble_rise(const Setting& s, Context& ctx) {
  return bubble(s, ctx, false);
}
Outcome bubble_burst(const Setting& s, Context& ctx) {
  return bubble(s, ctx, true);
}

// (f) The thread of the spinnability scene (spinnability.yaml, section 5, Fig. 7-9): the time of
// its break and the stretch length at break (the thread_broke event of the thread_break
// detector: its time, and how far the grips have moved apart since t = 0), against a refined run
// at the chapter's size (l0 = 1 mm). The grips separate at a constant 0.1 m/s from t = 0, so the
// stretch is 0.1 m/s times the break time and the two relative errors are one number: one
// problem carries both (its reference names both values). Giesekus, the scene as shipped; each
// run stops 2 ms after the break. Dials of its own (thread_dials(): spacing at the scene's
// adaptive step, and max_dt at l0 = 1.4 mm). The CSV's dt is the mean step the run took
// (Outcome::dt). Not in --quick: the reference takes about ten minutes on one thread.
// A run that has not broken by kThreadDuration (s, the scene's own duration) has failed; the
// l0 = 1 mm reference breaks at 0.85 s, a stretch of 85 mm.
constexpr double kThreadDuration = 1.0;
constexpr double kThreadPull = 0.1;  // m/s, the grips' speed apart (the scene's keyframes)

// The scene's own step (adaptive: Courant 0.2, max_dt 1 ms) and PPE (cg + jacobi, 1e-6).
Setting thread_baseline() {
  Setting s;
  s.spacing = 0.0014;
  s.dt = 0.001;  // max_dt of the adaptive step
  s.preconditioner = "jacobi";
  s.tolerance = 1e-6;
  s.extra = {"time_step.mode=adaptive", "time_step.max_dt=0.001", "time_step.courant=0.2"};
  return s;
}

Setting thread_reference_setting() {
  Setting s = thread_baseline();
  s.spacing = 0.001;
  return s;
}

std::vector<Setting> thread_dials() {
  std::vector<Setting> t;
  // 14 mm / l0 particles across the block: 8, 10, 12 (the reference: 14). A spacing that does
  // not divide the block (1.6 or 1.2 mm) loses the lattice layers the cups' walls leave no room
  // for, and changes the geometry with it (1.2 mm: 1,088 fluid particles, not 1,728).
  for (double l0 : {0.00175, 0.0014, 0.014 / 12.0}) {
    Setting s = thread_baseline();
    s.spacing = l0;
    t.push_back(on_dial(s, "spacing", fmt(l0)));
  }
  // The step at l0 = 1.4 mm. The adaptive step is bound by the solvent's explicit viscous limit
  // (0.5 lambda_ref / (2 d nu) = 2.65e-4 s at l0 = 1.4 mm), not by its Courant number (0.2) nor
  // the scene's max_dt: max_dt below that limit is the dial.
  for (double dt : {1e-3, 1.25e-4, 6.25e-5}) {
    Setting s = thread_baseline();
    s.dt = dt;
    s.extra = {"time_step.mode=adaptive", "time_step.max_dt=" + fmt(dt), "time_step.courant=0.2"};
    t.push_back(on_dial(s, "dt", dt == 1e-3 ? "viscous limit" : "max_dt " + fmt(dt)));
  }
  return t;
}

struct ThreadBreak {
  double time = kNaN;     // s
  double stretch = kNaN;  // m
};

ThreadBreak thread_break_of(const Simulated& s) {
  for (const auto& e : s.events) {
    if (e.type == "thread_broke") return {e.time, e.value};
  }
  return {};
}

const Simulated& thread_run(const Setting& setting, Context& ctx) {
  auto ov = setting.overrides();
  ov.push_back("output.probe_every=100");
  RunHooks hooks;
  hooks.stop_event = "thread_broke";
  hooks.stop_delay = 0.002;
  bool created = false;
  const Simulated& s = cached_run(ctx, "/spinnability.yaml", ov, kThreadDuration, hooks, &created);
  if (created) {
    const ThreadBreak b = thread_break_of(s);
    std::fprintf(stderr, "    thread l0=%g: broke at t = %.4f s, stretch %.3f mm (%ld particles)\n",
                 setting.spacing, b.time, 1e3 * b.stretch, s.particles);
  }
  return s;
}

Outcome thread_break(const Setting& setting, Context& ctx) {
  const Simulated& ref_run = thread_run(thread_reference_setting(), ctx);
  const ThreadBreak ref = thread_break_of(ref_run);
  const Simulated& s = thread_run(setting, ctx);
  Outcome o = finish(s, 0.0);  // the run ends 2 ms after the break, not at a fixed time
  if (s.summary.steps > 0) o.dt = (s.summary.sim_time - s.t_start) / double(s.summary.steps);
  const ThreadBreak b = thread_break_of(s);
  const std::string own = std::isfinite(b.stretch)
                              ? "this run broke at " + fmt(b.time, "%.4g") + " s, stretch " +
                                    fmt(1e3 * b.stretch, "%.4g") + " mm"
                              : "this run did not break";
  if (!std::isfinite(ref.stretch)) {
    // No break to compare with (a thread that outlasts the run).
    o.reference = "refined run l0=0.001 did not break within " + fmt(kThreadDuration) + " s" +
                  (ref_run.summary.failure.empty() ? "" : " (" + ref_run.summary.failure + ")") +
                  "; " + own;
    if (o.status == "ok") o.status = "reference unbroken";
    return o;
  }
  o.reference = "refined run l0=0.001 (break at " + fmt(ref.time, "%.4g") + " s, stretch " +
                fmt(1e3 * ref.stretch, "%.4g") +
                " mm); relative error of the stretch at break (= that of the break time: the "
                "grips part at a constant speed); " +
                own;
  if (o.status == "ok" && !std::isfinite(b.stretch)) o.status = "no break";
  if (o.status == "ok") o.error = std::abs(b.stretch - ref.stretch) / ref.stretch;
  return o;
}

// (g) The thread's tension and its neck, from one run of the same scene to 0.3 s (a stretch of
// 30 mm) per setting, against the same at l0 = 1 mm, with the same dials as thread_break:
//  - thread_force: the mean axial force on the right grip over t in [0.05, 0.15] s (a stretch of
//    5-15 mm, the thread whole in every run);
//  - thread_neck: the mean neck area (the scene's neck_area probe: the least cross-section of the
//    fluid between the grips) over t in [0.1, 0.3] s, a stretch of 10-30 mm, where the thread has
//    necked from the block's 196 mm^2 to 40-15 mm^2 at l0 = 1 mm (0 once a coarse thread broke).
constexpr double kThreadForceStart = 0.05, kThreadForceEnd = 0.15;  // s
constexpr double kThreadNeckStart = 0.1, kThreadNeckEnd = 0.3;      // s

// The mean of a probe column over the rows with t in [start, end].
double mean_over(const Simulated& s, const std::string& name, double start, double end) {
  const std::size_t c = column(s, name);
  double sum = 0.0;
  long n = 0;
  for (const auto& row : s.rows) {
    if (row[0] < start - 1e-12 || row[0] > end + 1e-12) continue;
    sum += row[c];
    ++n;
  }
  return n > 0 ? sum / double(n) : kNaN;
}

const Simulated& thread_stretch_run(const Setting& setting, Context& ctx) {
  auto ov = setting.overrides();
  ov.push_back("output.probe_every=5");
  return cached_run(ctx, "/spinnability.yaml", ov, kThreadNeckEnd);
}

// Relative error of the mean of `name` over [start, end] against the run at l0 = 1 mm.
Outcome thread_mean(const Setting& setting, Context& ctx, const std::string& name, double start,
                    double end, double unit, const std::string& what) {
  const double ref =
      mean_over(thread_stretch_run(thread_reference_setting(), ctx), name, start, end);
  const Simulated& s = thread_stretch_run(setting, ctx);
  Outcome o = finish(s, kThreadNeckEnd);
  if (s.summary.steps > 0) o.dt = (s.summary.sim_time - s.t_start) / double(s.summary.steps);
  const double v = mean_over(s, name, start, end);
  o.reference = "refined run l0=0.001 (" + fmt(unit * ref, "%.4g") + "); relative error of " +
                what + " over t in [" + fmt(start) + ", " + fmt(end) + "] s (" +
                fmt(unit * v, "%.4g") + " here)";
  if (o.status == "ok") o.error = std::abs(v - ref) / std::abs(ref);
  return o;
}

Outcome thread_force(const Setting& setting, Context& ctx) {
  return thread_mean(setting, ctx, "grip_right_fx", kThreadForceStart, kThreadForceEnd, 1e3,
                     "the mean axial grip force (mN)");
}

Outcome thread_neck(const Setting& setting, Context& ctx) {
  return thread_mean(setting, ctx, "neck_area", kThreadNeckStart, kThreadNeckEnd, 1e6,
                     "the mean neck area (mm^2)");
}

struct Problem {
  std::string name;
  double velocity_scale;  // U of the Courant number U dt / l0
  Outcome (*run)(const Setting&, Context&);
  std::vector<Setting> (*dials)();
};

std::vector<Problem> problems() {
  const double u = std::sqrt(2.0 * kG * 0.5);
  const double jaw = 0.03;    // m/s, the vessel section's jaw
  const double jaw3d = 0.02;  // m/s, the 3D vessel's jaw
  return {
      {"hydrostatic_2d", u, &hydrostatic_2d, &dial_settings},
      {"dam_break_2d", u, &dam_break_2d, &dam_break_dials},
      {"vessel_force", jaw, &vessel_force, &vessel_dials},
      {"vessel_deflection", jaw, &vessel_deflection, &vessel_dials},
      {"vessel3d_peak_deflection", jaw3d, &vessel3d_peak_deflection, &vessel3d_dials},
      {"vessel3d_deflection", jaw3d, &vessel3d_deflection, &vessel3d_dials},
      {"vessel3d_force", jaw3d, &vessel3d_force, &vessel3d_dials},
      {"vessel3d_pressure", jaw3d, &vessel3d_pressure, &vessel3d_dials},
      {"viscoelastic_shear_wave", mps::OldroydBShearWave{}.amplitude0, &shear_wave, &wave_dials},
      {"viscoelastic_channel", mps::OldroydBChannel{}.steady_mean_velocity(), &viscoelastic_channel,
       &channel_dials},
      {"bubble_rise", 0.2, &bubble_rise, &bubble_dials},
      {"bubble_burst", 0.2, &bubble_burst, &bubble_dials},
      {"thread_break", kThreadPull, &thread_break, &thread_dials},
      {"thread_force", kThreadPull, &thread_force, &thread_dials},
      {"thread_neck", kThreadPull, &thread_neck, &thread_dials}};
}

// ---- main
// -------------------------------------------------------------------------------------------

std::string csv_text(std::string s) {
  std::replace(s.begin(), s.end(), '"', '\'');
  return "\"" + s + "\"";
}

void usage() {
  std::cerr << "usage: mps_accuracy [--quick] [--out DIR] [--problem NAME]... [--threads N] "
               "[--scenes-dir DIR] [--list]\n"
               "  writes DIR/accuracy.csv (default DIR: out/accuracy); --quick: CI subset;\n"
               "  --threads: OpenMP threads per run (default 1, 0 = OpenMP default)\n";
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, list = false;
  std::string out_dir = "out/accuracy", scenes_given;
  std::vector<std::string> only;
  int threads = 1;
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string s = argv[k];
      auto value = [&]() -> std::string {
        if (k + 1 >= argc) throw std::invalid_argument(s + " needs a value");
        return argv[++k];
      };
      if (s == "--quick") {
        quick = true;
      } else if (s == "--out") {
        out_dir = value();
      } else if (s == "--problem") {
        only.push_back(value());
      } else if (s == "--threads") {
        threads = std::stoi(value());
        if (threads < 0) throw std::invalid_argument("--threads must be >= 0");
      } else if (s == "--scenes-dir") {
        scenes_given = value();
      } else if (s == "--list") {
        list = true;
      } else if (s == "-h" || s == "--help") {
        usage();
        return 0;
      } else {
        throw std::invalid_argument("unknown option " + s);
      }
    }
  } catch (const std::exception& e) {
    const std::string what = e.what();  // std::stoi throws with just its name
    std::cerr << "mps_accuracy: "
              << (what.rfind("sto", 0) == 0 ? "bad number in the arguments" : what) << "\n";
    usage();
    return 2;
  }
  const auto all_problems = problems();
  for (const auto& name : only) {
    if (std::none_of(all_problems.begin(), all_problems.end(),
                     [&](const Problem& p) { return p.name == name; })) {
      std::cerr << "mps_accuracy: unknown problem '" << name << "'\n";
      return 2;
    }
  }
  const auto settings_of = [&](const Problem& p) {
    std::vector<Setting> out;
    for (const auto& s : p.dials()) {
      if (!quick || s.quick) out.push_back(s);
    }
    return out;
  };
  if (list) {
    for (const auto& p : all_problems) {
      std::printf("problem %s\n", p.name.c_str());
      for (const auto& s : settings_of(p)) {
        std::printf("  dial %-9s %-28s", s.dial.c_str(), s.value.c_str());
        for (const auto& o : s.overrides()) std::printf(" --set %s", o.c_str());
        std::printf("\n");
      }
    }
    return 0;
  }
  if (threads > 0) omp_set_num_threads(threads);

  Context ctx{mps_tools::find_scenes_dir(scenes_given), out_dir};
  try {
    fs::create_directories(out_dir);
  } catch (const std::exception& e) {
    std::cerr << "mps_accuracy: " << e.what() << "\n";
    return 1;
  }
  const std::string csv_path = out_dir + "/accuracy.csv";
  std::ofstream csv(csv_path);
  if (!csv) {
    std::cerr << "mps_accuracy: cannot write " << csv_path << "\n";
    return 1;
  }
  csv << "problem,dial,value,solver,tolerance,spacing,dt,courant,error,error_reference,"
         "wall_time_per_sim_second,particles,cpu_time_per_sim_second,status\n";

  std::fprintf(stderr, "mps_accuracy: %s, %d OpenMP thread(s), scenes in %s\n",
               quick ? "quick" : "full", omp_get_max_threads(), ctx.scenes_dir.c_str());
  const auto t_all = Clock::now();
  int failures = 0;
  std::printf("%-15s %-9s %-28s %12s %12s %9s\n", "problem", "dial", "value", "error", "wall/sim-s",
              "particles");
  for (const auto& problem : all_problems) {
    if (!only.empty() && std::find(only.begin(), only.end(), problem.name) == only.end()) continue;
    std::map<std::string, Outcome> done;  // settings shared between dials run once
    for (const auto& s : settings_of(problem)) {
      std::string key;
      for (const auto& o : s.overrides()) key += o + ";";
      auto it = done.find(key);
      if (it == done.end()) {
        std::fprintf(stderr, "  %s %s=%s ...\n", problem.name.c_str(), s.dial.c_str(),
                     s.value.c_str());
        Outcome o;
        try {
          o = problem.run(s, ctx);
        } catch (const std::exception& e) {
          o.status = std::string("failed: ") + e.what();
        }
        it = done.emplace(key, o).first;
      }
      const Outcome& o = it->second;
      if (o.status != "ok") ++failures;
      const double dt = std::isfinite(o.dt) ? o.dt : s.dt;
      csv << problem.name << "," << s.dial << "," << csv_text(s.value) << "," << s.solver_label()
          << "," << (s.solver == "cg" ? fmt(s.tolerance) : "") << "," << fmt(s.spacing) << ","
          << fmt(dt) << "," << fmt(problem.velocity_scale * dt / s.spacing, "%.4g") << ","
          << fmt(o.error) << "," << csv_text(o.reference) << "," << fmt(o.wall_per_sim_second)
          << "," << o.particles << "," << fmt(o.cpu_per_sim_second) << "," << csv_text(o.status)
          << "\n";
      csv.flush();
      std::printf("%-15s %-9s %-28s %12.4g %12.4g %9ld %s\n", problem.name.c_str(), s.dial.c_str(),
                  s.value.c_str(), o.error, o.wall_per_sim_second, o.particles,
                  o.status == "ok" ? "" : o.status.c_str());
      std::fflush(stdout);
    }
  }
  std::printf("wrote %s in %.1f s\n", csv_path.c_str(), since(t_all));
  return failures == 0 ? 0 : 1;
}
