#pragma once
// The one exception type for bad scene input: its message is a single line naming the file,
// the line and the key, e.g. "dam.yaml:12: materials.water.density: must be > 0 (got -1)".
// Control characters quoted from the input (a YAML parser's "unknown escape character") are
// written as \n, \t or \xNN, so the message stays one printable line.
#include <cstdio>
#include <stdexcept>
#include <string>

namespace mps {

class SceneError : public std::runtime_error {
 public:
  explicit SceneError(const std::string& message) : std::runtime_error(one_line(message)) {}

 private:
  static std::string one_line(const std::string& message) {
    std::string out;
    out.reserve(message.size());
    for (const char c : message) {
      const auto u = static_cast<unsigned char>(c);
      if (c == '\n') {
        out += "\\n";
      } else if (c == '\t') {
        out += "\\t";
      } else if (u < 0x20 || u == 0x7f) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "\\x%02x", u);
        out += hex;
      } else {
        out += c;
      }
    }
    return out;
  }
};

}  // namespace mps
