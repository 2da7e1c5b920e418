#pragma once
// A rigid pose (position + unit quaternion) and its interpolation.
#include <Eigen/Geometry>

#include "mps_sim/core/types.hpp"

namespace mps {

struct Pose {
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  Vec3 apply(const Vec3& local) const { return position + orientation * local; }
};

// Linear in position, spherical-linear in orientation; s in [0, 1].
inline Pose interpolate(const Pose& a, const Pose& b, double s) {
  return Pose{a.position + s * (b.position - a.position), a.orientation.slerp(s, b.orientation)};
}

}  // namespace mps
