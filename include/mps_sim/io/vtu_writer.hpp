#pragma once
// ParaView output: one VTK XML UnstructuredGrid (.vtu) file per frame, of vertex cells, with every
// particle field, and a .pvd collection listing the frames with their times. Written by hand
// (a few dozen lines of XML) rather than with VTK: libvtk is a very large dependency for this.
#include <string>
#include <vector>

#include "mps_sim/sim/world.hpp"

namespace mps {

void write_vtu(const std::string& path, const World& world);

class PvdSeries {
 public:
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  // Records a frame and rewrites the .pvd, so the series is complete after any frame.
  void add(double time, const std::string& vtu_relative_path);

 private:
  std::string path_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace mps
