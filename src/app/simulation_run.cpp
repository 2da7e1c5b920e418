#include "mps_sim/app/simulation_run.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

#include "mps_sim/io/csv_writer.hpp"
#include "mps_sim/io/vtu_writer.hpp"

namespace mps {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

SimulationRun::SimulationRun(Scene& scene, RunOptions options)
    : scene_(scene), options_(std::move(options)) {
  columns_.push_back("time");
  for (const auto& p : scene_.probes) {
    for (const auto& c : p->columns()) columns_.push_back(c);
  }
}

void SimulationRun::sample(const StepReport& last) {
  std::vector<double> row{scene_.world->time};
  for (const auto& p : scene_.probes) p->sample(*scene_.world, *scene_.stepper, last, row);
  rows_.push_back(std::move(row));
}

RunSummary SimulationRun::run(const StepObserver& observer) {
  namespace fs = std::filesystem;
  World& world = *scene_.world;
  Stepper& stepper = *scene_.stepper;
  RunSummary s;
  s.fluid = world.count(ParticleKind::Fluid);
  s.solid = world.count(ParticleKind::Solid);
  s.wall = world.count(ParticleKind::Wall);
  s.dummy = world.count(ParticleKind::Dummy);

  const bool files = !options_.out_dir.empty();
  const bool frames = files && options_.write_frames && scene_.output.vtu;
  // Surfaces only when asked for: otherwise nothing is built, allocated or timed.
  const bool surfaces =
      files && options_.write_frames && (options_.surface || scene_.output.surface.enabled);
  std::unique_ptr<CsvWriter> probe_csv, step_csv;
  std::unique_ptr<PvdSeries> pvd, surface_pvd;
  std::unique_ptr<ParticleSurface> surface;
  std::vector<MaterialSurface> meshes;
  if (files) {
    fs::create_directories(fs::path(options_.out_dir) / "frames");
    probe_csv = std::make_unique<CsvWriter>(options_.out_dir + "/probes.csv", columns_);
    step_csv = std::make_unique<CsvWriter>(
        options_.out_dir + "/steps.csv",
        std::vector<std::string>{"time", "dt", "dt_bound", "max_speed", "courant", "rollbacks",
                                 "solver_iterations", "solver_residual", "max_density_error",
                                 "solid_substeps"});
    if (frames) pvd = std::make_unique<PvdSeries>(options_.out_dir + "/" + scene_.name + ".pvd");
  }
  if (surfaces) {
    surface = std::make_unique<ParticleSurface>(scene_.output.surface, world.spacing);
    surface_pvd = std::make_unique<PvdSeries>(options_.out_dir + "/surface.pvd");
    for (const auto& name : scene_.output.surface.materials) {
      meshes.push_back({world.material_index(name), name, {}});
    }
  }
  int frame = 0;
  double next_frame = world.time;
  auto write_frame = [&]() {
    if (!frames && !surfaces) return;
    char name[64];
    if (surfaces) {
      for (auto& m : meshes) m.mesh = surface->build(world, m.material);
      const auto t0 = Clock::now();
      std::snprintf(name, sizeof name, "frames/surface_%05d.vtp", frame);
      write_vtp(options_.out_dir + "/" + name, meshes);
      surface_pvd->add(world.time, name);
      s.output_time += since(t0);
    }
    if (frames) {
      const auto t0 = Clock::now();
      std::snprintf(name, sizeof name, "frames/frame_%05d.vtu", frame);
      write_vtu(options_.out_dir + "/" + name, world);
      pvd->add(world.time, name);
      s.output_time += since(t0);
    }
    ++frame;
  };

  const auto start = Clock::now();
  const double end_time = world.time + options_.duration;
  StepReport last;
  sample(last);
  if (probe_csv) probe_csv->row(rows_.back());
  write_frame();
  next_frame += scene_.output.frame_interval;
  try {
    while (world.time < end_time - 1e-12) {
      if (options_.stop && options_.stop->load()) {
        s.stopped = "stopped on request at t=" + std::to_string(world.time) + " s";
        break;
      }
      last = stepper.step();
      ++s.steps;
      s.rollbacks += last.rollbacks;
      s.particles_left += last.particles_left;
      s.particles_released += last.particles_released;
      s.max_solver_iterations = std::max(s.max_solver_iterations, last.solver_iterations);
      s.solid_iterations += last.solid_iterations;
      s.max_solid_residual = std::max(s.max_solid_residual, last.solid_residual);
      s.max_density_error = std::max(s.max_density_error, last.max_density_error);
      if (step_csv) write_step(*step_csv, last);
      if (s.steps % scene_.output.probe_every == 0) {
        const auto t0 = Clock::now();
        sample(last);
        if (probe_csv) probe_csv->row(rows_.back());
        s.output_time += since(t0);
      }
      if (world.time >= next_frame - 1e-12) {
        write_frame();
        next_frame += scene_.output.frame_interval;
      }
      if (observer && !observer(last)) {
        s.stopped = "stopped by observer at t=" + std::to_string(world.time) + " s";
        break;
      }
    }
    s.completed = s.stopped.empty();
  } catch (const SimulationFailure& e) {
    s.failure = e.what();
  }
  s.sim_time = world.time;
  s.wall_time = since(start);
  s.phase = stepper.total_phase_times();
  if (surface) {
    s.phase.surface = surface->stats().seconds;
    s.surfaces = surface->stats().builds;
  }
  if (files) {
    CsvWriter events(options_.out_dir + "/events.csv",
                     {"sequence", "time", "type", "x", "y", "z", "value", "total", "message"});
    for (const auto& e : stepper.events().all()) {
      events.row_text({std::to_string(e.sequence), std::to_string(e.time), e.type,
                       std::to_string(e.position.x()), std::to_string(e.position.y()),
                       std::to_string(e.position.z()), std::to_string(e.value),
                       std::to_string(e.total), "\"" + e.message + "\""});
    }
    write_summary(s);
  }
  return s;
}

// One row per step (steps.csv): the step's size and what bound it, the fastest particle and its
// Courant number, the pressure solve and the density error.
void SimulationRun::write_step(CsvWriter& csv, const StepReport& r) const {
  const auto g = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", v);
    return std::string(text);
  };
  const double l0 = scene_.world->spacing;
  csv.row_text({g(scene_.world->time), g(r.dt), r.dt_bound, g(r.max_speed),
                g(r.max_speed * r.dt / l0), std::to_string(r.rollbacks),
                std::to_string(r.solver_iterations), g(r.solver_residual),
                g(r.max_density_error), std::to_string(r.solid_substeps)});
}

