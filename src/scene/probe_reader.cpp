#include "mps_sim/scene/probe_reader.hpp"

#include <string>

#include "mps_sim/effects/bleeding.hpp"
#include "mps_sim/effects/bubble_watch.hpp"
#include "mps_sim/effects/inflow_outflow.hpp"
#include "mps_sim/scene/material_keys.hpp"

namespace mps {

namespace {

const char* kAxes[] = {"x", "y", "z"};

int axis_of(const ParamReader& p, int dimension) {
  const std::string a = p.text("axis");
  for (int k = 0; k < dimension; ++k) {
    if (a == kAxes[k]) return k;
  }
  p.fail("axis",
         "expected " + std::string(dimension == 2 ? "x or y" : "x, y or z") + " (got '" + a + "')");
}

Index material_of(const ParamReader& p, const World& w, bool required) {
  if (!required && !p.has("material")) return -1;
  const std::string m = p.text("material");
  const Index k = w.material_index(m);
  if (k < 0) p.fail("material", "unknown material '" + m + "'");
  return k;
}

// The probe `type` reading `value` of the effect `effect` (its scene name), which must be listed.
template <typename E>
std::unique_ptr<Probe> effect_value(const ParamReader& p, const Pipeline& pipeline,
                                    const std::string& type, const std::string& effect,
                                    double (*value)(const E&)) {
  p.expect_keys({"type", "name"});
  if (find_effect<E>(pipeline) == nullptr)
    p.fail("type", type + " needs the " + effect + " effect");
  return std::make_unique<EffectValue<E>>(p.text("name", type), value);
}

}  // namespace

std::unique_ptr<Probe> make_probe(const ParamReader& p, const World& w, const Pipeline& pipeline) {
  const std::string type = p.text("type");
  const std::string name = p.text("name", type);
  const int d = w.dimension();
  if (type == "max_coordinate" || type == "min_coordinate") {
    p.expect_keys({"type", "name", "material", "axis"});
    return extreme_coordinate_probe(name, material_of(p, w, true), axis_of(p, d),
                                    type == "max_coordinate");
  }
  if (type == "centroid") {
    p.expect_keys({"type", "name", "material"});
    return centroid_probe(name, material_of(p, w, true), d);
  }
  if (type == "mean_velocity" || type == "aspect_ratio") {
    p.expect_keys({"type", "name", "material"});
    if (type == "aspect_ratio") return aspect_ratio_probe(name, material_of(p, w, true), d);
    return mean_velocity_probe(name, material_of(p, w, true), d);
  }
  if (type == "inflow_volume") {
    return effect_value<Inflow>(p, pipeline, type, "inflow",
                                [](const Inflow& e) { return e.volume(); });
  }
  if (type == "outflow_volume") {
    return effect_value<Outflow>(p, pipeline, type, "outflow",
                                 [](const Outflow& e) { return e.volume(); });
  }
  if (type == "bubble_air") {
    return effect_value<BubbleWatch>(p, pipeline, type, "bubble", [](const BubbleWatch& e) {
      return static_cast<double>(e.bubble_air());
    });
  }
  if (type == "pressure_at") {
    p.expect_keys({"type", "name", "point"});
    return pressure_at_probe(name, p.vector("point", d));
  }
  if (type == "kinetic_energy") {
    p.expect_keys({"type", "name", "material"});
    return kinetic_energy_probe(name, material_of(p, w, false));
  }
  if (type == "max_density_error") {
    p.expect_keys({"type", "name"});
    return max_density_error_probe(name);
  }
  if (type == "particle_count") {
    p.expect_keys({"type", "name", "material"});
    return particle_count_probe(name, material_of(p, w, true));
  }
  if (type == "max_displacement") {
    p.expect_keys({"type", "name", "material", "axis"});
    return max_displacement_probe(name, material_of(p, w, true),
                                  p.has("axis") ? axis_of(p, d) : -1);
  }
  if (type == "tool_wrench") {
    p.expect_keys({"type", "name", "tool"});
    const std::string tool = p.text("tool");
    const int k = w.tools.find(tool);
    if (k < 0) p.fail("tool", "unknown tool '" + tool + "'");
    return tool_wrench_probe(name, k, d);
  }
  if (type == "neck_area") {
    p.expect_keys({"type", "name", "material", "tools"});
    const auto index = tool_pair_named_by(p, w, "tools");
    return neck_area_probe(name, material_of(p, w, true), index[0], index[1]);
  }
  if (type == "leaked_volume") {
    return effect_value<Bleeding>(p, pipeline, type, "bleeding",
                                  [](const Bleeding& e) { return e.leaked_volume(); });
  }
  p.fail("type",
         "unknown probe type '" + type +
             "' (expected max_coordinate, min_coordinate, centroid, pressure_at, kinetic_energy, "
             "max_density_error, particle_count, max_displacement, tool_wrench, leaked_volume, "
             "mean_velocity, aspect_ratio, bubble_air, inflow_volume, outflow_volume or "
             "neck_area)");
}

}  // namespace mps
