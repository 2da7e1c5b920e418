// mps_bench: performance benchmark (docs/performance.md) -- not a test, it asserts nothing.
//
//   mps_bench [--quick] [--scene FILE]... [--sizes L0,L0,...] [--steps N | --seconds S]
//             [--warmup N] [--set key=value]... [--csv FILE] [--scenes-dir DIR] [--threads N]
//             [--no-fork] [--surface]
//
// For each scene and particle spacing l0 it loads the scene (time_step.dt scaled with l0, so the
// Courant number stays that of the scene file), takes a few untimed warm-up steps, then times N
// steps and prints: particles, steps/s, particle-steps/s, real-time factor, the split of the time
// over the stepper's phases (neighbours, explicit terms, elastic sub-steps, PPE assembly, PPE
// solve, correction, output) in % and in microseconds per particle-step, and the memory per
// particle. Each effect of the scene is also timed alone (time_effects): microseconds per
// particle-step and its share of the mean step.
//
// Display surfaces (ParticleSurface, OpenVDB) are output, built per frame: they are timed only when
// the scene's output.surface asks for them or --surface is given, as their own phase "surface".
//
// Definitions (also printed under the table):
//   * stepping time is measured around Stepper::step(); the phase times are the stepper's own
//     timers (Stepper::total_phase_times, differences over the timed steps); "other" is the
//     part of a step outside those timers (state copy for rollback, time-step choice).
//   * output is what mps_run would spend per step: one VTU frame written with mps::write_vtu
//     (best of 3, to a temporary directory) times dt / output.frame_interval, plus one sampling
//     of every probe divided by output.probe_every.
//   * surface (when asked for): one build of every output.surface material's surface (best of 3)
//     times dt / output.frame_interval, as mps_run builds them with each frame; also printed as
//     ms per frame and as a ratio to the mean step.
//   * wall = stepping + output + surface; steps/s, particle-steps/s and the real-time factor
//   (simulated s
//     per wall s) are computed from it. "particles" counts fluid, wall and dummy particles.
//   * memory: VmRSS / VmHWM of /proc/self/status. Each case runs in its own forked process. The
//     scene is first loaded once at its own spacing (to read l0 and dt, and to pay one-time
//     library set-up), freed and trimmed (malloc_trim), and VmHWM is reset (clear_refs); then
//     B/p load = (RSS after loading - RSS before) / particles (particle arrays, lattice) and
//     B/p peak = (HWM after the timed steps - RSS before) / particles (adds neighbour lists, PPE
//     matrix and factor, rollback copy, OpenMP stacks). B/p est is mps::estimated_bytes, the
//     scene loader's memory guard, for comparison.
//   * threads: --threads N (default: OpenMP's, i.e. OMP_NUM_THREADS or every core). On a shared,
//     loaded machine oversubscribed OpenMP barriers can cost far more than they gain: compare
//     with --threads 1. The header prints the load average for that reason.
//
// Why not Google Benchmark (libbenchmark-dev is installed)? Its model is "repeat a pure function
// until the timing is statistically stable". A simulation step is not pure: every step changes
// the state and the cost of the next one (a dam break spreads out, neighbour lists get rebuilt,
// the PPE changes), and what we want is a per-phase split taken from the stepper's internal
// timers plus memory and real-time factor per scene and size, in one readable table. Google
// Benchmark could carry these as user counters, but the result would be one wide line per
// counter set, and its repetition/fixture machinery would only add noise here. A small table
// tool is clearer; it also writes a CSV for plots and regression tracking.
#include <malloc.h>
#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "mps_sim/io/particle_surface.hpp"
#include "mps_sim/io/vtu_writer.hpp"
#include "mps_sim/scene/scene.hpp"
#include "mps_sim/sim/stepper.hpp"
#include "scenes_dir.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// ---- options ------------------------------------------------------------------------------------

struct CaseSpec {
  std::string scene;     // path
  double spacing = 0.0;  // 0: the scene's own
};

struct Options {
  bool quick = false;
  std::vector<std::string> scenes;
  std::vector<double> sizes;
  long steps = 0;        // 0: choose from --seconds
  double seconds = 0.0;  // target timed seconds per case (0: default)
  int warmup = 5;
  std::vector<std::string> overrides;
  std::string csv, scenes_dir;
  bool fork = true;
  bool surface = false;  // time the display surfaces even if the scene does not ask
  int threads = 0;       // 0: the OpenMP default (OMP_NUM_THREADS or all cores)
};

