#pragma once
// One sphere against one contact point of a wall (plane, rectangle or mesh feature): the same
// Hertz–Mindlin evaluation for every kind of wall, so that a triangulated plane and the analytic
// plane give the same forces to round-off (docs/contact_model.md).

#include "lib/contact/hertz_mindlin.hpp"
#include "lib/state/particles.hpp"
#include "lib/wall/wall_motion.hpp"

namespace fiberdem {

/// What one sphere–wall contact did: the force on the sphere [N], and its energy bookkeeping.
struct WallContactOutcome {
    Vec3 force_on_sphere = Vec3::Zero();  ///< [N]
    double energy = 0.0;                  ///< elastic energy [J]
    double dissipation = 0.0;             ///< [W] (ContactResult::dissipation)
    double work_power = 0.0;              ///< power the moving wall puts in, F . v_wall [W]
};

/// Sphere i (free) touches the wall with overlap delta [m] > 0 along the unit normal n (from the
/// wall to the sphere centre). The contact point is at the middle of the overlap,
/// x_i - (r_i - delta/2) n. Adds the force and its torque into ft and advances the history xi.
/// Cost: one hertz_mindlin (about 100 flops) plus the wall velocity when the wall moves.
inline WallContactOutcome wall_contact(const HertzMindlinPair& pair, const Particles& p,
                                       std::size_t i, double delta, const Vec3& n,
                                       const WallMotion& motion, double time, Vec3& xi, double dt,
                                       ForceTorque& ft) {
    const Vec3 arm = -(p.radius[i] - 0.5 * delta) * n;
    Vec3 v_rel = p.velocity[i] + p.angular_velocity[i].cross(arm);
    Vec3 v_wall = Vec3::Zero();
    if (motion.moving()) {
        v_wall = motion.point_velocity(p.position[i] + arm, time);
        v_rel -= v_wall;
    }
    // A wall is infinitely large and heavy: R* = r and m* = m, without the four divisions of
    // HertzMindlinCoefficients::from(pair, r, inf, m, inf) (which gives the same to round-off).
    const HertzMindlinCoefficients c{pair.Y_star, pair.G_star, p.radius[i],
                                     p.mass[i],   pair.beta,   pair.mu};
    const ContactResult r = hertz_mindlin(c, ContactKinematics{delta, n, v_rel}, xi, dt);
    ft.force[i] += r.force_on_a;
    ft.torque[i] += arm.cross(r.force_on_a);
    return WallContactOutcome{r.force_on_a, r.energy, r.dissipation, r.force_on_a.dot(v_wall)};
}

}  // namespace fiberdem
