// The 3-vector every geometric routine of the engine speaks: Eigen's fixed-size vector, SI units.
#pragma once
#include <Eigen/Core>

namespace fz::dem {
using Real = double;
using Vec3 = Eigen::Matrix<Real, 3, 1>;
}  // namespace fz::dem