void usage() {
  std::cerr
      << "usage: mps_bench [--quick] [--scene FILE]... [--sizes L0,L0,...] [--steps N | --seconds "
         "S]\n"
         "                 [--warmup N] [--set key=value]... [--csv FILE] [--scenes-dir DIR] "
         "[--threads N] [--no-fork] [--surface]\n"
         "  default: dam_break_2d (l0 0.025, 0.0125, 0.00625) and hydrostatic_3d (l0 0.05,\n"
         "  0.0375, 0.025), ~10 s timed per case; --quick: two smaller sizes each, ~3 s per case.\n"
         "  --sizes applies to every scene; --steps fixes the timed step count instead of "
         "--seconds.\n"
         "  --surface: also time the display surfaces (as the scene's output.surface: true).\n";
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !(x > 0)) {
      throw std::invalid_argument("--sizes: bad spacing '" + item +
                                  "' (expected e.g. 0.025,0.0125)");
    }
    v.push_back(x);
  }
  return v;
}

bool parse(int argc, char** argv, Options& o, std::string& error) {
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string s = argv[k];
      auto value = [&]() -> std::string {
        if (k + 1 >= argc) throw std::invalid_argument(s + " needs a value");
        return argv[++k];
      };
      if (s == "--quick") {
        o.quick = true;
      } else if (s == "--scene") {
        o.scenes.push_back(value());
      } else if (s == "--sizes") {
        o.sizes = parse_list(value());
      } else if (s == "--steps") {
        o.steps = std::stol(value());
        if (o.steps < 1) throw std::invalid_argument("--steps must be >= 1");
      } else if (s == "--seconds") {
        o.seconds = std::stod(value());
        if (!(o.seconds > 0)) throw std::invalid_argument("--seconds must be > 0");
      } else if (s == "--warmup") {
        o.warmup = std::stoi(value());
        if (o.warmup < 0) throw std::invalid_argument("--warmup must be >= 0");
      } else if (s == "--set") {
        o.overrides.push_back(value());
      } else if (s == "--csv") {
        o.csv = value();
      } else if (s == "--scenes-dir") {
        o.scenes_dir = value();
      } else if (s == "--threads") {
        o.threads = std::stoi(value());
        if (o.threads < 0) throw std::invalid_argument("--threads must be >= 0");
      } else if (s == "--no-fork") {
        o.fork = false;
      } else if (s == "--surface") {
        o.surface = true;
      } else if (s == "-h" || s == "--help") {
        usage();
        std::exit(0);
      } else {
        throw std::invalid_argument("unknown option " + s);
      }
    }
  } catch (const std::invalid_argument& e) {
    // std::stoi & co. throw with just the function's name: say which argument was bad.
    const std::string what = e.what();
    error = what.rfind("sto", 0) == 0 ? "bad number in the arguments" : what;
    return false;
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
  return true;
}

// ---- memory
// ---------------------------------------------------------------------------------------

// A field of /proc/self/status in bytes (VmRSS, VmHWM), 0 if unavailable.
double proc_status_bytes(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const std::string prefix = std::string(key) + ":";
  while (std::getline(in, line)) {
    if (line.compare(0, prefix.size(), prefix) == 0) {
      return std::atof(line.c_str() + prefix.size()) * 1024.0;  // "VmRSS:   1234 kB"
    }
  }
  return 0.0;
}

// ---- one case
// ---------------------------------------------------------------------------------------

// Plain data, so a forked child can send it through a pipe as bytes.
struct CaseResult {
  bool ok = false;
  char error[512] = {0};
  char scene[64] = {0};
  int dimension = 0;
  double spacing = 0, dt = 0;
  long particles = 0, fluid = 0;
  long steps = 0;
  double sim_time = 0;   // simulated s of the timed steps
  double step_wall = 0;  // s in Stepper::step over the timed steps
  double neighbors = 0, explicit_terms = 0, solids = 0, ppe_assembly = 0, ppe_solve = 0,
         correction = 0;
  double output = 0;        // amortised output time over the timed steps (s)
  double frame_time = 0;    // one VTU frame (s)
  double probe_time = 0;    // one probe sampling (s)
  double surface = 0;       // amortised display-surface time over the timed steps (s)
  double surface_time = 0;  // the surfaces of one frame (s), 0 if not asked for
  long surface_triangles = 0;
  int surface_materials = 0;
  int max_iterations = 0;
  int rollbacks = 0;
  long solid_iterations = 0;      // implicit solid: L-BFGS iterations over the timed steps
  int max_solid_iterations = 0;   // in one step
  double max_solid_residual = 0;  // its largest final relative residual
  // Each effect of the pipeline timed alone (time_effects): seconds per step of its
  // add_acceleration + end_step, best of 3.
  static constexpr int kMaxEffects = 12;
  int effects = 0;
  char effect_name[kMaxEffects][32] = {};
  double effect_time[kMaxEffects] = {};
  double rss_before = 0, rss_loaded = 0, hwm_end = 0, estimated_bytes = 0;
};

