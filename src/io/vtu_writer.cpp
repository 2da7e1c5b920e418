#include "mps_sim/io/vtu_writer.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace mps {

namespace {
template <typename F>
void data_array(std::ofstream& out, const char* name, int components, std::size_t n, F value) {
  out << "<DataArray type=\"Float32\" Name=\"" << name << "\" NumberOfComponents=\"" << components
      << "\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < components; ++c) out << static_cast<float>(value(i, c)) << ' ';
    out << '\n';
  }
  out << "</DataArray>\n";
}
}  // namespace

void write_vtu(const std::string& path, const World& world) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write VTU file");
  const auto& p = world.particles;
  const std::size_t n = p.size();
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
      << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n
      << "\">\n";
  out << "<Points>\n";
  data_array(out, "position", 3, n, [&](std::size_t i, int c) { return p.position[i][c]; });
  out << "</Points>\n<PointData>\n";
  data_array(out, "velocity", 3, n, [&](std::size_t i, int c) { return p.velocity[i][c]; });
  data_array(out, "pressure", 1, n, [&](std::size_t i, int) { return p.pressure[i]; });
  data_array(out, "number_density", 1, n, [&](std::size_t i, int) { return p.number_density[i]; });
  data_array(out, "kind", 1, n, [&](std::size_t i, int) { return double(p.kind[i]); });
  data_array(out, "material", 1, n, [&](std::size_t i, int) { return double(p.material[i]); });
  data_array(out, "on_surface", 1, n, [&](std::size_t i, int) { return double(p.on_surface[i]); });
  data_array(out, "id", 1, n, [&](std::size_t i, int) { return double(p.id[i]); });
  for (const auto& field : p.scalar_fields()) {
    const auto& f = field.second;
    data_array(out, field.first.c_str(), 1, n, [&](std::size_t i, int) { return f[i]; });
  }
  for (const auto& field : p.vector_fields()) {
    const auto& f = field.second;
    data_array(out, field.first.c_str(), 3, n, [&](std::size_t i, int c) { return f[i][c]; });
  }
  out << "</PointData>\n<Cells>\n";
  out << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << i << (i % 16 == 15 ? '\n' : ' ');
  out << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << i + 1 << (i % 16 == 15 ? '\n' : ' ');
  out << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << "1" << (i % 32 == 31 ? '\n' : ' ');  // VTK_VERTEX
  out << "\n</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

void write_vtp(const std::string& path, const std::vector<MaterialSurface>& surfaces) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write VTP file");
  std::size_t points = 0, polys = 0;
  for (const auto& s : surfaces) {
    points += s.mesh.vertices.size();
    polys += s.mesh.triangles.size();
  }
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << points << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
      << "NumberOfStrips=\"0\" NumberOfPolys=\"" << polys << "\">\n";
  out << "<CellData Scalars=\"material\">\n"
      << "<DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">\n";
  for (const auto& s : surfaces) {
    for (std::size_t k = 0; k < s.mesh.triangles.size(); ++k) {
      out << s.material << (k % 32 == 31 ? '\n' : ' ');
    }
    out << '\n';
  }
  out << "</DataArray>\n</CellData>\n<Points>\n"
      << "<DataArray type=\"Float32\" Name=\"position\" NumberOfComponents=\"3\" "
         "format=\"ascii\">\n";
  for (const auto& s : surfaces) {
    for (const auto& v : s.mesh.vertices) {
      out << static_cast<float>(v.x()) << ' ' << static_cast<float>(v.y()) << ' '
          << static_cast<float>(v.z()) << '\n';
    }
  }
  out << "</DataArray>\n</Points>\n<Polys>\n"
      << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  std::size_t base = 0;
  for (const auto& s : surfaces) {
    for (const auto& t : s.mesh.triangles) {
      out << base + t[0] << ' ' << base + t[1] << ' ' << base + t[2] << '\n';
    }
    base += s.mesh.vertices.size();
  }
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < polys; ++k) out << 3 * (k + 1) << (k % 16 == 15 ? '\n' : ' ');
  out << "\n</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

void PvdSeries::add(double time, const std::string& relative_path) {
  frames_.emplace_back(time, relative_path);
  const std::string tmp = path_ + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error(path_ + ": cannot write PVD file");
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (const auto& [t, f] : frames_) {
      out << "<DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << f << "\"/>\n";
    }
    out << "</Collection>\n</VTKFile>\n";
  }
  std::rename(tmp.c_str(), path_.c_str());  // atomic: a reader never sees half a file
}

}  // namespace mps
