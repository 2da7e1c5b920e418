#pragma once
// The shape of a body or tool from its shape keys (box, disc, sphere, cylinder, tube, image,
// mesh), and the reading of a body's or tool's keys.
#include <array>
#include <memory>
#include <string>

#include "geometry_cache.hpp"
#include "mps_sim/scene/key_table.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/scene/scene_keys.hpp"
#include "mps_sim/scene/shapes.hpp"

namespace mps {

// The faces a box wall leaves open (`open: [+y]`), in the order -x, +x, -y, +y, -z, +z.
std::array<bool, 6> read_open_faces(const ParamReader& p, int dim);

// The shape that a body's or tool's shape keys k describe (p: their mapping, for errors and
// files); tube is set for a tube. need: the band a geometry shape's level set must cover.
std::unique_ptr<Shape> make_shape(const ParamReader& p, const ShapeKeys& k, int d, bool& tube,
                                  GeometryCache& geometry, const GeometryBand& need);

// The keys of a body or tool, read before any is built (geometry files are converted once, for
// every user). A geometry shape needs dimension 3, which its 3D position says.
template <class K>
K read_keys(const ParamReader& p, const KeyTable<K>& table, int d) {
  if (p.has("shape") && d != 3) {
    const std::string shape = p.text("shape");
    if (shape == "image" || shape == "mesh") {
      p.fail("shape", "shape: " + shape + " needs dimension 3");
    }
  }
  K k;
  table.read(p, k, ReadContext{d});
  return k;
}

}  // namespace mps
