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

/// What one sphere–wall contact (S = double) or W of them (S = LanesOf<W>) give the sphere.
template <class S>
struct WallContactOf {
    using V = Eigen::Matrix<S, 3, 1>;
    V force;                            ///< on the sphere [N]
    V torque;                           ///< on the sphere [N m]
    S energy, dissipation, work_power;  ///< [J], [W], [W] (WallContactOutcome)
};

/// A sphere of radius r, velocity v and angular velocity omega touches the wall with overlap
/// delta [m] > 0 along the unit normal n (from the wall to the sphere centre); the wall's point
/// there moves at v_wall. The contact point is at the middle of the overlap, x - (r - delta/2) n.
/// c: the pair's coefficients, with R* = r and m* = m (a wall is infinitely large and heavy).
/// k_c: the pair's cohesion energy density [J/m^3] (HertzMindlinPair::k_c): an attraction
/// k_c pi (2 r delta - delta^2), the area of the circle where the sphere cuts the wall, with
/// energy -k_c pi (r delta^2 - delta^3/3); 0 changes no bit. Advances the history xi.
template <class S, class C>
[[gnu::always_inline]] inline WallContactOf<S> wall_contact_of(
    const C& c, const S& delta, const Eigen::Matrix<S, 3, 1>& n, const S& r,
    const Eigen::Matrix<S, 3, 1>& v, const Eigen::Matrix<S, 3, 1>& omega,
    const Eigen::Matrix<S, 3, 1>& v_wall, Eigen::Matrix<S, 3, 1>& xi, double dt, const S& k_c) {
    const Eigen::Matrix<S, 3, 1> arm = -(r - 0.5 * delta) * n;
    const Eigen::Matrix<S, 3, 1> v_rel = v + omega.cross(arm) - v_wall;
    const S F_coh = k_c * (S(pi) * ((S(2.0) * r - delta) * delta));
    const S U_coh = -(k_c * (S(pi) * ((r - delta * S(1.0 / 3.0)) * (delta * delta))));
    const ContactResultOf<S> res =
        hertz_mindlin<S>(c, ContactKinematicsOf<S>{delta, n, v_rel}, xi, dt, F_coh);
    return {res.force_on_a, arm.cross(res.force_on_a), res.energy + U_coh, res.dissipation,
            res.force_on_a.dot(v_wall)};
}

/// Sphere i (free) touches the wall with overlap delta [m] > 0 along the unit normal n (from the
/// wall to the sphere centre): wall_contact_of. Adds the force and its torque into ft and
/// advances the history xi. Cost: one hertz_mindlin (about 100 flops) plus the wall velocity
/// when the wall moves.
inline WallContactOutcome wall_contact(const HertzMindlinPair& pair, const Particles& p,
                                       std::size_t i, double delta, const Vec3& n,
                                       const WallMotion& motion, double time, Vec3& xi, double dt,
                                       ForceTorque& ft) {
    const Vec3 v_wall = motion.moving() ? motion.point_velocity(
                                              p.position[i] - (p.radius[i] - 0.5 * delta) * n, time)
                                        : Vec3(Vec3::Zero());
    // R* = r and m* = m, without the four divisions of HertzMindlinCoefficients::from(pair, r,
    // inf, m, inf) (which gives the same to round-off).
    const HertzMindlinCoefficients c{pair.Y_star, pair.G_star, p.radius[i],
                                     p.mass[i],   pair.beta,   pair.mu};
    const WallContactOf<double> o = wall_contact_of<double>(
        c, delta, n, p.radius[i], p.velocity[i], p.angular_velocity[i], v_wall, xi, dt, pair.k_c);
    ft.force[i] += o.force;
    ft.torque[i] += o.torque;
    return WallContactOutcome{o.force, o.energy, o.dissipation, o.work_power};
}

}  // namespace fiberdem
