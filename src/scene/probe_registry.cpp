#include "mps_sim/scene/probe_registry.hpp"

#include <string>
#include <utility>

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

// A probe's table: its help and `name`; the caller adds the probe's own keys.
KeyTable<ProbeKeys> probe_keys(const char* type, const char* help) {
  KeyTable<ProbeKeys> k(type, help);
  k.text("name", &ProbeKeys::name, "the column name (several columns: name_x, ...)")
      .default_is("the type");
  return k;
}

KeyTable<ProbeKeys> with_material(KeyTable<ProbeKeys> k, const char* help = "the material") {
  k.other("material", "name", "required", "", help);
  return k;
}

KeyTable<ProbeKeys> with_axis(KeyTable<ProbeKeys> k, const char* default_text) {
  k.other("axis", "x, y or z", default_text, "", "the axis");
  return k;
}

// The probe reading `value` of the effect E (scene name `effect`), which the scene must list.
template <typename E>
ProbeRegistry::Creator effect_value(std::string type, std::string effect,
                                    double (*value)(const E&)) {
  return [type, effect, value](const ParamReader& p, const ProbeKeys& k, const World&,
                               const Pipeline& pipeline) -> std::unique_ptr<Probe> {
    if (find_effect<E>(pipeline) == nullptr) {
      p.fail("type", type + " needs the " + effect + " effect");
    }
    return std::make_unique<EffectValue<E>>(k.name, value);
  };
}

}  // namespace

void ProbeRegistry::add(std::string type, KeyTable<ProbeKeys> keys, Creator creator) {
  entries_.push_back({std::move(type), std::move(keys), std::move(creator)});
}

std::unique_ptr<Probe> ProbeRegistry::create(const ParamReader& p, const World& world,
                                             const Pipeline& pipeline) const {
  const std::string type = p.text("type");
  for (const auto& e : entries_) {
    if (e.type != type) continue;
    ProbeKeys keys;
    keys.name = type;
    e.keys.read(p, keys, ReadContext{world.dimension()}, {"type"});
    return e.creator(p, keys, world, pipeline);
  }
  std::string known;
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    known += (k == 0 ? "" : k + 1 == entries_.size() ? " or " : ", ") + entries_[k].type;
  }
  p.fail("type", "unknown probe type '" + type + "' (expected " + known + ")");
}

