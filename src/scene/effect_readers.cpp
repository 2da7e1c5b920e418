#include "mps_sim/scene/effect_readers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mps_sim/effects/bleeding.hpp"
#include "mps_sim/effects/bubble_watch.hpp"
#include "mps_sim/effects/contact.hpp"
#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/effects/gravity.hpp"
#include "mps_sim/effects/inflow_outflow.hpp"
#include "mps_sim/effects/no_penetration.hpp"
#include "mps_sim/effects/surface_tension.hpp"
#include "mps_sim/effects/thread_break.hpp"
#include "mps_sim/effects/viscoelastic/viscoelastic_stress.hpp"
#include "mps_sim/effects/viscosity.hpp"
#include "mps_sim/scene/material_keys.hpp"

namespace mps {

namespace {

// The keys of an effect: its table, and `type`, which the registry reads.
template <class S>
void read_effect_keys(const KeyTable<S>& keys, const ParamReader& params, const World& world,
                      S& s) {
  keys.read(params, s, ReadContext{world.dimension()}, {"type"});
}

struct FlowRegion {
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();
};

const KeyTable<FlowRegion>& flow_region_keys() {
  static const KeyTable<FlowRegion> keys = [] {
    KeyTable<FlowRegion> k("region", "A box.");
    k.vector("min", &FlowRegion::min, "m", "lowest corner").required();
    k.vector("max", &FlowRegion::max, "m", "highest corner").required();
    return k;
  }();
  return keys;
}

FlowBox read_flow_box(const ParamReader& params, const World& world) {
  FlowRegion r;
  flow_region_keys().read(params.child("region"), r, ReadContext{world.dimension()});
  FlowBox b{r.min, r.max};
  for (int a = 0; a < world.dimension(); ++a) {
    if (!(b.max[a] > b.min[a])) params.fail("region", "max must exceed min on every axis");
  }
  return b;
}

}  // namespace

const KeyTable<Gravity::Settings>& gravity_keys() {
  using S = Gravity::Settings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("gravity", "Body force K of Eq. 15 on every fluid and elastic solid particle.");
    k.vector("g", &S::g, "m/s^2", "the acceleration").required();
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_gravity(const ParamReader& params, World& world) {
  Gravity::Settings s;
  read_effect_keys(gravity_keys(), params, world, s);
  return std::make_unique<Gravity>(s);
}

const KeyTable<Viscosity::Settings>& viscosity_keys() {
  using S = Viscosity::Settings;
  using NoSlip = Viscosity::NoSlip;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("viscosity",
                  "Newtonian viscosity nu lap(u) of Eq. 15 (explicit, Eq. 21); nu is each "
                  "material's `viscosity`.");
    k.choice("no_slip", &S::no_slip,
             {{"mirror", NoSlip::Mirror}, {"wall_velocity", NoSlip::WallVelocity}},
             "wall neighbours: mirrored velocity (no-slip on the wall surface) or the wall's own");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_viscosity(const ParamReader& params, World& world) {
  Viscosity::Settings s;
  read_effect_keys(viscosity_keys(), params, world, s);
  return std::make_unique<Viscosity>(s);
}

const KeyTable<SurfaceTension::Settings>& surface_tension_keys() {
  using S = SurfaceTension::Settings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("surface_tension",
                  "Surface tension gamma kappa delta n (Eq. 29-31) on a smoothed colour function; "
                  "use it with pressure.surface_detector: occupancy.");
    k.number("coefficient", &S::coefficient, "N/m", Range::positive(), "gamma").required();
    k.other("materials", "list of names", "every fluid", "", "the liquids");
    k.number("radius", &S::radius, "l0", Range::at_least(2.0).because("to smooth the colour"),
             "re_st of the smooth colour (at most the largest kernel radius)")
        .default_is("the largest kernel radius");
    k.number("wall_colour", &S::wall_colour, "", Range::closed(0.0, 1.0),
             "colour of wall and tool particles (1: a wall is not a surface)");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_surface_tension(const ParamReader& params, World& world) {
  SurfaceTension::Settings s;
  s.radius = world.radii.largest();
  read_effect_keys(surface_tension_keys(), params, world, s);
  if (s.radius > world.radii.largest() + 1e-12) {
    params.fail("radius", "must be <= the largest kernel radius (" +
                              std::to_string(world.radii.largest()) +
                              " l0), which the neighbour lists cover");
  }
  s.liquid = listed_fluids(params, world, "materials");
  return std::make_unique<SurfaceTension>(world, std::move(s));
}

const KeyTable<ViscoelasticStress::Settings>& viscoelasticity_keys() {
  using S = ViscoelasticStress::Settings;
  using Model = ViscoelasticStress::Model;
  using Traction = ViscoelasticStress::SurfaceTraction;
  using Operator = ViscoelasticStress::Operator;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("viscoelasticity",
                  "Polymer stress tau_v by a constitutive model (Eq. 32-38) on the listed fluids; "
                  "list `viscosity` too for the solvent part.");
    k.choice("model", &S::model,
             {{"ucm", Model::UpperConvectedMaxwell},
              {"giesekus", Model::Giesekus},
              {"larson", Model::Larson},
              {"ptt", Model::PhanThienTanner}},
             "upper-convected Maxwell, Giesekus (Eq. 35), Larson (Eq. 36), linear PTT")
        .required();
    k.number("relaxation_time", &S::relaxation_time, "s", Range::positive(), "lambda").required();
    k.number("polymer_viscosity", &S::polymer_viscosity, "Pa s", Range::positive(), "mu0")
        .required();
    k.number("alpha", &S::alpha, "", Range::closed(0.0, 1.0), "Giesekus mobility")
        .required()
        .when([](const S& s) { return s.model == Model::Giesekus; }, "model: giesekus");
    k.number("zeta", &S::zeta, "", Range::closed(0.0, 1.0), "Larson's zeta")
        .required()
        .when([](const S& s) { return s.model == Model::Larson; }, "model: larson");
    k.number("modulus", &S::modulus, "Pa", Range::positive(), "Larson's G")
        .required()
        .when([](const S& s) { return s.model == Model::Larson; }, "model: larson");
    k.number("epsilon", &S::epsilon, "", Range::at_least(0.0), "PTT's epsilon")
        .required()
        .when([](const S& s) { return s.model == Model::PhanThienTanner; }, "model: ptt");
    k.other("materials", "list of names", "every fluid", "",
            "the fluids that carry polymer stress");
    k.choice("formulation", &S::formulation,
             {{"stress", ViscoelasticStress::Formulation::Stress},
              {"log_conformation", ViscoelasticStress::Formulation::LogConformation}},
             "integrate tau, or psi = log(I + tau / G) (positive definite at any Weissenberg "
             "number)");
    k.choice("surface_traction", &S::surface_traction,
             {{"none", Traction::None},
              {"symmetric", Traction::Symmetric},
              {"pressure", Traction::Pressure}},
             "the free surface: difference form (none), symmetric form, or p = n.tau.n held on "
             "it");
    k.number("artificial_stress", &S::artificial_stress, "",
             Range::closed(0.0, 1.0).because("Monaghan's eps; 0.2-0.3 is usual"),
             "Monaghan's repulsion against the tensile instability (0: none)");
    k.flag("wall_surface_pressure", &S::wall_surface_pressure,
           "walls beside the polymer's free surface take its n.tau.n (false: 0)")
        .when([](const S& s) { return s.surface_traction == Traction::Pressure; },
              "surface_traction: pressure");
    k.choice("velocity_gradient", &S::velocity_gradient,
             {{"mps", Operator::Mps}, {"renormalised", Operator::Renormalised}},
             "L = grad u by the plain MPS gradient (Eq. 19), or renormalised (exact for a linear "
             "velocity on any neighbourhood)");
    k.choice("stress_divergence", &S::stress_divergence,
             {{"mps", Operator::Mps}, {"renormalised", Operator::Renormalised}},
             "div tau by the plain MPS gradient (Eq. 19), or renormalised (exact for a linear "
             "stress on a sheared lattice); the plain form on a free surface either way");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_viscoelasticity(const ParamReader& params, World& world) {
  ViscoelasticStress::Settings s;
  read_effect_keys(viscoelasticity_keys(), params, world, s);
  s.materials = listed_fluids(params, world, "materials");
  return std::make_unique<ViscoelasticStress>(world, std::move(s));
}

const KeyTable<Elasticity::Settings::Cut>& cut_keys() {
  using S = Elasticity::Settings::Cut;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("cuts", "A timed cut: the bonds passing within radius of point break at t.");
    k.number("t", &S::time, "s", Range::at_least(0.0), "when").required();
    k.vector("point", &S::point, "m", "where").required();
    k.number("radius", &S::radius, "m", Range::positive(), "how far").required();
    return k;
  }();
  return keys;
}

const KeyTable<Elasticity::Settings>& elasticity_keys() {
  using S = Elasticity::Settings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k(
        "elasticity",
        "Linear elastic solids (Eq. 40-42) with rupture, advanced in explicit sub-steps or one "
        "implicit step per fluid step.");
    k.choice("volumetric_strain", &S::strain_from_number_density,
             {{"deformation_gradient", false}, {"number_density", true}},
             "trace of strain from the deformation gradient, or from the number density (Eq. 42)");
    k.choice("gradient", &S::quadratic_gradient, {{"quadratic", true}, {"linear", false}},
             "the deformation gradient's fit over the reference neighbours");
    k.number("hourglass", &S::hourglass, "", Range::at_least(0.0), "hourglass-control coefficient");
    k.number("damping", &S::damping, "m^2/s", Range::at_least(0.0), "bond viscosity");
    k.number("courant", &S::courant, "",
             Range::positive_at_most(1.0).because("explicit elastic waves"),
             "sub-step in units of l0 / c_p");
    k.names("anchors", &S::anchors, "fixed_wall materials the solids are clamped to");
    k.number("rupture_strain", &S::rupture_strain, "",
             Range::positive().because("a bond's stretch at which it breaks"),
             "bond stretch at which a bond breaks (0: never)");
    k.other("cuts", "list of mappings", "none", "", "timed cuts (keys below)");
    k.choice("integrator", &S::integrator,
             {{"explicit", S::Integrator::Explicit}, {"implicit", S::Integrator::Implicit}},
             "symplectic-Euler sub-steps, or one backward-Euler step per fluid step (L-BFGS on "
             "the incremental potential)");
    const auto implicit = [](const S& s) { return s.integrator == S::Integrator::Implicit; };
    k.number("tolerance", &S::tolerance, "",
             Range::positive_at_most(0.1).because("a relative residual"),
             "converged when every residual force is below this times the largest force on a "
             "particle")
        .when(implicit, "integrator: implicit");
    k.integer("max_iterations", &S::max_iterations, Range::closed(1, 10000),
              "L-BFGS iterations per step before the step is rolled back with half the step")
        .when(implicit, "integrator: implicit");
    k.integer("history", &S::history, Range::closed(1, 64), "L-BFGS correction pairs kept")
        .when(implicit, "integrator: implicit");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_elasticity(const ParamReader& params, World& world) {
  Elasticity::Settings s;
  read_effect_keys(elasticity_keys(), params, world, s);
  for (const auto& a : s.anchors) {
    const Index m = world.material_index(a);
    if (m < 0) params.fail("anchors", "unknown material '" + a + "'");
    if (world.materials[m].behaviour != Behaviour::FixedWall) {
      params.fail("anchors", "anchor material '" + a + "' must be a fixed_wall");
    }
  }
  for (const ParamReader& c : params.sequence("cuts")) {
    Elasticity::Settings::Cut cut{};
    cut_keys().read(c, cut, ReadContext{world.dimension()});
    s.cuts.push_back(cut);
  }
  std::stable_sort(s.cuts.begin(), s.cuts.end(),
                   [](const Elasticity::Settings::Cut& a, const Elasticity::Settings::Cut& b) {
                     return a.time < b.time;
                   });
  if (s.integrator == Elasticity::Settings::Integrator::Implicit && s.strain_from_number_density) {
    params.fail("integrator",
                "implicit needs volumetric_strain: deformation_gradient (the number-density trace "
                "is not the gradient of an energy)");
  }
  bool any = false;
  for (const auto& m : world.materials) any = any || m.behaviour == Behaviour::ElasticSolid;
  if (!any) params.fail("type", "elasticity needs a material with behaviour elastic_solid");
  return std::make_unique<Elasticity>(world, std::move(s));
}

const KeyTable<Contact::Settings>& contact_keys() {
  using S = Contact::Settings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k(
        "contact",
        "Penalty springs between tools and the bodies they push (Eq. 43); the reaction is "
        "part of each tool's wrench.");
    k.number("stiffness", &S::stiffness, "N/m (2D: Pa)", Range::positive(), "k")
        .default_is("E l0^(d-2) of the stiffest elastic solid (required without one)");
    k.number("distance", &S::distance, "l0", Range::positive(), "contact distance d_c");
    k.other("bodies", "list of names", "every elastic solid", "",
            "the fluid or elastic-solid materials the tools push");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_contact(const ParamReader& params, World& world) {
  Contact::Settings s;
  read_effect_keys(contact_keys(), params, world, s);
  const int d = world.dimension();
  std::vector<char> pushes(world.materials.size(), 0);
  double stiffest = 0.0;
  for (std::size_t m = 0; m < world.materials.size(); ++m) {
    const Material& mat = world.materials[m];
    if (mat.behaviour != Behaviour::ElasticSolid) continue;
    pushes[m] = 1;
    stiffest = std::max(stiffest, mat.youngs_modulus);
  }
  if (params.has("bodies")) {
    std::fill(pushes.begin(), pushes.end(), 0);
    for (const auto& name : params.names("bodies")) {
      const Index m = world.material_index(name);
      if (m < 0) params.fail("bodies", "unknown material '" + name + "'");
      const Behaviour b = world.materials[m].behaviour;
      if (b != Behaviour::ElasticSolid && b != Behaviour::Fluid) {
        params.fail("bodies", "material '" + name + "' is not a fluid or an elastic solid");
      }
      pushes[m] = 1;
    }
  }
  if (std::none_of(pushes.begin(), pushes.end(), [](char c) { return c != 0; })) {
    params.fail("bodies", "no material for the tools to push (no elastic solid, no bodies list)");
  }
  if (!params.has("stiffness")) {
    if (stiffest <= 0.0) params.fail("stiffness", "missing required key");
    s.stiffness = stiffest * std::pow(world.spacing, d - 2);
  }
  s.bodies = std::move(pushes);
  return std::make_unique<Contact>(world, s);
}

const KeyTable<ThreadBreak::Settings>& thread_break_keys() {
  using S = ThreadBreak::Settings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("thread_break",
                  "Detects the break of a fluid thread held between two tools (event "
                  "`thread_broke`, value: the stretch at break).");
    k.other("material", "name", "required", "", "the fluid");
    k.other("tools", "list of 2 names", "required", "", "the two tools that hold the thread");
    k.number("reach", &S::reach, "l0", Range::positive(),
             "a part touches a tool within this of a tool particle");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_thread_break(const ParamReader& params, World& world) {
  ThreadBreak::Settings s;
  read_effect_keys(thread_break_keys(), params, world, s);
  s.material = fluid_named_by(params, world, "material");
  s.tools = tool_pair_named_by(params, world, "tools");
  return std::make_unique<ThreadBreak>(world, s);
}

namespace {

// The vessel lining's materials, shared by bleeding and no_penetration: the blood, the wall and
// the fixed walls that close the lumen.
template <class Settings>
void declare_lining_keys(KeyTable<Settings>& k) {
  k.other("material", "name", "required", "", "the blood (a fluid)");
  k.other("wall", "name", "required", "", "the vessel wall (an elastic_solid)");
  k.other("closed_by", "list of names", "none", "",
          "fixed_wall materials that close the lumen (a tube's end clamps)");
}

template <class Settings>
void read_lining_materials(const ParamReader& params, World& world, Settings& s) {
  s.blood = fluid_named_by(params, world, "material");
  s.wall =
      material_of_behaviour(params, world, "wall", params.text("wall"), Behaviour::ElasticSolid);
  for (const auto& m : params.names("closed_by")) {
    s.closed_by.push_back(
        material_of_behaviour(params, world, "closed_by", m, Behaviour::FixedWall));
  }
}

}  // namespace

const KeyTable<Bleeding::Settings>& bleeding_keys() {
  using S = Bleeding::Settings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("bleeding",
                  "Detects blood leaving the vessel through a breach (events bleeding_start, "
                  "bleeding_ongoing, bleeding_stop; probe leaked_volume).");
    declare_lining_keys(k);
    k.number("threshold", &S::threshold, "", Range::open(0.0, 1.0),
             "winding number below which blood is outside");
    k.number("report_interval", &S::report_interval, "s", Range::positive(),
             "bleeding_ongoing every this long");
    k.number("stop_after", &S::stop_after, "s", Range::positive(),
             "bleeding_stop after this long without a leak");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_bleeding(const ParamReader& params, World& world) {
  Bleeding::Settings s;
  read_effect_keys(bleeding_keys(), params, world, s);
  read_lining_materials(params, world, s);
  return std::make_unique<Bleeding>(world, s);
}

const KeyTable<NoPenetration::Settings>& no_penetration_keys() {
  using S = NoPenetration::Settings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("no_penetration",
                  "Holds a fluid inside a wall, the intact lining of a vessel or a fixed wall's "
                  "surface: fluid found beyond it is put back gap inside and loses its outward "
                  "velocity (a position correction).");
    k.other("material", "name", "required", "", "the fluid held in (the blood)");
    k.other("wall", "name", "required", "",
            "the vessel wall (an elastic_solid) or a fixed_wall whose surface holds the fluid");
    k.other("closed_by", "list of names", "none", "",
            "with an elastic wall: fixed_wall materials that close the lumen (a tube's end "
            "clamps)");
    k.number("gap", &S::gap, "l0", Range::half_open(0.0, 1.0),
             "how far inside the lining the blood is put back");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_no_penetration(const ParamReader& params, World& world) {
  NoPenetration::Settings s;
  read_effect_keys(no_penetration_keys(), params, world, s);
  const Index wall = world.material_index(params.text("wall"));
  if (wall >= 0 && world.materials[wall].behaviour == Behaviour::FixedWall) {
    s.blood = fluid_named_by(params, world, "material");
    s.wall = wall;
    if (!params.names("closed_by").empty()) {
      params.fail("closed_by", "closes an elastic wall's lumen; the wall '" + params.text("wall") +
                                   "' is a fixed_wall");
    }
  } else {
    read_lining_materials(params, world, s);
  }
  return std::make_unique<NoPenetration>(world, s);
}

const KeyTable<BubbleWatch::Settings>& bubble_keys() {
  using S = BubbleWatch::Settings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("bubble",
                  "Watches an air bubble in water: events screen_formed, bubble_burst, "
                  "air_released, bubble_gone; probe bubble_air. The burst air leaves.");
    k.other("air", "name", "required", "", "the bubble's fluid");
    k.other("liquid", "name", "required", "", "the water");
    k.number("gone_share", &S::gone_share, "", Range::half_open(0.0, 1.0),
             "the bubble is gone once at most this share of its air is left");
    k.vector("up", &S::up, "", "the vertical (not zero)").default_is("+y in 2D, +z in 3D");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_bubble(const ParamReader& params, World& world) {
  BubbleWatch::Settings s;
  const int d = world.dimension();
  s.up = d == 2 ? Vec3(0.0, 1.0, 0.0) : Vec3(0.0, 0.0, 1.0);
  read_effect_keys(bubble_keys(), params, world, s);
  s.air = fluid_named_by(params, world, "air");
  s.liquid = fluid_named_by(params, world, "liquid");
  if (s.air == s.liquid) params.fail("liquid", "must differ from air");
  if (!(s.up.norm() > 0.0)) params.fail("up", "must not be zero");
  return std::make_unique<BubbleWatch>(world, s);
}

const KeyTable<Inflow::Settings>& inflow_keys() {
  using S = Inflow::Settings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("inflow",
                  "An inlet: the fluid in region is driven at u(t) = speed (1 + amplitude "
                  "sin(2 pi t / period)) and new layers enter upstream (probe inflow_volume).");
    k.other("material", "name", "required", "", "the fluid");
    k.other("region", "mapping {min, max}", "required", "m", "the inlet box");
    k.other("direction", "+x, -x, +y, -y, +z or -z", "required", "", "the flow's direction");
    k.number("speed", &S::speed, "m/s", Range::positive(), "mean speed").required();
    k.number("amplitude", &S::amplitude, "", Range::half_open(0.0, 1.0),
             "pulsation, share of the speed (0: steady)");
    k.number("period", &S::period, "s", Range::positive(), "of the pulsation");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_inflow(const ParamReader& params, World& world) {
  Inflow::Settings s;
  read_effect_keys(inflow_keys(), params, world, s);
  s.material = fluid_named_by(params, world, "material");
  s.region = read_flow_box(params, world);
  const std::string dir = params.text("direction");
  const std::string axes = "xyz";
  if (dir.size() != 2 || (dir[0] != '+' && dir[0] != '-') ||
      axes.find(dir[1]) >= static_cast<std::size_t>(world.dimension())) {
    params.fail("direction", "expected +x, -x, +y, -y" +
                                 std::string(world.dimension() == 3 ? ", +z or -z" : "") +
                                 " (got '" + dir + "')");
  }
  s.axis = static_cast<int>(axes.find(dir[1]));
  s.sign = dir[0] == '+' ? 1.0 : -1.0;
  try {
    return std::make_unique<Inflow>(world, s);
  } catch (const std::invalid_argument& e) {
    params.fail("region", e.what());
  }
}

const KeyTable<Outflow::Settings>& outflow_keys() {
  using S = Outflow::Settings;
  static const KeyTable<S> keys = [] {
    KeyTable<S> k("outflow",
                  "An outlet: fluid particles in region leave the simulation (probe "
                  "outflow_volume).");
    k.other("material", "name", "required", "", "the fluid");
    k.other("region", "mapping {min, max}", "required", "m", "the outlet box");
    return k;
  }();
  return keys;
}

std::unique_ptr<Effect> read_outflow(const ParamReader& params, World& world) {
  Outflow::Settings s;
  read_effect_keys(outflow_keys(), params, world, s);
  s.material = fluid_named_by(params, world, "material");
  s.region = read_flow_box(params, world);
  return std::make_unique<Outflow>(world, s);
}

}  // namespace mps
