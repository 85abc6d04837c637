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

/// Quaternion of the rotation by the vector `phi` [rad] (axis * angle), exact for any angle.
inline Quat quat_from_rotation_vector(const Vec3& phi) {
    const double angle = phi.norm();
    if (angle < 1e-300) return Quat::Identity();
    return Quat(Eigen::AngleAxisd(angle, phi / angle));
}

}  // namespace fiberdem