std::string fmt(double x, const char* f = "%.4g") {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

// The machine's load average: the numbers are only comparable between runs on an idle machine.
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  if (!(in >> a >> b >> c)) return "?";
  return fmt(a, "%.2f") + " " + fmt(b, "%.2f") + " " + fmt(c, "%.2f");
}

// The cost of each effect: the stepper times its phases, not its effects
// (they share "explicit", and their end_step "correction"), so each effect's two per-step calls,
// add_acceleration and end_step, are timed here alone, best of 3, on the state the timed steps
// left and with the stepper's last neighbour lists. It changes the state (the calls advance the
// effects' own fields), so it is the last thing a case does.
void time_effects(mps::Scene& scene, CaseResult& r) {
  mps::World& world = *scene.world;
  const mps::Stepper& stepper = *scene.stepper;
  const double dt = stepper.settings().time_step.dt;
  std::vector<mps::Vec3> acc;
  mps::EventLog events;
  for (const auto& effect : stepper.pipeline()) {
    if (r.effects == CaseResult::kMaxEffects) break;
    double best = 1e30;
    for (int k = 0; k < 3; ++k) {
      acc.assign(world.particles.size(), mps::Vec3::Zero());
      const mps::MpsOperators ops(world, stepper.neighbors());
      const mps::EffectContext ctx{world, ops, dt};
      const auto t0 = Clock::now();
      effect->add_acceleration(ctx, acc);
      effect->end_step(ctx, events);
      best = std::min(best, since(t0));
    }
    std::snprintf(r.effect_name[r.effects], sizeof r.effect_name[0], "%s", effect->name().c_str());
    r.effect_time[r.effects++] = best;
  }
}

