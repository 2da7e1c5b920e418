// libFuzzer target for the patient-geometry readers (scripts/fuzz.sh geometry_loader builds and
// runs it): NIfTI volumes through nifticlib (scene/image_geometry) and STL/OBJ/PLY meshes through
// assimp (scene/mesh_geometry). The first byte of an input picks the format, the rest is the
// file's content, written to a temporary file with that format's extension. The readers' contract:
// a bad file raises a GeometryError with a one-line message, and nothing else: any other
// exception, a crash, a sanitizer report, a hang or an allocation beyond the fuzzer's limit is a
// bug (in our checks, or one they must keep away from the libraries).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "mps_sim/scene/image_geometry.hpp"
#include "mps_sim/scene/mesh_geometry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".nii", ".stl", ".obj", ".ply"};
  const int format = data[0] % 4;
  const std::string path =
      "/tmp/mps_geometry_fuzz_" + std::to_string(getpid()) + kExtensions[format];
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    if (format == 0) {
      mps::ImageGeometryOptions options;
      options.scale = 1e-3;  // files without units are read in mm
      mps::read_image_geometry(path, options);
    } else {
      mps::read_mesh_geometry(path, 1e-3);
    }
  } catch (const mps::GeometryError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) __builtin_trap();  // one line
  }
  return 0;
}
