#include "mps_sim/scene/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mps {

BoxShape::BoxShape(const Vec3& lo, const Vec3& hi, int dimension, std::array<bool, 6> open)
    : lo_(lo), hi_(hi), d_(dimension), open_(open) {}

double BoxShape::signed_distance(const Vec3& x) const {
  double d = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < d_; ++a) {
    if (!open_[2 * a]) d = std::max(d, lo_[a] - x[a]);
    if (!open_[2 * a + 1]) d = std::max(d, x[a] - hi_[a]);
  }
  return d;
}

bool BoxShape::admits(const Vec3& x) const {
  for (int a = 0; a < d_; ++a) {
    if (open_[2 * a] && x[a] < lo_[a]) return false;
    if (open_[2 * a + 1] && x[a] > hi_[a]) return false;
  }
  return true;
}

void BoxShape::bounds(Vec3& lo, Vec3& hi) const {
  lo = lo_;
  hi = hi_;
}

SphereShape::SphereShape(const Vec3& center, double radius, int dimension)
    : c_(center), r_(radius), d_(dimension) {}

double SphereShape::signed_distance(const Vec3& x) const {
  Vec3 d = x - c_;
  if (d_ == 2) d.z() = 0.0;
  return d.norm() - r_;
}

void SphereShape::bounds(Vec3& lo, Vec3& hi) const {
  lo = c_ - Vec3::Constant(r_);
  hi = c_ + Vec3::Constant(r_);
  if (d_ == 2) lo.z() = hi.z() = 0.0;
}

CylinderShape::CylinderShape(const Vec3& base, const Vec3& axis, double radius, double length,
                             bool open_ends)
    : base_(base), axis_(axis.normalized()), r_(radius), len_(length), open_ends_(open_ends) {}

double CylinderShape::signed_distance(const Vec3& x) const {
  const Vec3 d = x - base_;
  const double s = d.dot(axis_);
  const double radial = (d - s * axis_).norm() - r_;
  if (open_ends_) return radial;
  return std::max(radial, std::max(-s, s - len_));
}

bool CylinderShape::admits(const Vec3& x) const {
  if (!open_ends_) return true;
  const double s = (x - base_).dot(axis_);
  return s >= 0.0 && s <= len_;
}

void CylinderShape::bounds(Vec3& lo, Vec3& hi) const {
  const Vec3 tip = base_ + len_ * axis_;
  lo = base_.cwiseMin(tip) - Vec3::Constant(r_);
  hi = base_.cwiseMax(tip) + Vec3::Constant(r_);
}

PlacedShape::PlacedShape(std::unique_ptr<Shape> shape, const Vec3& position,
                         const Eigen::Quaterniond& rotation)
    : shape_(std::move(shape)), position_(position), rotation_(rotation.normalized()) {}

double PlacedShape::signed_distance(const Vec3& x) const {
  return shape_->signed_distance(rotation_.conjugate() * (x - position_));
}

void PlacedShape::bounds(Vec3& lo, Vec3& hi) const {
  Vec3 l, h;
  shape_->bounds(l, h);
  lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (int c = 0; c < 8; ++c) {  // the eight corners of the local box, placed
    const Vec3 corner((c & 1) ? h.x() : l.x(), (c & 2) ? h.y() : l.y(), (c & 4) ? h.z() : l.z());
    const Vec3 x = position_ + rotation_ * corner;
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
}

UnionShape::UnionShape(std::vector<std::unique_ptr<Shape>> parts) : parts_(std::move(parts)) {}

double UnionShape::signed_distance(const Vec3& x) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& p : parts_) d = std::min(d, p->signed_distance(x));
  return d;
}

void UnionShape::bounds(Vec3& lo, Vec3& hi) const {
  lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  hi = -lo;
  for (const auto& p : parts_) {
    Vec3 l, h;
    p->bounds(l, h);
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(h);
  }
}

}  // namespace mps
