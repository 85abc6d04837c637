#pragma once
// Prescribed rigid motion of a wall (a plunger, a rotating drum): the wall's points move as
//     x(t) = R(t) (x_0 - c) + c + v t,   R(t) = exp(t omega)  (rotation by the vector t omega),
// i.e. a rotation at constant angular velocity omega about the centre c, which itself moves at
// the constant velocity v. A wall point at x moves with v + omega x (x - c - v t).

#include "lib/math.hpp"

namespace fiberdem {

struct WallMotion {
    Vec3 velocity = Vec3::Zero();          ///< v, velocity of the rotation centre [m/s]
    Vec3 angular_velocity = Vec3::Zero();  ///< omega, world frame [rad/s]
    Vec3 centre = Vec3::Zero();            ///< c, rotation centre at t = 0 [m]

    bool moving() const { return velocity != Vec3::Zero() || angular_velocity != Vec3::Zero(); }
    bool rotating() const { return angular_velocity != Vec3::Zero(); }

    /// Velocity of the wall point at x [m] at time t [s] [m/s].
    Vec3 point_velocity(const Vec3& x, double t) const {
        return velocity + angular_velocity.cross(x - centre - t * velocity);
    }
    /// Largest wall-point speed within distance `extent` [m] of the centre [m/s].
    double max_speed(double extent) const {
        return velocity.norm() + angular_velocity.norm() * extent;
    }
};

/// Placement of a moving wall at one time: x_world = world_from_body x_0 + offset, where x_0 are
/// the wall's coordinates at t = 0 (its "body" frame).
struct WallPose {
    Mat3 world_from_body = Mat3::Identity();
    Vec3 offset = Vec3::Zero();  ///< [m]

    Vec3 to_world(const Vec3& x_0) const { return world_from_body * x_0 + offset; }
    Vec3 to_body(const Vec3& x) const { return world_from_body.transpose() * (x - offset); }
    Vec3 direction_to_world(const Vec3& d_0) const { return world_from_body * d_0; }
    Vec3 direction_to_body(const Vec3& d) const { return world_from_body.transpose() * d; }
};

/// The pose of the wall at time t [s].
inline WallPose wall_pose(const WallMotion& m, double t) {
    WallPose pose;
    if (m.rotating())
        pose.world_from_body = quat_from_rotation_vector(t * m.angular_velocity).toRotationMatrix();
    pose.offset = m.centre + t * m.velocity - pose.world_from_body * m.centre;
    return pose;
}

}  // namespace fiberdem
