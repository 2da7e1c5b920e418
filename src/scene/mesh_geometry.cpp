#include "mps_sim/scene/mesh_geometry.hpp"

#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <unordered_map>
#include <utility>
#include <vector>

namespace mps {

namespace {

struct VertexKey {
  float x, y, z;
  bool operator==(const VertexKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct VertexHash {
  std::size_t operator()(const VertexKey& k) const {
    std::uint32_t b[3];
    std::memcpy(b, &k, sizeof b);
    return (static_cast<std::size_t>(b[0]) * 73856093u) ^
           (static_cast<std::size_t>(b[1]) * 19349663u) ^
           (static_cast<std::size_t>(b[2]) * 83492791u);
  }
};

// assimp 5.2's PLY reader is fragile on malformed headers (it loops for ever on a header without
// `end_header` or with a broken `property` line; found by fuzz/geometry_loader_fuzzer.cpp), so the
// header is checked here first, line by line against the PLY grammar: "ply", "format F 1.0",
// "comment ...", "obj_info ...", "element NAME COUNT", "property TYPE NAME", "property list TYPE
// TYPE NAME", "end_header", in printable ASCII, within 64 KiB.
void check_ply_header(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::string head(std::size_t{64} * 1024, '\0');
  f.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(f.gcount()));
  const auto bad = [&](const std::string& why) {
    throw GeometryError(path + ": not a valid PLY header (" + why + ")");
  };
  static const std::regex kLine(
      "ply|format (ascii|binary_little_endian|binary_big_endian) 1\\.0|(comment|obj_info)( .*)?|"
      "element [A-Za-z_][A-Za-z0-9_-]* [0-9]+|property [a-z0-9]+ [A-Za-z_][A-Za-z0-9_-]*|"
      "property list [a-z0-9]+ [a-z0-9]+ [A-Za-z_][A-Za-z0-9_-]*|end_header");
  std::size_t pos = 0;
  for (int n = 1;; ++n) {
    const std::size_t eol = head.find('\n', pos);
    if (eol == std::string::npos) bad("no end_header line in its first 64 KiB");
    std::string line = head.substr(pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = eol + 1;
    for (const char c : line) {
      if (c < 0x20 || c > 0x7e) bad("line " + std::to_string(n) + " is not printable ASCII");
    }
    if (n == 1 && line != "ply") bad("no 'ply' line first");
    if (!std::regex_match(line, kLine)) bad("line " + std::to_string(n) + ": '" + line + "'");
    if (line == "end_header") return;
  }
}

}  // namespace

SurfaceMesh read_mesh_geometry(const std::string& path, double scale) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw GeometryError(path + ": cannot open the mesh (no such file)");
  if (!fs::is_regular_file(path, ec)) throw GeometryError(path + ": not a regular file");
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".stl" && ext != ".obj" && ext != ".ply") {
    throw GeometryError(path + ": unsupported mesh format '" + ext +
                        "' (expected .stl, .obj or .ply)");
  }
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw GeometryError(path + ": scale must be > 0", "scale");
  }
  if (ext == ".ply") check_ply_header(path);
  // No post-processing: assimp 5.2's Triangulate step aborts the process (ai_assert, enabled in
  // Debian's build) on some malformed faces (found by fuzz/geometry_loader_fuzzer.cpp). The
  // polygons are fanned into triangles here, vertices joined and node transforms applied below.
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene || !scene->mRootNode) {
    std::string why = importer.GetErrorString();
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw GeometryError(path + ": cannot read the mesh (" + (why.empty() ? "unknown error" : why) +
                        ")");
  }
  // Vertices equal in the file are one vertex, also across the file's meshes (STL solids, OBJ
  // groups), so the closedness check sees shared edges.
  SurfaceMesh out;
  std::unordered_map<VertexKey, std::uint32_t, VertexHash> index;
  std::size_t skipped = 0;
  const auto add_mesh = [&](const aiMesh* mesh, const aiMatrix4x4& transform) {
    std::vector<std::uint32_t> local(mesh->mNumVertices);
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        throw GeometryError(path + ": vertex " + std::to_string(v) + " is not finite");
      }
      const auto [it, added] =
          index.emplace(VertexKey{p.x, p.y, p.z}, static_cast<std::uint32_t>(out.vertices.size()));
      if (added) out.vertices.push_back(scale * Vec3(p.x, p.y, p.z));
      local[v] = it->second;
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices < 3) {  // points and lines: no surface
        ++skipped;
        continue;
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) {
          throw GeometryError(path + ": face " + std::to_string(f) + " names vertex " +
                              std::to_string(face.mIndices[k]) + " of " +
                              std::to_string(mesh->mNumVertices));
        }
      }
      for (unsigned k = 1; k + 1 < face.mNumIndices; ++k) {  // a fan over the (convex) polygon
        const std::array<std::uint32_t, 3> t = {local[face.mIndices[0]], local[face.mIndices[k]],
                                                local[face.mIndices[k + 1]]};
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // degenerate
        out.triangles.push_back(t);
      }
    }
  };
  // The node tree places the meshes (an identity for STL and PLY, usually for OBJ too).
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> nodes = {
      {scene->mRootNode, scene->mRootNode->mTransformation}};
  while (!nodes.empty()) {
    const auto [node, transform] = nodes.back();
    nodes.pop_back();
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      if (node->mMeshes[k] >= scene->mNumMeshes) {
        throw GeometryError(path + ": a node names mesh " + std::to_string(node->mMeshes[k]) +
                            " of " + std::to_string(scene->mNumMeshes));
      }
      add_mesh(scene->mMeshes[node->mMeshes[k]], transform);
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c) {
      nodes.emplace_back(node->mChildren[c], transform * node->mChildren[c]->mTransformation);
    }
  }
  if (out.triangles.empty()) {
    throw GeometryError(path + ": empty mesh (no triangles" +
                        (skipped ? ", only " + std::to_string(skipped) + " points or lines" : "") +
                        ")");
  }
  const std::size_t open = out.open_edges();
  if (open > 0) {
    throw GeometryError(path + ": the mesh is not closed: " + std::to_string(open) +
                        " open edges (edges not shared by exactly two triangles) among " +
                        std::to_string(out.triangles.size()) + " triangles");
  }
  return out;
}

}  // namespace mps
