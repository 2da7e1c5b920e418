#include "material_reader.hpp"

#include "mps_sim/scene/scene_keys.hpp"

namespace mps {

std::vector<Material> read_materials(const ParamReader& r, int dim) {
  std::vector<Material> out;
  const ParamReader mats = r.child("materials");
  for (const auto& kv : mats.node()) {
    if (!kv.first.IsScalar()) mats.fail("", "material names must be words");
    Material m;
    m.name = kv.first.as<std::string>();
    material_keys().read(mats.child(m.name), m, ReadContext{dim});
    out.push_back(m);
  }
  if (out.empty()) mats.fail("", "at least one material is needed");
  return out;
}

}  // namespace mps
