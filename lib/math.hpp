#pragma once
// Small numeric helpers and the Eigen aliases used throughout the engine.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cassert>
#include <cmath>

namespace fiberdem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// Unit quaternion; by convention `world_from_body`.
using Quat = Eigen::Quaterniond;

constexpr double pi = 3.14159265358979323846;

constexpr double sqr(double x) { return x * x; }

/// sqrt that clamps round-off negatives to zero but asserts on a real negative argument.
inline double safe_sqrt(double x) {
    assert(x > -1e-12);
    return std::sqrt(x > 0.0 ? x : 0.0);
}

/// The rotation by `phi` [rad] (axis * angle) for |phi|^2 = angle2 < 3.6e-3 (0.06 rad): the
/// series of cos(h) and sin(h)/(2h), h = angle/2, to h^6 is exact to round-off there (the next
/// term is below 2e-17) and saves the sine and cosine of every time step. S: double or Lanes.
template <class S>
inline Eigen::Quaternion<S> quat_from_small_rotation(const Eigen::Matrix<S, 3, 1>& phi,
                                                     const S& angle2) {
    // Multiplications by the reciprocals, not divisions: this runs for every sphere and step.
    const S h2 = S(0.25) * angle2;
    const S c =
        S(1.0) - S(0.5) * h2 * (S(1.0) - S(1.0 / 12.0) * h2 * (S(1.0) - S(1.0 / 30.0) * h2));
    const S s_over_angle =
        S(0.5) * (S(1.0) - S(1.0 / 6.0) * h2 *
                               (S(1.0) - S(1.0 / 20.0) * h2 * (S(1.0) - S(1.0 / 42.0) * h2)));
    return Eigen::Quaternion<S>(c, s_over_angle * phi.x(), s_over_angle * phi.y(),
                                s_over_angle * phi.z());
}

/// Largest squared angle [rad^2] for quat_from_small_rotation.
inline constexpr double small_rotation_limit2 = 3.6e-3;

/// Quaternion of the rotation by the vector `phi` [rad] (axis * angle), exact for any angle.
inline Quat quat_from_rotation_vector(const Vec3& phi) {
    const double angle2 = phi.squaredNorm();
    if (angle2 < small_rotation_limit2) return quat_from_small_rotation(phi, angle2);
    const double angle = std::sqrt(angle2);
    const double s_over_angle = std::sin(0.5 * angle) / angle;
    return Quat(std::cos(0.5 * angle), s_over_angle * phi.x(), s_over_angle * phi.y(),
                s_over_angle * phi.z());
}

}  // namespace fiberdem
