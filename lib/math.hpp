#pragma once
// Small numeric helpers and the Eigen aliases used throughout the engine.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace fiberdem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
/// Unit quaternion; by convention `world_from_body`.
using Quat = Eigen::Quaterniond;

constexpr double pi = 3.14159265358979323846;

constexpr double sqr(double x) { return x * x; }

/// a > b ? x : y. The contact kernel chooses this way, so that the same code runs on W contacts
/// at once (LanesOf<W>, lib/simd/lanes.hpp, chooses lane by lane).
constexpr double if_greater(double a, double b, double x, double y) { return a > b ? x : y; }

/// Quaternion of the rotation by the vector `phi` [rad] (axis * angle), exact for any angle.
/// Below 0.06 rad the series of cos(h) and sin(h)/(2h), h = angle/2, to h^6 is exact to
/// round-off (the next term is below 2e-17) and saves the sine and cosine of every time step.
inline Quat quat_from_rotation_vector(const Vec3& phi) {
    const double angle2 = phi.squaredNorm();
    double c, s_over_angle;
    if (angle2 < 3.6e-3) {
        // Multiplications by the reciprocals, not divisions: this runs for every sphere and step.
        // Two halves of each polynomial in parallel (Estrin), not one chain (Horner): this is
        // on the longest dependency chain of the sphere update.
        const double h2 = 0.25 * angle2, h4 = h2 * h2;
        c = (1.0 - 0.5 * h2) + h4 * ((1.0 / 24.0) - (1.0 / 720.0) * h2);
        s_over_angle =
            0.5 * ((1.0 - (1.0 / 6.0) * h2) + h4 * ((1.0 / 120.0) - (1.0 / 5040.0) * h2));
    } else {
        const double angle = std::sqrt(angle2);
        c = std::cos(0.5 * angle);
        s_over_angle = std::sin(0.5 * angle) / angle;
    }
    return Quat(c, s_over_angle * phi.x(), s_over_angle * phi.y(), s_over_angle * phi.z());
}

}  // namespace fiberdem
