#pragma once
// The key tables of the scene's settings blocks (time_step, pressure, collision, shifting,
// neighbors, stability, kernel) and their readers: each block is optional, and a key it does
// not give keeps the default of the settings struct.
#include <ostream>

#include "mps_sim/core/kernel_radii.hpp"
#include "mps_sim/scene/key_table.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/sim/stepper.hpp"

namespace mps {

const KeyTable<TimeStepSettings>& time_step_keys();
const KeyTable<PressureSettings>& pressure_keys();
const KeyTable<CollisionSettings>& collision_keys();
const KeyTable<ShiftingSettings>& shifting_keys();
const KeyTable<NeighborSettings>& neighbor_keys();
const KeyTable<StabilitySettings>& stability_keys();
const KeyTable<KernelRadii>& kernel_keys();

// The stepper's settings from the scene's top-level mapping `scene`.
StepperSettings read_stepper_settings(const ParamReader& scene);
KernelRadii read_kernel(const ParamReader& scene);

// The reference page's sections of these blocks.
void write_settings_reference(std::ostream& out);

}  // namespace mps
