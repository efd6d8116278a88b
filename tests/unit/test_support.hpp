// Shared pieces of the typed unit tests: the scalar types every template is tested with,
// their names in test output, and machine epsilon.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <limits>
#include <string>
#include <type_traits>

namespace quadctl_test {

/// Every template is instantiated for both precisions (Sophus style).
using Scalars = ::testing::Types<float, double>;

/// Names the typed-test instances "float" and "double".
class ScalarName {
 public:
  template <class T>
  static std::string GetName(int /*index*/) {
    return std::is_same<T, float>::value ? "float" : "double";
  }
};

/// Machine epsilon of Scalar.
template <class Scalar>
constexpr Scalar eps() {
  return std::numeric_limits<Scalar>::epsilon();
}

/// R = Rz(ψ) Ry(θ) Rx(φ) from Eigen's axis-angle rotations: independent of the library's R.
template <class Scalar>
Eigen::Matrix<Scalar, 3, 3> zyx_angle_axis(const Eigen::Matrix<Scalar, 3, 1>& e) {
  using AA = Eigen::AngleAxis<Scalar>;
  using V = Eigen::Matrix<Scalar, 3, 1>;
  return (AA(e.z(), V::UnitZ()) * AA(e.y(), V::UnitY()) * AA(e.x(), V::UnitX())).toRotationMatrix();
}

}  // namespace quadctl_test