void SimulationRun::write_summary(const RunSummary& s) const {
  std::ofstream out(options_.out_dir + "/summary.yaml");
  out << "scene: " << scene_.name << "\n"
      << "file: " << scene_.file << "\n"
      << "particles: {fluid: " << s.fluid << ", solid: " << s.solid << ", wall: " << s.wall
      << ", dummy: " << s.dummy << "}\n"
      << "steps: " << s.steps << "\n"
      << "sim_time_s: " << s.sim_time << "\n"
      << "wall_time_s: " << s.wall_time << "\n"
      << "real_time_factor: " << (s.wall_time > 0 ? s.sim_time / s.wall_time : 0.0) << "\n"
      << "particle_steps_per_s: "
      << (s.wall_time > 0 ? double(s.particles()) * s.steps / s.wall_time : 0.0) << "\n"
      << "phase_time_s: {neighbors: " << s.phase.neighbors
      << ", explicit_terms: " << s.phase.explicit_terms << ", solids: " << s.phase.solids
      << ", ppe_assembly: " << s.phase.ppe_assembly << ", ppe_solve: " << s.phase.ppe_solve
      << ", correction: " << s.phase.correction << ", output: " << s.output_time
      << ", surface: " << s.phase.surface << "}\n"
      << "surfaces_built: " << s.surfaces << "\n"
      << "rollbacks: " << s.rollbacks << "\n"
      << "particles_left_domain: " << s.particles_left << "\n"
      << "particles_released: " << s.particles_released << "\n"
      << "max_solver_iterations: " << s.max_solver_iterations << "\n"
      << "solid_iterations: " << s.solid_iterations << "\n"
      << "max_solid_residual: " << s.max_solid_residual << "\n"
      << "max_density_error: " << s.max_density_error << "\n"
      << "completed: " << (s.completed ? "true" : "false") << "\n";
  if (!s.failure.empty()) out << "failure: \"" << s.failure << "\"\n";
  if (!s.stopped.empty()) out << "stopped: \"" << s.stopped << "\"\n";
}

}  // namespace mps
