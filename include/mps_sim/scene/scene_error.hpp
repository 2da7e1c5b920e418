#pragma once
// The one exception type for bad scene input: its message is a single line naming the file,
// the line and the key, e.g. "dam.yaml:12: materials.water.density: must be > 0 (got -1)".
#include <stdexcept>
#include <string>

namespace mps {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mps
