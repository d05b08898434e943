#pragma once
// The jerk-driven 3D linear inverted pendulum in ZMP form (docs/formulation.md, Sec. 1).
//
// Per axis the state is x = (z, cdot, cddot): the ZMP, the CoM velocity and the CoM
// acceleration; the CoM is c = z + h * cddot with h = c^z / g. One sample of length T
// with heights h (now) and h_next (at the end) maps x to A x + B u, eq. (1.3):
//   A = [1 T T^2/2 - (h_next - h); 0 1 T; 0 0 1],   B = [T^3/6 - h_next T; T^2/2; T].
// The full 6-vector stacks the x axis over the y axis: (z_x, cd_x, cdd_x, z_y, cd_y, cdd_y).

#include <Eigen/Core>

namespace zmpc {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Matrix62 = Eigen::Matrix<double, 6, 2>;

inline constexpr double kGravity = 9.81;  // m/s^2, used to turn a CoM height into h = c^z / g

/// The coefficients of one sample's ZMP-form dynamics, eq. (1.3), shared by both axes.
struct SampleDynamics {
  double T = 0.0;        ///< sample length [s]
  double a13 = 0.0;      ///< T^2/2 - (h_next - h)
  double b1 = 0.0;       ///< T^3/6 - h_next * T   (must be nonzero, Sec. V-A)
  double b2 = 0.0;       ///< T^2/2

  static SampleDynamics make(double T, double h, double h_next) {
    return {T, T * T / 2.0 - (h_next - h), T * T * T / 6.0 - h_next * T, T * T / 2.0};
  }
  /// One axis: x_next = A x + B u.
  Vector3 step(const Vector3& x, double u) const {
    return {x(0) + T * x(1) + a13 * x(2) + b1 * u, x(1) + T * x(2) + b2 * u, x(2) + T * u};
  }
  /// Both axes: A6 x + B6 u, A6^T l and B6^T l without forming the matrices.
  Vector6 step(const Vector6& x, const Vector2& u) const {
    Vector6 y;
    y.head<3>() = step(Vector3(x.head<3>()), u.x());
    y.tail<3>() = step(Vector3(x.tail<3>()), u.y());
    return y;
  }
  Vector6 transposed_state(const Vector6& l) const {
    Vector6 y;
    for (int o = 0; o < 6; o += 3)
      y.segment<3>(o) << l(o), T * l(o) + l(o + 1), a13 * l(o) + T * l(o + 1) + l(o + 2);
    return y;
  }
  Vector2 transposed_input(const Vector6& l) const {
    return {b1 * l(0) + b2 * l(1) + T * l(2), b1 * l(3) + b2 * l(4) + T * l(5)};
  }
  Matrix3 A() const {
    Matrix3 m;
    m << 1.0, T, a13, 0.0, 1.0, T, 0.0, 0.0, 1.0;
    return m;
  }
  Vector3 B() const { return {b1, b2, T}; }
  /// Both axes: the 6x6 block-diagonal A-tilde and the 6x2 B-tilde of eq. (1.4).
  Matrix6 A6() const {
    Matrix6 m = Matrix6::Zero();
    m.topLeftCorner<3, 3>() = A();
    m.bottomRightCorner<3, 3>() = A();
    return m;
  }
  Matrix62 B6() const {
    Matrix62 m = Matrix62::Zero();
    m.block<3, 1>(0, 0) = B();
    m.block<3, 1>(3, 1) = B();
    return m;
  }
};

/// The CoM position of one axis from its ZMP-form state: c = z + h * cddot, eq. (1.2).
inline double com_from_zmp(double z, double cddot, double h) { return z + h * cddot; }
/// The ZMP of one axis from the CoM: z = c - h * cddot, eq. (1.1).
inline double zmp_from_com(double c, double cddot, double h) { return c - h * cddot; }

/// Exact integration of one axis of the CoM-form LIPM over a duration dt with constant jerk:
/// returns (c, cdot, cddot) after dt.
inline Vector3 integrate_com(const Vector3& c, double jerk, double dt) {
  return {c(0) + dt * c(1) + dt * dt / 2.0 * c(2) + dt * dt * dt / 6.0 * jerk,
          c(1) + dt * c(2) + dt * dt / 2.0 * jerk, c(2) + dt * jerk};
}

}  // namespace zmpc
