#pragma once
// Bodies: a body's keys made a BodySpec (its shape, material and layers), and its particles on
// the lattice.
#include <cstdint>
#include <functional>
#include <memory>
#include <unordered_set>

#include "geometry_cache.hpp"
#include "mps_sim/core/world.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/scene/scene_keys.hpp"
#include "mps_sim/scene/shapes.hpp"

namespace mps {

struct BodySpec {
  std::unique_ptr<Shape> shape;
  Index material = 0;
  bool wall = false;
  bool solid = false;  // an elastic solid (particles of kind Solid)
  bool block = false;  // a wall body filling its shape (fill: block)
  int wall_layers = 2, dummy_layers = 2;
  bool hollow = false;
  double thickness = 0.0;
  Vec3 velocity = Vec3::Zero();
  double jitter = 0.0;  // random displacement of each particle, at most this (l0) per axis
  std::uint64_t jitter_seed = 0;  // which random displacements (0: the default set)
  Vec3 lo, hi;                    // lattice bounds to scan
};

struct LatticeKey {
  std::int64_t i, j, k;
  bool operator==(const LatticeKey& o) const { return i == o.i && j == o.j && k == o.k; }
};
struct LatticeHash {
  std::size_t operator()(const LatticeKey& k) const {
    return std::hash<std::int64_t>()(k.i * 73856093LL ^ k.j * 19349663LL ^ k.k * 83492791LL);
  }
};

// The band of its geometry file's level set that a body needs (its offset, layers, thickness).
GeometryBand body_band(const BodyKeys& k, double l0);

BodySpec read_body(const ParamReader& p, const BodyKeys& k, const World& w,
                   GeometryCache& geometry);
// Lattice points sit at (i + 1/2) l0, so a box [0, L] holds L / l0 particles per axis and its
// walls start half a spacing outside. Points already taken by an earlier body are skipped.
void fill_body(const BodySpec& b, World& w, std::unordered_set<LatticeKey, LatticeHash>& taken);

}  // namespace mps
