#include "output_reader.hpp"

#include <algorithm>
#include <string>

#include "mps_sim/io/particle_surface.hpp"
#include "mps_sim/scene/scene_keys.hpp"

namespace mps {

namespace {

// The materials meshed unless output.surface.materials says: the fluids (the blood), else the
// elastic solids.
std::vector<std::string> default_surface_materials(const std::vector<Material>& materials) {
  std::vector<std::string> names;
  for (const Behaviour b : {Behaviour::Fluid, Behaviour::ElasticSolid}) {
    for (const auto& m : materials) {
      if (m.behaviour == b) names.push_back(m.name);
    }
    if (!names.empty()) break;
  }
  return names;
}

// output.surface: `true`/`false`, or a mapping (then enabled unless it says enabled: false).
SurfaceSettings read_surface(const ParamReader& out, const std::vector<Material>& materials) {
  SurfaceSettings s;
  if (out.has("surface") && out.node()["surface"].IsScalar()) {
    s.enabled = out.flag("surface", false);
  } else if (out.has("surface")) {
    const ParamReader p = out.child("surface");
    s.enabled = true;
    surface_keys().read(p, s);
    if (p.has("materials")) {
      s.materials = p.names("materials");
      if (s.materials.empty()) p.fail("materials", "list at least one material");
      for (std::size_t k = 0; k < s.materials.size(); ++k) {
        const std::string& m = s.materials[k];
        if (std::find(s.materials.begin(), s.materials.begin() + k, m) != s.materials.begin() + k) {
          p.fail("materials", "material '" + m + "' is listed twice");
        }
        if (std::none_of(materials.begin(), materials.end(),
                         [&](const Material& x) { return x.name == m; })) {
          std::string known;
          for (const auto& x : materials) known += (known.empty() ? "" : ", ") + x.name;
          p.fail("materials", "unknown material '" + m + "' (materials: " + known + ")");
        }
      }
    }
    const std::string bad = ParticleSurface::check(s);
    if (!bad.empty()) {
      const auto colon = bad.find(':');
      p.fail(bad.substr(0, colon), bad.substr(colon + 2));
    }
  }
  if (s.materials.empty()) s.materials = default_surface_materials(materials);
  return s;
}

}  // namespace

OutputSettings read_output(const ParamReader& r, const std::vector<Material>& materials) {
  OutputSettings o;
  if (!r.has("output")) {
    o.surface.materials = default_surface_materials(materials);
    return o;
  }
  const ParamReader p = r.child("output");
  output_keys().read(p, o);
  o.surface = read_surface(p, materials);
  return o;
}

}  // namespace mps
