// core/math.hpp — fixed-size linear algebra for the firmware.
// Owns: the Eigen aliases every component uses. Never: Eigen::Dynamic sizes, Eigen::Matrix?X
// types, or anything that could allocate (the build defines EIGEN_NO_MALLOC, so a dynamic
// allocation would assert).
#pragma once
#include <Eigen/Core>

namespace rdv {

using Vec2f = Eigen::Matrix<float, 2, 1>;
using Vec3f = Eigen::Matrix<float, 3, 1>;
using Vec4f = Eigen::Matrix<float, 4, 1>;
using Vec2d = Eigen::Matrix<double, 2, 1>;
using Vec3d = Eigen::Matrix<double, 3, 1>;
using Mat2f = Eigen::Matrix<float, 2, 2>;
using Mat3f = Eigen::Matrix<float, 3, 3>;
using Mat4f = Eigen::Matrix<float, 4, 4>;
template <int Rows, int Cols>
using Matf = Eigen::Matrix<float, Rows, Cols>;
template <int Rows>
using Vecf = Eigen::Matrix<float, Rows, 1>;

}  // namespace rdv