CaseResult run_case(const CaseSpec& spec, const Options& o, double target_seconds,
                    const std::string& tmp_dir) {
  CaseResult r;
  const auto registry = mps::EffectRegistry::builtin();
  std::vector<std::string> overrides = o.overrides;
  {
    // Load the scene once as it is: it reads the scene's own l0 and dt (dt is scaled with l0 to
    // keep the Courant number), and it pays the one-time costs (library and allocator set-up)
    // that would otherwise count as the case's memory.
    const mps::Scene base = mps::load_scene(spec.scene, registry, o.overrides);
    const auto& ts = base.stepper->settings().time_step;
    if (spec.spacing > 0) {
      const double dt = ts.dt * spec.spacing / base.world->spacing;
      overrides.push_back("spacing=" + fmt(spec.spacing, "%.12g"));
      overrides.push_back(std::string(ts.adaptive ? "time_step.max_dt=" : "time_step.dt=") +
                          fmt(dt, "%.12g"));
    }
  }
  // Memory baseline: give the freed base scene back to the OS and reset the peak (VmHWM) so it
  // counts this case only ("5" > clear_refs, Linux >= 4.0; harmless where refused).
  malloc_trim(0);
  {
    std::ofstream clear("/proc/self/clear_refs");
    if (clear) clear << "5";
  }
  r.rss_before = proc_status_bytes("VmRSS");
  mps::Scene scene = mps::load_scene(spec.scene, registry, overrides);
  r.rss_loaded = proc_status_bytes("VmRSS");
  mps::World& world = *scene.world;
  mps::Stepper& stepper = *scene.stepper;
  std::snprintf(r.scene, sizeof r.scene, "%s", scene.name.c_str());
  r.dimension = world.dimension();
  r.spacing = world.spacing;
  r.dt = stepper.settings().time_step.dt;
  r.particles = static_cast<long>(world.particles.size());
  r.fluid = static_cast<long>(world.count(mps::ParticleKind::Fluid));
  r.estimated_bytes =
      mps::estimated_bytes(world.particles.size(), world.dimension(), world.radii.largest());

  try {
    // Warm-up (untimed): first neighbour build, solver analysis, caches. At least one step.
    for (int k = 0; k < std::max(1, o.warmup); ++k) stepper.step();

    // Timed steps: exactly --steps, or as many as fit in the time budget (at least 10).
    const mps::PhaseTimes before = stepper.total_phase_times();
    const double t_begin = world.time;
    const auto t0 = Clock::now();
    long steps = 0;
    while (o.steps > 0 ? steps < o.steps : (steps < 10 || since(t0) < target_seconds)) {
      const mps::StepReport rep = stepper.step();
      ++steps;
      r.max_iterations = std::max(r.max_iterations, rep.solver_iterations);
      r.rollbacks += rep.rollbacks;
      r.solid_iterations += rep.solid_iterations;
      r.max_solid_iterations = std::max(r.max_solid_iterations, rep.solid_iterations);
      r.max_solid_residual = std::max(r.max_solid_residual, rep.solid_residual);
    }
    r.step_wall = since(t0);
    r.steps = steps;
    r.sim_time = world.time - t_begin;
    const mps::PhaseTimes& after = stepper.total_phase_times();
    r.neighbors = after.neighbors - before.neighbors;
    r.explicit_terms = after.explicit_terms - before.explicit_terms;
    r.solids = after.solids - before.solids;
    r.ppe_assembly = after.ppe_assembly - before.ppe_assembly;
    r.ppe_solve = after.ppe_solve - before.ppe_solve;
    r.correction = after.correction - before.correction;

    // Output: one VTU frame (best of 3) and one probe sampling, amortised like mps_run does.
    const std::string vtu = tmp_dir + "/bench_frame.vtu";
    r.frame_time = 1e30;
    for (int k = 0; k < 3; ++k) {
      const auto f0 = Clock::now();
      mps::write_vtu(vtu, world);
      r.frame_time = std::min(r.frame_time, since(f0));
    }
    std::remove(vtu.c_str());
    {
      mps::StepReport last;
      std::vector<double> row;
      const auto p0 = Clock::now();
      for (const auto& p : scene.probes) p->sample(world, stepper, last, row);
      r.probe_time = since(p0);
    }
    const double frames = r.sim_time / scene.output.frame_interval;
    r.output = frames * r.frame_time + double(steps) / scene.output.probe_every * r.probe_time;
    // Display surfaces: only when asked for (nothing is built otherwise).
    if (o.surface || scene.output.surface.enabled) {
      mps::ParticleSurface surface(scene.output.surface, world.spacing);
      r.surface_time = 1e30;
      for (int k = 0; k < 3; ++k) {
        double t = 0.0;
        long triangles = 0;
        for (const auto& name : scene.output.surface.materials) {
          const auto mesh = surface.build(world, world.material_index(name));
          t += surface.stats().last_seconds;
          triangles += static_cast<long>(mesh.triangles.size());
        }
        r.surface_time = std::min(r.surface_time, t);
        r.surface_triangles = triangles;
      }
      r.surface_materials = static_cast<int>(scene.output.surface.materials.size());
      r.surface = frames * r.surface_time;
    }
    r.hwm_end = proc_status_bytes("VmHWM");
    time_effects(scene, r);
    r.ok = true;
  } catch (const std::exception& e) {
    std::snprintf(r.error, sizeof r.error, "%s", e.what());
  }
  return r;
}

