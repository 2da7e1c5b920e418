#pragma once
// A loaded scene: the world, the stepper with exactly the listed effects, probes and outputs.
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/io/particle_surface.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/sim/probes.hpp"
#include "mps_sim/sim/stepper.hpp"

namespace mps {

struct OutputSettings {
  double frame_interval = 0.05;  // s of simulated time between VTU frames
  bool vtu = true;
  int probe_every = 10;     // steps between probe rows
  SurfaceSettings surface;  // display surfaces (output.surface), written with the frames if enabled
};

struct Scene {
  std::string name;
  std::string file;
  double duration = 1.0;
  std::unique_ptr<World> world;  // owned here; the stepper refers to it
  std::unique_ptr<Stepper> stepper;
  std::vector<std::unique_ptr<Probe>> probes;
  OutputSettings output;
};

struct LoadOptions {
  std::vector<std::string> overrides;    // "dotted.key=value"
  std::string robot_description;         // URDF text for tools with `urdf:` (else their file)
  std::string robot_description_source;  // its name in errors, e.g. "/robot_description"
};

Scene load_scene(const std::string& path, const EffectRegistry& registry,
                 const LoadOptions& options);

// Loads a scene file; overrides are "dotted.key=value" (values in YAML syntax), applied first.
// Every error is a SceneError whose message is one line naming the file, line and key.
Scene load_scene(const std::string& path, const EffectRegistry& registry,
                 const std::vector<std::string>& overrides = {});
Scene load_scene_text(const std::string& yaml, const std::string& name,
                      const EffectRegistry& registry,
                      const std::vector<std::string>& overrides = {});

// Upper estimate of the memory a scene of n particles needs (bytes).
double estimated_bytes(std::size_t particles, int dimension, double largest_radius);

}  // namespace mps
