#pragma once
// Shapes of scene bodies as signed distance functions (negative inside). Bodies are made by
// keeping the points of a lattice of spacing l0 whose signed distance lies in a band:
//   filled: d < 0;  hollow with thickness t: -t < d < 0;  wall layers: 0 < d < layers * l0.
// Boxes and cylinder caps use the max-norm, so wall corners are complete (no missing dummies).
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <vector>

#include "mps_sim/core/types.hpp"

namespace mps {

class Shape {
 public:
  virtual ~Shape() = default;
  virtual double signed_distance(const Vec3& x) const = 0;
  // Axis-aligned bounds of the shape itself.
  virtual void bounds(Vec3& lo, Vec3& hi) const = 0;
  // False where a point is cut away by an open face (e.g. the open top of a tank).
  virtual bool admits(const Vec3& x) const {
    (void)x;
    return true;
  }
};

class BoxShape : public Shape {
 public:
  // open[2*a] / open[2*a+1]: the -a / +a face is open (no wall there).
  BoxShape(const Vec3& lo, const Vec3& hi, int dimension, std::array<bool, 6> open = {});
  double signed_distance(const Vec3& x) const override;
  void bounds(Vec3& lo, Vec3& hi) const override;
  bool admits(const Vec3& x) const override;

 private:
  Vec3 lo_, hi_;
  int d_;
  std::array<bool, 6> open_;
};

class SphereShape : public Shape {  // a disc in 2D
 public:
  SphereShape(const Vec3& center, double radius, int dimension);
  double signed_distance(const Vec3& x) const override;
  void bounds(Vec3& lo, Vec3& hi) const override;

 private:
  Vec3 c_;
  double r_;
  int d_;
};

class CylinderShape : public Shape {  // from base along axis for length; a tube when hollow
 public:
  CylinderShape(const Vec3& base, const Vec3& axis, double radius, double length, bool open_ends);
  double signed_distance(const Vec3& x) const override;
  void bounds(Vec3& lo, Vec3& hi) const override;
  bool admits(const Vec3& x) const override;

 private:
  Vec3 base_, axis_;
  double r_, len_;
  bool open_ends_;
};

// A shape placed at a pose (the shape is given in its own frame): used for URDF collision parts.
class PlacedShape : public Shape {
 public:
  PlacedShape(std::unique_ptr<Shape> shape, const Vec3& position,
              const Eigen::Quaterniond& rotation);
  double signed_distance(const Vec3& x) const override;
  void bounds(Vec3& lo, Vec3& hi) const override;

 private:
  std::unique_ptr<Shape> shape_;
  Vec3 position_;
  Eigen::Quaterniond rotation_;
};

// The union of several shapes (signed distance = the smallest).
class UnionShape : public Shape {
 public:
  explicit UnionShape(std::vector<std::unique_ptr<Shape>> parts);
  double signed_distance(const Vec3& x) const override;
  void bounds(Vec3& lo, Vec3& hi) const override;

 private:
  std::vector<std::unique_ptr<Shape>> parts_;
};

}  // namespace mps
