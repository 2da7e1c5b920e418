#pragma once
// ParaView output: one VTK XML UnstructuredGrid (.vtu) file per frame, of vertex cells, with every
// particle field, optionally a PolyData (.vtp) file of the display surfaces, and .pvd collections
// listing the frames with their times. Written by hand
// (a few dozen lines of XML) rather than with VTK: libvtk is a very large dependency for this.
#include <string>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/io/particle_surface.hpp"

namespace mps {

void write_vtu(const std::string& path, const World& world);

// One surface per material, for write_vtp.
struct MaterialSurface {
  Index material = -1;  // index into World::materials
  std::string name;
  SurfaceMesh mesh;
};

// VTK XML PolyData (.vtp): every surface's triangles in one piece, each triangle with the
// material index as cell data ("material"), so ParaView can colour or threshold them.
void write_vtp(const std::string& path, const std::vector<MaterialSurface>& surfaces);

class PvdSeries {
 public:
  explicit PvdSeries(std::string path) : path_(std::move(path)) {}
  // Records a frame and rewrites the .pvd, so the series is complete after any frame.
  void add(double time, const std::string& relative_path);

 private:
  std::string path_;
  std::vector<std::pair<double, std::string>> frames_;
};

}  // namespace mps
