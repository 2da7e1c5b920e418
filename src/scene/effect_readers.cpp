#include "mps_sim/scene/effect_readers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "mps_sim/effects/bleeding.hpp"
#include "mps_sim/effects/no_penetration.hpp"
#include "mps_sim/effects/bubble_watch.hpp"
#include "mps_sim/effects/contact.hpp"
#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/effects/gravity.hpp"
#include "mps_sim/effects/inflow_outflow.hpp"
#include "mps_sim/effects/surface_tension.hpp"
#include "mps_sim/effects/thread_break.hpp"
#include "mps_sim/effects/viscoelastic/viscoelastic_stress.hpp"
#include "mps_sim/effects/viscosity.hpp"
#include "mps_sim/scene/material_keys.hpp"

namespace mps {

namespace {

FlowBox read_flow_box(const ParamReader& params, const World& world) {
  const ParamReader r = params.child("region");
  r.expect_keys({"min", "max"});
  FlowBox b{r.vector("min", world.dimension()), r.vector("max", world.dimension())};
  for (int a = 0; a < world.dimension(); ++a) {
    if (!(b.max[a] > b.min[a])) params.fail("region", "max must exceed min on every axis");
  }
  return b;
}

}  // namespace

std::unique_ptr<Effect> read_gravity(const ParamReader& params, World& world) {
  params.expect_keys({"type", "g"});
  Gravity::Settings s;
  s.g = params.vector("g", world.dimension());
  return std::make_unique<Gravity>(s);
}

std::unique_ptr<Effect> read_viscosity(const ParamReader& params, World& world) {
  params.expect_keys({"type", "no_slip"});
  (void)world;
  const std::string no_slip = params.text("no_slip", "mirror");
  if (no_slip != "mirror" && no_slip != "wall_velocity") {
    params.fail("no_slip", "expected mirror or wall_velocity (got '" + no_slip + "')");
  }
  Viscosity::Settings s;
  s.no_slip = no_slip == "mirror" ? Viscosity::NoSlip::Mirror : Viscosity::NoSlip::WallVelocity;
  return std::make_unique<Viscosity>(s);
}

std::unique_ptr<Effect> read_surface_tension(const ParamReader& params, World& world) {
  params.expect_keys({"type", "coefficient", "materials", "radius", "wall_colour"});
  SurfaceTension::Settings s;
  s.coefficient = params.positive("coefficient");
  s.radius = params.positive("radius", world.radii.largest());
  if (s.radius > world.radii.largest() + 1e-12) {
    params.fail("radius", "must be <= the largest kernel radius (" +
                              std::to_string(world.radii.largest()) +
                              " l0), which the neighbour lists cover");
  }
  if (s.radius < 2.0) params.fail("radius", "must be >= 2 (l0) to smooth the colour");
  s.wall_colour = params.number("wall_colour", 1.0);
  if (s.wall_colour < 0.0 || s.wall_colour > 1.0) params.fail("wall_colour", "must be in [0, 1]");
  s.liquid = listed_fluids(params, world, "materials");
  return std::make_unique<SurfaceTension>(world, std::move(s));
}

std::unique_ptr<Effect> read_viscoelasticity(const ParamReader& params, World& world) {
  using V = ViscoelasticStress;
  params.expect_keys({"type", "model", "relaxation_time", "polymer_viscosity", "alpha", "zeta",
                      "modulus", "epsilon", "materials", "formulation", "surface_traction",
                      "artificial_stress", "wall_surface_pressure", "velocity_gradient"});
  V::Settings s;
  const std::string model = params.text("model");
  s.relaxation_time = params.positive("relaxation_time");
  s.polymer_viscosity = params.positive("polymer_viscosity");
  if (model == "ucm") {
    s.model = V::Model::UpperConvectedMaxwell;
  } else if (model == "giesekus") {
    s.model = V::Model::Giesekus;
    s.alpha = params.number("alpha");
    if (!(s.alpha >= 0.0 && s.alpha <= 1.0)) params.fail("alpha", "must lie in [0, 1]");
  } else if (model == "larson") {
    s.model = V::Model::Larson;
    s.zeta = params.number("zeta");
    if (!(s.zeta >= 0.0 && s.zeta <= 1.0)) params.fail("zeta", "must lie in [0, 1]");
    s.modulus = params.positive("modulus");
  } else if (model == "ptt") {
    s.model = V::Model::PhanThienTanner;
    s.epsilon = params.number("epsilon");
    if (!(s.epsilon >= 0.0)) params.fail("epsilon", "must be >= 0");
  } else {
    params.fail("model", "unknown model '" + model + "' (expected ucm, giesekus, larson or ptt)");
  }
  const std::string formulation = params.text("formulation", "stress");
  if (formulation != "stress" && formulation != "log_conformation") {
    params.fail("formulation", "expected stress or log_conformation (got '" + formulation + "')");
  }
  s.formulation =
      formulation == "stress" ? V::Formulation::Stress : V::Formulation::LogConformation;
  s.artificial_stress = params.number("artificial_stress", 0.0);
  if (!(s.artificial_stress >= 0.0 && s.artificial_stress <= 1.0)) {
    params.fail("artificial_stress", "must lie in [0, 1] (Monaghan's eps; 0.2-0.3 is usual)");
  }
  const std::string traction = params.text("surface_traction", "false");
  if (traction != "false" && traction != "true" && traction != "pressure") {
    params.fail("surface_traction", "expected false, true or pressure (got '" + traction + "')");
  }
  s.surface_traction = traction == "true"       ? V::SurfaceTraction::Symmetric
                       : traction == "pressure" ? V::SurfaceTraction::Pressure
                                                : V::SurfaceTraction::None;
  s.wall_surface_pressure = params.flag("wall_surface_pressure", true);
  if (params.has("wall_surface_pressure") && traction != "pressure") {
    params.fail("wall_surface_pressure", "is for surface_traction: pressure");
  }
  const std::string gradient = params.text("velocity_gradient", "mps");
  if (gradient != "mps" && gradient != "renormalised") {
    params.fail("velocity_gradient", "expected mps or renormalised (got '" + gradient + "')");
  }
  s.velocity_gradient =
      gradient == "renormalised" ? V::VelocityGradient::Renormalised : V::VelocityGradient::Mps;
  s.materials = listed_fluids(params, world, "materials");
  return std::make_unique<ViscoelasticStress>(world, std::move(s));
}

std::unique_ptr<Effect> read_elasticity(const ParamReader& params, World& world) {
  params.expect_keys({"type", "volumetric_strain", "gradient", "hourglass", "damping", "courant",
                      "anchors", "rupture_strain", "cuts"});
  Elasticity::Settings s;
  const std::string trace = params.text("volumetric_strain", "deformation_gradient");
  if (trace != "deformation_gradient" && trace != "number_density") {
    params.fail("volumetric_strain",
                "expected deformation_gradient or number_density (got '" + trace + "')");
  }
  s.strain_from_number_density = trace == "number_density";
  const std::string gradient = params.text("gradient", "quadratic");
  if (gradient != "quadratic" && gradient != "linear") {
    params.fail("gradient", "expected quadratic or linear (got '" + gradient + "')");
  }
  s.quadratic_gradient = gradient == "quadratic";
  s.hourglass = params.number("hourglass", s.hourglass);
  if (s.hourglass < 0.0) params.fail("hourglass", "must be >= 0");
  s.damping = params.number("damping", s.damping);
  if (s.damping < 0.0) params.fail("damping", "must be >= 0 (m^2/s)");
  s.courant = params.positive("courant", s.courant);
  if (s.courant > 1.0) params.fail("courant", "must be <= 1 (explicit elastic waves)");
  s.anchors = params.names("anchors");
  for (const auto& a : s.anchors) {
    const Index m = world.material_index(a);
    if (m < 0) params.fail("anchors", "unknown material '" + a + "'");
    if (world.materials[m].behaviour != Behaviour::FixedWall) {
      params.fail("anchors", "anchor material '" + a + "' must be a fixed_wall");
    }
  }
  s.rupture_strain = params.number("rupture_strain", 0.0);
  if (params.has("rupture_strain") && !(s.rupture_strain > 0.0)) {
    params.fail("rupture_strain", "must be > 0 (a bond's stretch at which it breaks)");
  }
  for (const ParamReader& c : params.sequence("cuts")) {
    c.expect_keys({"t", "point", "radius"});
    const double t = c.number("t");
    if (!(t >= 0.0)) c.fail("t", "must be >= 0 (s)");
    s.cuts.push_back({t, c.vector("point", world.dimension()), c.positive("radius")});
  }
  std::stable_sort(s.cuts.begin(), s.cuts.end(),
                   [](const Elasticity::Settings::Cut& a, const Elasticity::Settings::Cut& b) {
                     return a.time < b.time;
                   });
  bool any = false;
  for (const auto& m : world.materials) any = any || m.behaviour == Behaviour::ElasticSolid;
  if (!any) params.fail("type", "elasticity needs a material with behaviour elastic_solid");
  return std::make_unique<Elasticity>(world, std::move(s));
}

std::unique_ptr<Effect> read_contact(const ParamReader& params, World& world) {
  params.expect_keys({"type", "stiffness", "distance", "bodies"});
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
  Contact::Settings s;
  if (params.has("stiffness") || stiffest <= 0.0) {
    s.stiffness = params.positive("stiffness");
  } else {
    s.stiffness = stiffest * std::pow(world.spacing, d - 2);
  }
  s.distance = params.positive("distance", 1.0);
  s.bodies = std::move(pushes);
  return std::make_unique<Contact>(world, s);
}

std::unique_ptr<Effect> read_thread_break(const ParamReader& params, World& world) {
  params.expect_keys({"type", "material", "tools", "reach"});
  ThreadBreak::Settings s;
  s.material = fluid_named_by(params, world, "material");
  s.tools = tool_pair_named_by(params, world, "tools");
  s.reach = params.positive("reach", 3.0);
  return std::make_unique<ThreadBreak>(world, s);
}

std::unique_ptr<Effect> read_bleeding(const ParamReader& params, World& world) {
  params.expect_keys(
      {"type", "material", "wall", "closed_by", "threshold", "report_interval", "stop_after"});
  Bleeding::Settings s;
  s.blood = fluid_named_by(params, world, "material");
  s.wall =
      material_of_behaviour(params, world, "wall", params.text("wall"), Behaviour::ElasticSolid);
  for (const auto& m : params.names("closed_by")) {
    s.closed_by.push_back(
        material_of_behaviour(params, world, "closed_by", m, Behaviour::FixedWall));
  }
  s.threshold = params.number("threshold", s.threshold);
  if (!(s.threshold > 0.0 && s.threshold < 1.0)) params.fail("threshold", "must be in (0, 1)");
  s.report_interval = params.positive("report_interval", s.report_interval);
  s.stop_after = params.positive("stop_after", s.stop_after);
  return std::make_unique<Bleeding>(world, s);
}

std::unique_ptr<Effect> read_no_penetration(const ParamReader& params, World& world) {
  params.expect_keys({"type", "material", "wall", "closed_by", "gap"});
  NoPenetration::Settings s;
  s.blood = fluid_named_by(params, world, "material");
  s.wall =
      material_of_behaviour(params, world, "wall", params.text("wall"), Behaviour::ElasticSolid);
  for (const auto& m : params.names("closed_by")) {
    s.closed_by.push_back(
        material_of_behaviour(params, world, "closed_by", m, Behaviour::FixedWall));
  }
  s.gap = params.number("gap", s.gap);
  if (!(s.gap >= 0.0 && s.gap < 1.0)) params.fail("gap", "must be in [0, 1) (units of l0)");
  return std::make_unique<NoPenetration>(world, s);
}

std::unique_ptr<Effect> read_bubble(const ParamReader& params, World& world) {
  params.expect_keys({"type", "air", "liquid", "gone_share", "up"});
  const Index air = fluid_named_by(params, world, "air");
  const Index liquid = fluid_named_by(params, world, "liquid");
  if (air == liquid) params.fail("liquid", "must differ from air");
  const double gone_share = params.number("gone_share", 0.1);
  const int d = world.dimension();
  Vec3 up = params.vector("up", d, d == 2 ? Vec3(0.0, 1.0, 0.0) : Vec3(0.0, 0.0, 1.0));
  if (!(up.norm() > 0.0)) params.fail("up", "must not be zero");
  if (gone_share < 0.0 || gone_share >= 1.0) params.fail("gone_share", "must be in [0, 1)");
  BubbleWatch::Settings s{air, liquid, gone_share, up};
  return std::make_unique<BubbleWatch>(world, s);
}

std::unique_ptr<Effect> read_inflow(const ParamReader& params, World& world) {
  params.expect_keys({"type", "material", "region", "direction", "speed", "amplitude", "period"});
  Inflow::Settings s;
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
  s.speed = params.positive("speed");
  s.amplitude = params.number("amplitude", 0.0);
  if (s.amplitude < 0.0 || s.amplitude >= 1.0) params.fail("amplitude", "must be in [0, 1)");
  s.period = params.positive("period", 1.0);
  try {
    return std::make_unique<Inflow>(world, s);
  } catch (const std::invalid_argument& e) {
    params.fail("region", e.what());
  }
}

std::unique_ptr<Effect> read_outflow(const ParamReader& params, World& world) {
  params.expect_keys({"type", "material", "region"});
  Outflow::Settings s;
  s.material = fluid_named_by(params, world, "material");
  s.region = read_flow_box(params, world);
  return std::make_unique<Outflow>(world, s);
}

}  // namespace mps
