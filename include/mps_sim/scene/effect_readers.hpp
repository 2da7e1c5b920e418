#pragma once
// The readers of the effects' scene keys: each checks its keys, builds the effect's settings and
// constructs it (the creators of EffectRegistry::builtin). Errors name the file, line and key.
#include <memory>

#include "mps_sim/core/world.hpp"
#include "mps_sim/effects/effect.hpp"
#include "mps_sim/scene/param_reader.hpp"

namespace mps {

std::unique_ptr<Effect> read_gravity(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_viscosity(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_surface_tension(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_viscoelasticity(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_elasticity(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_contact(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_thread_break(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_bleeding(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_no_penetration(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_bubble(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_inflow(const ParamReader& params, World& world);
std::unique_ptr<Effect> read_outflow(const ParamReader& params, World& world);

}  // namespace mps
