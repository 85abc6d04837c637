#pragma once
// Clamped ends that move (a tensile, bending or torsion test): a group of fixed spheres that
// moves as one rigid body at a prescribed velocity and angular velocity about its centre. The
// integrator leaves fixed spheres alone; the clamps place them where the motion has them at each
// step, and say what the spheres load them with and what work they do.

#include <cstdint>
#include <vector>

#include "lib/state/particles.hpp"

namespace fiberdem {

/// One clamped group and its prescribed motion.
struct ClampMotion {
    std::vector<std::int32_t> spheres;     ///< fixed spheres
    Vec3 velocity = Vec3::Zero();          ///< of the group's centre [m/s]
    Vec3 angular_velocity = Vec3::Zero();  ///< about the group's centre [rad/s]
    bool moving() const { return velocity != Vec3::Zero() || angular_velocity != Vec3::Zero(); }
};

class Clamps {
  public:
    Clamps() = default;
    /// The groups as the spheres stand at t = 0; every sphere of a group must be fixed.
    Clamps(const Particles& p, std::vector<ClampMotion> groups);

    bool empty() const { return groups_.empty(); }
    std::size_t size() const { return groups_.size(); }
    const ClampMotion& motion(std::size_t g) const { return groups_[g].motion; }

    /// Places every moving group's spheres where its motion has them at time t [s]:
    /// x_i = c_0 + v t + R(omega t) (x_i0 - c_0), q_i = R(omega t) q_i0, and gives them the
    /// rigid body's velocities v + omega x (x_i - c(t)) and omega. A group at rest is never
    /// touched (its spheres keep their bits). moved (per block of parallel_block spheres, may
    /// be null): raised to each sphere's step from where it was.
    void place(Particles& p, double t, std::vector<double>* moved) const;

    /// Power the clamps put into the rest of the system: -sum (F_i . v_i + T_i . omega_i) over
    /// the clamped spheres, with ft the forces of the current state [W].
    double power(const Particles& p, const ForceTorque& ft) const;

    /// What the spheres load a group with: the sum of the forces on its spheres (from bonds,
    /// contacts and gravity alike) [N], and their torques plus moments about the group's centre
    /// at time t [N m]. The clamp holds the group against them.
    struct Reaction {
        Vec3 force = Vec3::Zero();
        Vec3 torque = Vec3::Zero();
    };
    Reaction reaction(std::size_t g, const Particles& p, const ForceTorque& ft, double t) const;
    /// The group's centre at time t [m].
    Vec3 centre(std::size_t g, double t) const;

  private:
    struct Group {
        ClampMotion motion;
        Vec3 centre0;               ///< centre at t = 0 [m]
        std::vector<Vec3> offset0;  ///< x_i0 - centre0 [m]
        std::vector<Quat> orientation0;
    };
    std::vector<Group> groups_;
};

}  // namespace fiberdem
