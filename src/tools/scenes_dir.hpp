#pragma once
// Helpers shared by the command-line tools (mps_bench, mps_accuracy).
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace mps_tools {

// The scenes directory: the given one, else config/scenes under the working directory, next to
// the executable's parent (build tree), in the install share dir, or in the source tree.
inline std::string find_scenes_dir(const std::string& given) {
  if (!given.empty()) return given;
  std::vector<std::filesystem::path> candidates{"config/scenes"};
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path().parent_path() / "config/scenes");
    candidates.push_back(exe.parent_path().parent_path().parent_path() /
                         "share/mps_sim/config/scenes");
  }
  candidates.push_back(std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() /
                       "config/scenes");
  for (const auto& c : candidates) {
    if (std::filesystem::exists(c / "dam_break_2d.yaml")) return c.string();
  }
  return "config/scenes";
}

}  // namespace mps_tools
