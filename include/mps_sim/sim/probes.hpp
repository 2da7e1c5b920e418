#pragma once
// Probes: quantities written to the probe CSV every N steps. Each probe computes its columns from
// the world and the stepper; the scene reads which probes a scene has (scene/probe_reader.hpp).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/effects/pipeline.hpp"
#include "mps_sim/sim/stepper.hpp"

namespace mps {

class Probe {
 public:
  virtual ~Probe() = default;
  // Column names (one probe may write several columns, e.g. a centroid's x, y, z).
  virtual std::vector<std::string> columns() const = 0;
  virtual void sample(const World& world, const Stepper& stepper, const StepReport& last,
                      std::vector<double>& out) const = 0;
};

// The largest (largest = true) or smallest coordinate along axis of a material's particles.
std::unique_ptr<Probe> extreme_coordinate_probe(std::string name, Index material, int axis,
                                                bool largest);
// A material's centroid: one column per axis.
std::unique_ptr<Probe> centroid_probe(std::string name, Index material, int dimension);
// A material's mean velocity (a bubble's rise velocity): one column per axis.
std::unique_ptr<Probe> mean_velocity_probe(std::string name, Index material, int dimension);
// sqrt(largest / smallest eigenvalue) of the covariance of a material's positions (1 for a disc).
std::unique_ptr<Probe> aspect_ratio_probe(std::string name, Index material, int dimension);
// The pressure at a point: the mean over fluid and wall particles with the MPS weight (Eq. 17).
std::unique_ptr<Probe> pressure_at_probe(std::string name, const Vec3& point);
// Sum of 1/2 m u^2 over the fluid (of one material; -1: every fluid), m = rho l0^d.
std::unique_ptr<Probe> kinetic_energy_probe(std::string name, Index material);
// The last step's largest density error |n* - n0| / n0.
std::unique_ptr<Probe> max_density_error_probe(std::string name);
// The number of a material's particles.
std::unique_ptr<Probe> particle_count_probe(std::string name, Index material);
// The largest |x - x0| of a material's particles, or along axis (-1: the norm).
std::unique_ptr<Probe> max_displacement_probe(std::string name, Index material, int axis);
// A tool's force and torque in the tool frame (sim/tool_wrench.hpp).
std::unique_ptr<Probe> tool_wrench_probe(std::string name, int tool, int dimension);
// The least cross-section of a fluid between two tools, the thread's neck (see the .cpp).
std::unique_ptr<Probe> neck_area_probe(std::string name, Index material, int tool_a, int tool_b);

// One number that an effect keeps: the air still in the bubble (BubbleWatch), the blood leaked
// through breaches (Bleeding), the volume that entered or left (Inflow, Outflow). The effect is
// looked up in the stepper's pipeline at each sample (probes hold no pointer into it); the loader
// has checked that the scene lists it.
template <typename E>
class EffectValue : public Probe {
 public:
  EffectValue(std::string name, double (*value)(const E&))
      : name_(std::move(name)), value_(value) {}
  std::vector<std::string> columns() const override { return {name_}; }
  void sample(const World&, const Stepper& stepper, const StepReport&,
              std::vector<double>& out) const override {
    const E* e = find_effect<E>(stepper.pipeline());
    out.push_back(e != nullptr ? value_(*e) : std::nan(""));
  }

 private:
  std::string name_;
  double (*value_)(const E&);
};

}  // namespace mps