ProbeRegistry ProbeRegistry::builtin() {
  ProbeRegistry r;
  for (const bool largest : {true, false}) {
    const char* type = largest ? "max_coordinate" : "min_coordinate";
    r.add(type,
          with_axis(
              with_material(probe_keys(type, largest ? "The largest coordinate of a material."
                                                     : "The smallest coordinate of a material.")),
              "required"),
          [largest](const ParamReader& p, const ProbeKeys& k, const World& w, const Pipeline&) {
            return extreme_coordinate_probe(k.name, material_of(p, w, true),
                                            axis_of(p, w.dimension()), largest);
          });
  }
  r.add("centroid",
        with_material(probe_keys("centroid", "A material's centroid (columns name_x, name_y...).")),
        [](const ParamReader& p, const ProbeKeys& k, const World& w, const Pipeline&) {
          return centroid_probe(k.name, material_of(p, w, true), w.dimension());
        });
  r.add(
      "pressure_at",
      [] {
        auto k = probe_keys("pressure_at",
                            "The pressure at a point: the mean over fluid and wall particles "
                            "weighted with the MPS weight.");
        k.vector("point", &ProbeKeys::point, "m", "where").required();
        return k;
      }(),
      [](const ParamReader&, const ProbeKeys& k, const World&, const Pipeline&) {
        return pressure_at_probe(k.name, k.point);
      });
  r.add(
      "kinetic_energy",
      [] {
        auto k = probe_keys("kinetic_energy", "Sum of 1/2 m u^2 over the fluid (J, 2D: J/m).");
        k.other("material", "name", "every fluid", "", "one material only");
        return k;
      }(),
      [](const ParamReader& p, const ProbeKeys& k, const World& w, const Pipeline&) {
        return kinetic_energy_probe(k.name, material_of(p, w, false));
      });
  r.add("max_density_error",
        probe_keys("max_density_error", "The last step's largest |n* - n0| / n0 over the fluid."),
        [](const ParamReader&, const ProbeKeys& k, const World&, const Pipeline&) {
          return max_density_error_probe(k.name);
        });
  r.add("particle_count",
        with_material(probe_keys("particle_count", "The number of a material's particles.")),
        [](const ParamReader& p, const ProbeKeys& k, const World& w, const Pipeline&) {
          return particle_count_probe(k.name, material_of(p, w, true));
        });
  r.add("max_displacement",
        with_axis(with_material(probe_keys("max_displacement",
                                           "The largest |x - x0| of a material's particles from "
                                           "where the scene put them, or along an axis.")),
                  "the norm"),
        [](const ParamReader& p, const ProbeKeys& k, const World& w, const Pipeline&) {
          return max_displacement_probe(k.name, material_of(p, w, true),
                                        p.has("axis") ? axis_of(p, w.dimension()) : -1);
        });
  r.add(
      "tool_wrench",
      [] {
        auto k = probe_keys("tool_wrench",
                            "A tool's force and torque in the tool frame (name_fx ... name_tz).");
        k.other("tool", "name", "required", "", "the tool");
        return k;
      }(),
      [](const ParamReader& p, const ProbeKeys& k, const World& w, const Pipeline&) {
        const std::string tool = p.text("tool");
        const int index = w.tools.find(tool);
        if (index < 0) p.fail("tool", "unknown tool '" + tool + "'");
        return tool_wrench_probe(k.name, index, w.dimension());
      });
  r.add("leaked_volume",
        probe_keys("leaked_volume", "Blood leaked through breaches (needs the bleeding effect)."),
        effect_value<Bleeding>("leaked_volume", "bleeding",
                               [](const Bleeding& e) { return e.leaked_volume(); }));
  r.add("mean_velocity",
        with_material(
            probe_keys("mean_velocity", "A material's mean velocity (columns name_x, name_y...).")),
        [](const ParamReader& p, const ProbeKeys& k, const World& w, const Pipeline&) {
          return mean_velocity_probe(k.name, material_of(p, w, true), w.dimension());
        });
  r.add("aspect_ratio",
        with_material(probe_keys("aspect_ratio",
                                 "sqrt(largest / smallest eigenvalue) of the covariance of a "
                                 "material's positions (1: a disc or sphere).")),
        [](const ParamReader& p, const ProbeKeys& k, const World& w, const Pipeline&) {
          return aspect_ratio_probe(k.name, material_of(p, w, true), w.dimension());
        });
  r.add("bubble_air",
        probe_keys("bubble_air", "The air particles in the bubble (needs the bubble effect)."),
        effect_value<BubbleWatch>("bubble_air", "bubble", [](const BubbleWatch& e) {
          return static_cast<double>(e.bubble_air());
        }));
  r.add(
      "inflow_volume",
      probe_keys("inflow_volume", "The volume that entered (needs the inflow effect)."),
      effect_value<Inflow>("inflow_volume", "inflow", [](const Inflow& e) { return e.volume(); }));
  r.add("outflow_volume",
        probe_keys("outflow_volume", "The volume that left (needs the outflow effect)."),
        effect_value<Outflow>("outflow_volume", "outflow",
                              [](const Outflow& e) { return e.volume(); }));
  r.add(
      "neck_area",
      [] {
        auto k = with_material(probe_keys("neck_area",
                                          "The least cross-section of a fluid between two "
                                          "tools, the thread's neck (m^2, 2D: m)."),
                               "the fluid");
        k.other("tools", "list of 2 names", "required", "", "the tools that hold the thread");
        return k;
      }(),
      [](const ParamReader& p, const ProbeKeys& k, const World& w, const Pipeline&) {
        const auto index = tool_pair_named_by(p, w, "tools");
        return neck_area_probe(k.name, material_of(p, w, true), index[0], index[1]);
      });
  return r;
}

}  // namespace mps
