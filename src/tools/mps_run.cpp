// mps_run: runs a scene offline, with no ROS, and writes ParaView frames, probes and a summary.
//   mps_run SCENE.yaml [--duration S] [--out DIR] [--set key=value]... [--no-frames] [--quiet]
//           [--stop-after EVENT[:S]] [--surface]
//   mps_run --scene-reference      (prints every scene key: docs/scene-reference.md)
// --stop-after ends the run S seconds of simulated time (default 0) after the first event of type
// EVENT (e.g. thread_broke), so that a sweep need not simulate a fixed, long duration.
// --surface writes the display surfaces (frames/surface_NNNNN.vtp, surface.pvd) with every frame,
// as the scene's output.surface: true does; their build time is the "surface" phase.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "mps_sim/app/simulation_run.hpp"
#include "mps_sim/scene/scene.hpp"
#include "mps_sim/scene/scene_reference.hpp"

namespace {

std::atomic<bool> g_stop{false};  // the only global: set by the SIGINT handler
void on_signal(int) {
  g_stop = true;
}

void usage() {
  std::cerr << "usage: mps_run SCENE.yaml [--duration S] [--out DIR] [--set key=value]... "
               "[--no-frames] [--quiet] [--stop-after EVENT[:S]] [--surface]\n"
               "       mps_run --scene-reference   (every scene key, as markdown)\n";
}

struct Args {
  std::string scene, out = "out";
  double duration = -1.0;
  std::vector<std::string> overrides;
  bool frames = true, quiet = false, surface = false;
  std::string stop_event;   // --stop-after: the event type
  double stop_delay = 0.0;  // and the simulated time to run on after it
};

bool parse(int argc, char** argv, Args& a, std::string& error) {
  for (int k = 1; k < argc; ++k) {
    const std::string s = argv[k];
    auto value = [&](const char* flag) -> std::string {
      if (k + 1 >= argc) {
        error = std::string(flag) + " needs a value";
        return "";
      }
      return argv[++k];
    };
    if (s == "--duration") {
      const std::string v = value("--duration");
      if (!error.empty()) return false;
      try {
        a.duration = std::stod(v);
      } catch (...) {
        error = "--duration: not a number: " + v;
        return false;
      }
      if (!(a.duration > 0)) {
        error = "--duration must be > 0";
        return false;
      }
    } else if (s == "--out") {
      a.out = value("--out");
    } else if (s == "--set") {
      a.overrides.push_back(value("--set"));
    } else if (s == "--stop-after") {
      const std::string v = value("--stop-after");
      if (!error.empty()) return false;
      const auto colon = v.find(':');
      a.stop_event = v.substr(0, colon);
      if (colon != std::string::npos) {
        try {
          a.stop_delay = std::stod(v.substr(colon + 1));
        } catch (...) {
          error = "--stop-after: not a number of seconds: " + v.substr(colon + 1);
          return false;
        }
      }
      if (a.stop_event.empty() || !(a.stop_delay >= 0.0)) {
        error = "--stop-after: expected EVENT or EVENT:SECONDS (>= 0), got " + v;
        return false;
      }
    } else if (s == "--no-frames") {
      a.frames = false;
    } else if (s == "--quiet") {
      a.quiet = true;
    } else if (s == "--surface") {
      a.surface = true;
    } else if (s == "--scene-reference") {
      mps::write_scene_reference(std::cout, mps::EffectRegistry::builtin());
      std::exit(0);
    } else if (s == "-h" || s == "--help") {
      usage();
      std::exit(0);
    } else if (!s.empty() && s[0] == '-') {
      error = "unknown option " + s;
      return false;
    } else if (a.scene.empty()) {
      a.scene = s;
    } else {
      error = "more than one scene file given";
      return false;
    }
    if (!error.empty()) return false;
  }
  if (a.scene.empty()) error = "no scene file given";
  return error.empty();
}

}  // namespace

