// The scene loader: a short sequence of readers, one job each (overrides.cpp, scene_keys.cpp and
// settings_readers.cpp for the key tables, material_reader, output_reader, scene_particles with
// body_reader, tool_reader, shape_reader and geometry_cache, domain_reader, pipeline_reader,
// probe_registry).
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "domain_reader.hpp"
#include "material_reader.hpp"
#include "mps_sim/mps/reference_density.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/scene/probe_registry.hpp"
#include "mps_sim/scene/scene.hpp"
#include "mps_sim/scene/scene_keys.hpp"
#include "mps_sim/scene/settings_readers.hpp"
#include "output_reader.hpp"
#include "overrides.hpp"
#include "pipeline_reader.hpp"
#include "scene_particles.hpp"

namespace mps {

namespace {

Scene build_scene(YAML::Node root, const std::string& file, const EffectRegistry& registry,
                  const LoadOptions& options) {
  auto overridden = std::make_shared<std::set<std::string>>();
  for (const auto& o : options.overrides) overridden->insert(apply_override(root, file, o));
  const ParamReader r(root, file, "", overridden);
  SceneKeys top;
  top.name = file;
  scene_keys().read(r, top);
  Scene scene;
  scene.file = file;
  scene.name = top.name;
  scene.world = std::make_unique<World>();
  World& w = *scene.world;
  const int d = top.dimension;
  w.domain.dimension = d;
  w.spacing = top.spacing;
  scene.duration = top.duration;
  w.radii = read_kernel(r);
  update_reference_density(w);
  w.materials = read_materials(r, d);

  const StepperSettings settings = read_stepper_settings(r);
  scene.output = read_output(r, w.materials);

  add_bodies_and_tools(r, w, settings.neighbors.skin, options);

  // Domain: given (needed for periodic axes) or the particles' bounding box.
  const bool domain_given = read_domain(r, w);
  Pipeline pipeline = read_pipeline(r, registry, w);
  if (!domain_given) w.domain = automatic_domain(w, pipeline, settings.stability);

  const ProbeRegistry probes = ProbeRegistry::builtin();
  for (const auto& pp : r.sequence("probes"))
    scene.probes.push_back(probes.create(pp, w, pipeline));

  try {
    scene.stepper = std::make_unique<Stepper>(w, std::move(pipeline), settings);
  } catch (const std::invalid_argument& e) {
    r.fail("pressure", e.what());
  }
  return scene;
}

YAML::Node parse(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(file + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
}

// The loader checks every value it reads; should a yaml-cpp conversion still fail somewhere, its
// exception becomes a SceneError with the file and line: nothing else leaves the loader.
Scene build_scene_checked(const YAML::Node& root, const std::string& file,
                          const EffectRegistry& registry, const LoadOptions& options) {
  try {
    return build_scene(root, file, registry, options);
  } catch (const YAML::Exception& e) {
    throw SceneError(file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

}  // namespace

Scene load_scene(const std::string& path, const EffectRegistry& registry,
                 const LoadOptions& options) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot open scene file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return build_scene_checked(parse(buffer.str(), path), path, registry, options);
}

Scene load_scene(const std::string& path, const EffectRegistry& registry,
                 const std::vector<std::string>& overrides) {
  return load_scene(path, registry, LoadOptions{overrides, "", ""});
}

Scene load_scene_text(const std::string& yaml, const std::string& name,
                      const EffectRegistry& registry, const std::vector<std::string>& overrides) {
  return build_scene_checked(parse(yaml, name), name, registry, LoadOptions{overrides, "", ""});
}

}  // namespace mps
