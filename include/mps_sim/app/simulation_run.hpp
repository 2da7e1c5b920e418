#pragma once
// Runs a loaded scene for a duration: steps, samples probes, writes the frames (VTU + PVD), the
// probe CSV, a CSV of every step (steps.csv), the events CSV and a summary. Used by mps_run, the benchmark and the accuracy tool.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "mps_sim/io/csv_writer.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {

struct RunOptions {
  double duration = 1.0;
  std::string out_dir;       // empty: write no files
  bool write_frames = true;  // VTU frames (when out_dir is set and the scene asks for them)
  // Display surfaces (surface_NNNNN.vtp + surface.pvd) with every frame even if the scene's
  // output.surface does not ask for them (mps_run --surface). Written only with frames.
  bool surface = false;
  const std::atomic<bool>* stop = nullptr;  // set asynchronously (Ctrl-C) to end the run cleanly
};

struct RunSummary {
  std::int64_t steps = 0;
  double sim_time = 0.0;
  double wall_time = 0.0;    // s
  double output_time = 0.0;  // s spent writing files
  PhaseTimes phase;          // phase.surface: s spent building the display surfaces
  int surfaces = 0;          // display surfaces built (one per material and frame)
  int rollbacks = 0;
  std::size_t particles_left = 0;      // particles that left the domain (removed, with events)
  std::size_t particles_released = 0;  // released by an effect (the air of a burst bubble)
  int max_solver_iterations = 0;
  long solid_iterations = 0;        // implicit solid: L-BFGS iterations, all steps
  double max_solid_residual = 0.0;  // its largest final relative residual
  double max_density_error = 0.0;
  std::size_t fluid = 0, solid = 0, wall = 0, dummy = 0;
  std::size_t particles() const { return fluid + solid + wall + dummy; }
  bool completed = false;  // reached the duration
  std::string failure;     // non-empty if the simulation failed
  std::string stopped;     // non-empty if stopped early on request
};

class SimulationRun {
 public:
  SimulationRun(Scene& scene, RunOptions options);
  // Called after every step with its report; returning false stops the run.
  using StepObserver = std::function<bool(const StepReport&)>;
  RunSummary run(const StepObserver& observer = {});

  // Probe columns ("time" first) and every sampled row, also when no files are written.
  const std::vector<std::string>& probe_columns() const { return columns_; }
  const std::vector<std::vector<double>>& probe_rows() const { return rows_; }

 private:
  void sample(const StepReport& last);
  void write_summary(const RunSummary& s) const;
  void write_step(CsvWriter& csv, const StepReport& report) const;

  Scene& scene_;
  RunOptions options_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace mps