int main(int argc, char** argv) {
  Args args;
  std::string error;
  if (!parse(argc, argv, args, error)) {
    std::cerr << "mps_run: " << error << "\n";
    usage();
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const auto registry = mps::EffectRegistry::builtin();
    mps::Scene scene = mps::load_scene(args.scene, registry, args.overrides);
    mps::RunOptions options;
    options.duration = args.duration > 0 ? args.duration : scene.duration;
    options.out_dir = args.out;
    options.write_frames = args.frames;
    options.surface = args.surface;
    options.stop = &g_stop;
    mps::SimulationRun run(scene, options);
    const auto t0 = std::chrono::steady_clock::now();
    double last_print = -1.0;
    const double t_start = scene.world->time;
    bool stopped_after_event = false;
    double stop_at = -1.0;  // simulated time to stop at, once the --stop-after event has come
    std::size_t events_seen = 0;
    const auto summary = run.run([&](const mps::StepReport& r) {
      if (!args.stop_event.empty()) {
        const auto& events = scene.stepper->events().all();
        for (; stop_at < 0.0 && events_seen < events.size(); ++events_seen) {
          if (events[events_seen].type == args.stop_event) {
            stop_at = events[events_seen].time + args.stop_delay;
          }
        }
        if (stop_at >= 0.0 && scene.world->time >= stop_at - 1e-12 && !g_stop) {
          stopped_after_event = true;
          return false;
        }
      }
      if (args.quiet) return true;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (wall - last_print < 0.25) return true;
      last_print = wall;
      const double done = (scene.world->time - t_start) / options.duration;
      const int bar = static_cast<int>(30 * std::min(1.0, done));
      std::fprintf(stderr, "\r[%-30s] %3.0f%% t=%.3f s rtf=%.3f dt=%.2e (%s) it=%d  ",
                   std::string(bar, '#').c_str(), 100 * done, scene.world->time,
                   (scene.world->time - t_start) / wall, r.dt, r.dt_bound.c_str(),
                   r.solver_iterations);
      return true;
    });
    if (!args.quiet) std::fprintf(stderr, "\n");
    const std::size_t n = summary.particles();
    std::printf(
        "%s: %zu particles (%zu fluid, %zu solid, %zu wall, %zu dummy), %lld steps, %.3f s "
        "simulated in %.2f s (rtf %.3f), %.3g particle-steps/s\n",
        scene.name.c_str(), n, summary.fluid, summary.solid, summary.wall, summary.dummy,
        static_cast<long long>(summary.steps), summary.sim_time - t_start, summary.wall_time,
        (summary.sim_time - t_start) / summary.wall_time,
        double(n) * summary.steps / summary.wall_time);
    std::printf(
        "phases (s): neighbors %.2f, explicit %.2f, solids %.2f, ppe assembly %.2f, ppe solve "
        "%.2f, correction %.2f, output %.2f, surface %.2f (neighbour lists built %zu times); "
        "results in %s/\n",
        summary.phase.neighbors, summary.phase.explicit_terms, summary.phase.solids,
        summary.phase.ppe_assembly, summary.phase.ppe_solve, summary.phase.correction,
        summary.output_time, summary.phase.surface, scene.stepper->neighbor_builds(),
        args.out.c_str());
    if (summary.solid_iterations > 0) {
      std::printf("implicit solid: %.2f iterations per step, largest final residual %.3g\n",
                  static_cast<double>(summary.solid_iterations) / summary.steps,
                  summary.max_solid_residual);
    }
    if (summary.surfaces > 0) {
      std::printf("surfaces: %d built, %.1f ms each; a step takes %.1f ms on average\n",
                  summary.surfaces, 1e3 * summary.phase.surface / summary.surfaces,
                  summary.steps > 0 ? 1e3 * summary.phase.total() / double(summary.steps) : 0.0);
    }
    if (!summary.failure.empty()) {
      std::cerr << "mps_run: " << summary.failure << "\n";
      return 1;
    }
    if (stopped_after_event) {
      std::printf("stopped %g s after the first %s event (--stop-after)\n", args.stop_delay,
                  args.stop_event.c_str());
      return 0;
    }
    if (!summary.stopped.empty()) {
      std::cerr << "mps_run: " << summary.stopped << " (files are complete)\n";
      return 130;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mps_run: " << e.what() << "\n";
    return 1;
  }
}
