#pragma once
// Basic value types shared by the whole engine. 2D scenes use the same 3-vectors with z = 0.
#include <Eigen/Core>
#include <cstdint>

namespace mps {

using Vec3 = Eigen::Vector3d;
using Index = std::int32_t;

}  // namespace mps
