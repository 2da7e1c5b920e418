#include "shape_reader.hpp"

namespace mps {

std::array<bool, 6> read_open_faces(const ParamReader& p, int dim) {
  std::array<bool, 6> open{};
  if (!p.has("open")) return open;
  const YAML::Node n = p.node()["open"];
  if (!n.IsSequence()) p.fail("open", "expected a list of faces such as [+y]");
  for (const auto& f : n) {
    if (!f.IsScalar()) p.fail("open", "expected a list of faces such as [+y]");
    const std::string s = f.as<std::string>();
    bool ok = s.size() == 2 && (s[0] == '+' || s[0] == '-');
    const int axis = ok ? s[1] - 'x' : -1;
    ok = ok && axis >= 0 && axis < dim;
    if (!ok)
      p.fail("open",
             "unknown face '" + s + "' (expected -x, +x, -y, +y" + (dim == 3 ? ", -z, +z)" : ")"));
    open[2 * axis + (s[0] == '+' ? 1 : 0)] = true;
  }
  return open;
}

std::unique_ptr<Shape> make_shape(const ParamReader& p, const ShapeKeys& k, int d, bool& tube,
                                  GeometryCache& geometry, const GeometryBand& need) {
  if (!k.shape) p.fail("shape", "missing required key");
  const ShapeKind shape = *k.shape;
  if (is_geometry_shape(shape)) return geometry.shape(p, k, need);
  if (shape == ShapeKind::Box) {
    for (int a = 0; a < d; ++a) {
      if (!(k.max[a] > k.min[a])) p.fail("max", "must be larger than min on every axis");
    }
    return std::make_unique<BoxShape>(k.min, k.max, d, read_open_faces(p, d));
  }
  if (shape == ShapeKind::Sphere || shape == ShapeKind::Disc) {
    return std::make_unique<SphereShape>(k.center, k.radius, d);
  }
  if (d != 3) p.fail("shape", "a cylinder needs dimension 3 (use box or disc in 2D)");
  if (k.axis.norm() <= 0.0) p.fail("axis", "must be non-zero");
  tube = shape == ShapeKind::Tube;
  return std::make_unique<CylinderShape>(k.base, k.axis, k.radius, k.length, k.open_ends);
}

}  // namespace mps
