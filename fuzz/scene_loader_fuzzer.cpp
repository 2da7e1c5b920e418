// libFuzzer target for the scene loader (scripts/fuzz.sh builds and runs it). Every input is a
// scene file's text; the loader's contract is that a bad scene raises a SceneError with a
// one-line message, and nothing else: any other exception, a crash, a sanitizer report, a hang
// or an allocation beyond the fuzzer's limit is a bug. Scenes are capped at 20 MB of particles
// (limits.max_memory_gb, set last so an input cannot lift it) to keep each run short.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mps_sim/scene/scene.hpp"
#include "mps_sim/scene/scene_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const mps::EffectRegistry registry = mps::EffectRegistry::builtin();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    mps::load_scene_text(text, "fuzz.yaml", registry, {"limits={max_memory_gb: 0.02}"});
  } catch (const mps::SceneError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) __builtin_trap();  // one line
  }
  return 0;
}
