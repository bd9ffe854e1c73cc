#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace vanedem {
using Vec3 = Eigen::Vector3d;
}  // namespace vanedem
