#include "pipeline_reader.hpp"

#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mps_sim/scene/scene_keys.hpp"

namespace mps {

Pipeline read_pipeline(const ParamReader& r, const EffectRegistry& registry, World& w) {
  std::vector<std::pair<int, std::unique_ptr<Effect>>> ranked;
  // An effect with `active: false` is not built (a scene variant without it, e.g. by --set).
  for (const auto& listed : r.sequence("effects")) {
    EffectItemKeys item;
    effect_item_keys().read_values(listed, item);
    if (!item.active) continue;
    const ParamReader ep = listed.also_allowing("active");
    const std::string& type = item.type;
    if (!registry.contains(type)) {
      std::string known;
      for (const auto& n : registry.names()) known += (known.empty() ? "" : ", ") + n;
      ep.fail("type", "unknown effect '" + type + "' (known: " + known + ")");
    }
    for (const auto& [rank, e] : ranked) {
      if (e->name() == type) ep.fail("type", "effect '" + type + "' is listed twice");
    }
    ranked.emplace_back(registry.rank(type), registry.create(type, ep, w));
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  Pipeline pipeline;
  for (auto& [rank, e] : ranked) pipeline.push_back(std::move(e));
  if (w.count(ParticleKind::Solid) > 0 &&
      std::none_of(pipeline.begin(), pipeline.end(),
                   [](const auto& e) { return e->name() == "elasticity"; })) {
    r.fail("effects", "the scene has elastic_solid bodies: list the elasticity effect");
  }
  return pipeline;
}

}  // namespace mps
