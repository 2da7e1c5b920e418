#pragma once
// The effects' scene keys, one table each (scene/key_table.hpp), and their readers: a reader
// checks the keys, builds the effect's settings and constructs it (the creators of
// EffectRegistry::builtin). Errors name the file, line and key.
#include <memory>

#include "mps_sim/core/world.hpp"
#include "mps_sim/effects/bleeding.hpp"
#include "mps_sim/effects/bubble_watch.hpp"
#include "mps_sim/effects/contact.hpp"
#include "mps_sim/effects/effect.hpp"
#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/effects/gravity.hpp"
#include "mps_sim/effects/inflow_outflow.hpp"
#include "mps_sim/effects/surface_tension.hpp"
#include "mps_sim/effects/thread_break.hpp"
#include "mps_sim/effects/viscoelastic/viscoelastic_stress.hpp"
#include "mps_sim/effects/viscosity.hpp"
#include "mps_sim/scene/key_table.hpp"
#include "mps_sim/scene/param_reader.hpp"

namespace mps {

const KeyTable<Gravity::Settings>& gravity_keys();
std::unique_ptr<Effect> read_gravity(const ParamReader& params, World& world);
const KeyTable<Viscosity::Settings>& viscosity_keys();
std::unique_ptr<Effect> read_viscosity(const ParamReader& params, World& world);
const KeyTable<SurfaceTension::Settings>& surface_tension_keys();
std::unique_ptr<Effect> read_surface_tension(const ParamReader& params, World& world);
const KeyTable<ViscoelasticStress::Settings>& viscoelasticity_keys();
std::unique_ptr<Effect> read_viscoelasticity(const ParamReader& params, World& world);
const KeyTable<Elasticity::Settings>& elasticity_keys();
std::unique_ptr<Effect> read_elasticity(const ParamReader& params, World& world);
const KeyTable<Contact::Settings>& contact_keys();
std::unique_ptr<Effect> read_contact(const ParamReader& params, World& world);
const KeyTable<ThreadBreak::Settings>& thread_break_keys();
std::unique_ptr<Effect> read_thread_break(const ParamReader& params, World& world);
const KeyTable<Bleeding::Settings>& bleeding_keys();
std::unique_ptr<Effect> read_bleeding(const ParamReader& params, World& world);
const KeyTable<BubbleWatch::Settings>& bubble_keys();
std::unique_ptr<Effect> read_bubble(const ParamReader& params, World& world);
const KeyTable<Inflow::Settings>& inflow_keys();
std::unique_ptr<Effect> read_inflow(const ParamReader& params, World& world);
const KeyTable<Outflow::Settings>& outflow_keys();
std::unique_ptr<Effect> read_outflow(const ParamReader& params, World& world);
// The keys of each elasticity cut (a list item of `cuts`).
const KeyTable<Elasticity::Settings::Cut>& cut_keys();

}  // namespace mps