// Runs a case in a forked child (fresh heap, so VmHWM is the case's own peak). The parent never
// enters an OpenMP region, so forking is safe with libgomp.
CaseResult run_isolated(const CaseSpec& spec, const Options& o, double target,
                        const std::string& tmp_dir) {
  if (!o.fork) return run_case(spec, o, target, tmp_dir);
  int fd[2];
  if (pipe(fd) != 0) return run_case(spec, o, target, tmp_dir);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fd[0]);
    close(fd[1]);
    return run_case(spec, o, target, tmp_dir);
  }
  if (pid == 0) {
    close(fd[0]);
    CaseResult r;
    try {
      r = run_case(spec, o, target, tmp_dir);
    } catch (const std::exception& e) {
      std::snprintf(r.error, sizeof r.error, "%s", e.what());
    }
    const char* p = reinterpret_cast<const char*>(&r);
    std::size_t left = sizeof r;
    while (left > 0) {
      const ssize_t w = write(fd[1], p, left);
      if (w <= 0) break;
      p += w;
      left -= static_cast<std::size_t>(w);
    }
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  CaseResult r;
  char* p = reinterpret_cast<char*>(&r);
  std::size_t got = 0;
  while (got < sizeof r) {
    const ssize_t n = read(fd[0], p + got, sizeof r - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (got != sizeof r) {
    r = CaseResult{};
    std::snprintf(r.error, sizeof r.error, "benchmark process died (status %d)", status);
  }
  return r;
}

// ---- table
// ------------------------------------------------------------------------------------------

constexpr int kParts = 9;
struct Derived {
  double wall, steps_per_s, psteps_per_s, rtf, other;
  double pct[kParts];  // neighbors, explicit, solids, assembly, solve, correction, output,
                       // surface, other
  double us[kParts];   // microseconds per particle-step, same order
  double us_total;
  double bpp_load, bpp_peak, bpp_est, peak_mb;
};

Derived derive(const CaseResult& r) {
  Derived d{};
  d.wall = r.step_wall + r.output + r.surface;
  d.steps_per_s = r.steps / d.wall;
  d.psteps_per_s = double(r.particles) * r.steps / d.wall;
  d.rtf = r.sim_time / d.wall;
  d.other = std::max(0.0, r.step_wall - (r.neighbors + r.explicit_terms + r.solids +
                                         r.ppe_assembly + r.ppe_solve + r.correction));
  const double parts[kParts] = {r.neighbors,    r.explicit_terms, r.solids,
                                r.ppe_assembly, r.ppe_solve,      r.correction,
                                r.output,       r.surface,        d.other};
  const double ps = double(r.particles) * r.steps;
  for (int k = 0; k < kParts; ++k) {
    d.pct[k] = 100.0 * parts[k] / d.wall;
    d.us[k] = 1e6 * parts[k] / ps;
  }
  d.us_total = 1e6 * d.wall / ps;
  d.bpp_load = (r.rss_loaded - r.rss_before) / r.particles;
  d.bpp_peak = (r.hwm_end - r.rss_before) / r.particles;
  d.bpp_est = r.estimated_bytes / r.particles;
  d.peak_mb = r.hwm_end / (1024.0 * 1024.0);
  return d;
}

void print_tables(const std::vector<CaseResult>& results) {
  std::printf("\n%-15s %8s %7s %6s %8s %9s %9s %10s %8s %7s %8s %8s %8s %8s\n", "scene", "l0",
              "parts", "fluid", "steps", "dt", "steps/s", "p-steps/s", "RTF", "max_it", "peakMiB",
              "B/p load", "B/p peak", "B/p est");
  for (const auto& r : results) {
    if (!r.ok) {
      std::printf("%-15s %8.5g FAILED: %s\n", r.scene[0] ? r.scene : "?", r.spacing, r.error);
      continue;
    }
    const Derived d = derive(r);
    std::printf("%-15s %8.5g %7ld %6ld %8ld %9.3g %9.1f %10.3g %8.4f %7d %8.1f %8.0f %8.0f %8.0f\n",
                r.scene, r.spacing, r.particles, r.fluid, r.steps, r.dt, d.steps_per_s,
                d.psteps_per_s, d.rtf, r.max_iterations, d.peak_mb, d.bpp_load, d.bpp_peak,
                d.bpp_est);
  }
  for (const auto& r : results) {
    if (!r.ok || r.solid_iterations == 0) continue;
    std::printf(
        "%-15s %8.5g implicit solid: %.2f iterations per step (max %d), largest final "
        "residual %.3g, %.3g ms per step\n",
        r.scene, r.spacing, static_cast<double>(r.solid_iterations) / r.steps,
        r.max_solid_iterations, r.max_solid_residual, 1e3 * r.solids / r.steps);
  }
  static const char* names[kParts] = {"nbr",  "expl",   "solids",  "ppe_asm", "ppe_sol",
                                      "corr", "output", "surface", "other"};
  std::printf("\nphase split: %% of wall | microseconds per particle-step\n");
  std::printf("%-15s %8s ", "scene", "l0");
  for (const char* n : names) std::printf("%7s%% ", n);
  std::printf("|");
  for (const char* n : names) std::printf(" %7s", n);
  std::printf(" %7s\n", "total");
  for (const auto& r : results) {
    if (!r.ok) continue;
    const Derived d = derive(r);
    std::printf("%-15s %8.5g ", r.scene, r.spacing);
    for (double p : d.pct) std::printf("%7.1f%% ", p);
    std::printf("|");
    for (double u : d.us) std::printf(" %7.3f", u);
    std::printf(" %7.3f\n", d.us_total);
  }
  std::printf(
      "\neffects, each timed alone (add_acceleration + end_step, best of 3, on the last state): "
      "microseconds per particle-step (%% of the mean step)\n");
  for (const auto& r : results) {
    if (!r.ok || r.effects == 0) continue;
    const double step = r.step_wall / double(r.steps);
    std::printf("%-15s %8.5g ", r.scene, r.spacing);
    for (int k = 0; k < r.effects; ++k) {
      std::printf(" %s %.3f (%.1f%%)", r.effect_name[k], 1e6 * r.effect_time[k] / r.particles,
                  100.0 * r.effect_time[k] / step);
    }
    std::printf("\n");
  }
  for (const auto& r : results) {
    if (!r.ok || r.surface_materials == 0) continue;
    const double step = r.step_wall / double(r.steps);
    std::printf(
        "surface %-15s %8.5g: %.1f ms per frame (%d material(s), %ld triangles) = %.2f "
        "steps of %.1f ms\n",
        r.scene, r.spacing, 1e3 * r.surface_time, r.surface_materials, r.surface_triangles,
        r.surface_time / step, 1e3 * step);
  }
  std::printf(
      "\nwall = stepping + output + surface; output = one VTU frame (best of 3) x "
      "dt/frame_interval\n"
      "+ one probe sampling / probe_every; surface (only when asked for) = the display surfaces "
      "of\n"
      "one frame (best of 3) x dt/frame_interval; other = step time outside the phase timers.\n"
      "RTF = simulated s / wall s. B/p = bytes per particle: RSS growth on loading, HWM growth\n"
      "over the case (own process), and mps::estimated_bytes (the loader's memory guard).\n");
}

void write_csv(const std::string& path, const std::vector<CaseResult>& results, int threads) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write CSV");
  out << "scene,dimension,spacing,dt,particles,fluid,steps,threads,sim_time_s,wall_s,steps_per_s,"
         "particle_steps_per_s,real_time_factor,max_solver_iterations,rollbacks,"
         "pct_neighbors,pct_explicit,pct_solids,pct_ppe_assembly,pct_ppe_solve,pct_correction,pct_"
         "output,pct_surface,"
         "pct_other,us_neighbors,us_explicit,us_solids,us_ppe_assembly,us_ppe_solve,us_correction,"
         "us_output,us_surface,us_other,us_total,vtu_frame_s,surface_frame_s,peak_rss_mib,"
         "bytes_per_particle_load,bytes_per_particle_peak,bytes_per_particle_estimate,"
         "us_effects,solid_iterations_per_step,max_solid_residual,status\n";
  for (const auto& r : results) {
    if (!r.ok) {
      std::string e = r.error;
      std::replace(e.begin(), e.end(), '"', '\'');
      out << (r.scene[0] ? r.scene : "?") << "," << r.dimension << "," << r.spacing
          << std::string(41, ',') << "\"failed: " << e << "\"\n";
      continue;
    }
    const Derived d = derive(r);
    out << r.scene << "," << r.dimension << "," << r.spacing << "," << r.dt << "," << r.particles
        << "," << r.fluid << "," << r.steps << "," << threads << "," << r.sim_time << "," << d.wall
        << "," << d.steps_per_s << "," << d.psteps_per_s << "," << d.rtf << "," << r.max_iterations
        << "," << r.rollbacks;
    for (double p : d.pct) out << "," << p;
    for (double u : d.us) out << "," << u;
    out << "," << d.us_total << "," << r.frame_time << "," << r.surface_time << "," << d.peak_mb
        << "," << d.bpp_load << "," << d.bpp_peak << "," << d.bpp_est << ",\"";
    for (int k = 0; k < r.effects; ++k) {  // "name=us;name=us": per particle-step, timed alone
      out << (k ? ";" : "") << r.effect_name[k] << "=" << 1e6 * r.effect_time[k] / r.particles;
    }
    out << "\"," << static_cast<double>(r.solid_iterations) / std::max(1L, r.steps) << ","
        << r.max_solid_residual << ",ok\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string error;
  if (!parse(argc, argv, o, error)) {
    std::cerr << "mps_bench: " << error << "\n";
    usage();
    return 2;
  }
  const std::string dir = mps_tools::find_scenes_dir(o.scenes_dir);
  std::vector<CaseSpec> cases;
  if (o.scenes.empty()) {
    const std::vector<double> dam =
        o.quick ? std::vector<double>{0.025, 0.0125} : std::vector<double>{0.025, 0.0125, 0.00625};
    const std::vector<double> tank =
        o.quick ? std::vector<double>{0.05, 0.0375} : std::vector<double>{0.05, 0.0375, 0.025};
    for (double l0 : o.sizes.empty() ? dam : o.sizes)
      cases.push_back({dir + "/dam_break_2d.yaml", l0});
    for (double l0 : o.sizes.empty() ? tank : o.sizes)
      cases.push_back({dir + "/hydrostatic_3d.yaml", l0});
  } else {
    for (const auto& s : o.scenes) {
      if (o.sizes.empty()) {
        cases.push_back({s, 0.0});
      } else {
        for (double l0 : o.sizes) cases.push_back({s, l0});
      }
    }
  }
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const double target = o.seconds > 0 ? o.seconds : (o.quick ? 3.0 : 10.0);
  const int threads = omp_get_max_threads();

  char tmpl[] = "/tmp/mps_bench_XXXXXX";
  const char* tmp = mkdtemp(tmpl);
  const std::string tmp_dir = tmp ? tmp : "/tmp";

  std::printf(
      "mps_bench: %zu cases, %d OpenMP threads, %s per case, %d warm-up steps, "
      "load average %s (%u CPUs)\n",
      cases.size(), threads,
      o.steps > 0 ? (std::to_string(o.steps) + " timed steps").c_str()
                  : ("~" + fmt(target, "%.3g") + " s timed").c_str(),
      std::max(1, o.warmup), load_average().c_str(),
      static_cast<unsigned>(sysconf(_SC_NPROCESSORS_ONLN)));
  {
    // libgomp's default barrier spins; with more runnable threads than cores (a shared
    // machine) a spinning thread burns the time slice of the one it waits for, and small scenes
    // slow down tens of times. Say so, since it decides what the numbers mean.
    std::ifstream in("/proc/loadavg");
    double load = 0.0;
    in >> load;
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    if (threads > 1 && !policy && load > 0.5 * double(sysconf(_SC_NPROCESSORS_ONLN))) {
      std::printf(
          "note: the machine is busy and OMP_WAIT_POLICY is unset: spinning OpenMP "
          "barriers may dominate; compare with OMP_WAIT_POLICY=passive or --threads 1\n");
    }
  }
  std::fflush(stdout);
  const auto t_all = Clock::now();
  std::vector<CaseResult> results;
  for (const auto& c : cases) {
    std::fprintf(stderr, "  %s l0=%s ... ", fs::path(c.scene).stem().c_str(),
                 c.spacing > 0 ? fmt(c.spacing).c_str() : "(scene)");
    const auto t0 = Clock::now();
    CaseResult r = run_isolated(c, o, target, tmp_dir);
    if (!r.scene[0]) std::snprintf(r.scene, sizeof r.scene, "%s", fs::path(c.scene).stem().c_str());
    if (r.spacing == 0) r.spacing = c.spacing;
    std::fprintf(stderr, "%s (%.1f s)\n", r.ok ? "done" : r.error, since(t0));
    results.push_back(r);
  }
  if (tmp) fs::remove_all(tmp_dir);
  print_tables(results);
  std::printf("total bench time %.1f s; load average at the end %s\n", since(t_all),
              load_average().c_str());
  if (!o.csv.empty()) {
    try {
      if (fs::path(o.csv).has_parent_path()) fs::create_directories(fs::path(o.csv).parent_path());
      write_csv(o.csv, results, threads);
      std::printf("wrote %s\n", o.csv.c_str());
    } catch (const std::exception& e) {
      std::cerr << "mps_bench: " << e.what() << "\n";
      return 1;
    }
  }
  for (const auto& r : results) {
    if (!r.ok) return 1;
  }
  return 0;
}
