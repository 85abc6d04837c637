#pragma once
// The cohesion fiber bond (DESIGN.md §3): normal and shear spring-dashpots of the seed model plus
// bending and twisting resistance, all derived from one elastic energy.
//
//   U = 1/2 k_n (s - s_0)^2 + 1/2 k_t |s_t|^2 + 2 k_b (|v|^2 - (v.t)^2) + 2 k_tw (v.t)^2
//
// s = |x_j - x_i|, n = (x_j - x_i)/s, s_t = P(n)(A_j - A_i) with the body-fixed attachment
// vectors A_i = l_i R_i a_i, A_j = l_j R_j a_j; v is the vector part of the deviation rotation
// Delta = q_j q_rel0^* q_i^* (|v| = sin(phi/2), so 2 k |v|^2 = 1/2 k phi^2 for small phi) and t the
// bond axis carried by sphere i (its attachment direction). v.t is the same whether t is carried by
// i or by j, so U is symmetric in i and j. Forces and torques are the exact negative gradients of
// U, which makes them conserve linear and angular momentum and objective (docs/bond_model.md).
//
// Damping acts on the velocities of the centre-line contact point (shear), the normal velocity,
// and the relative angular velocity (bending, twist): it vanishes for any rigid motion, always
// dissipates, and conserves both momenta exactly.

#include "lib/bond/bond_coefficients.hpp"
#include "lib/math.hpp"

namespace fiberdem {

/// Rest state of a bond, fixed at creation (body frames of the two spheres).
struct BondRest {
    Vec3 a_i;     ///< unit attachment direction in i's body frame (towards j at rest); also the
                  ///< bond axis t that twist is measured about
    Vec3 a_j;     ///< unit attachment direction in j's body frame (towards i at rest)
    Quat q_rel0;  ///< body_i_from_body_j at rest: q_i^* q_j
    double l_i;   ///< lever of i: s_0 r_i / (r_i + r_j) [m]
    double l_j;   ///< lever of j: s_0 r_j / (r_i + r_j) [m]
};

/// The state of the two spheres that a bond reads.
struct BondEnds {
    Vec3 x_i, x_j;          ///< centres [m]
    Vec3 v_i, v_j;          ///< velocities [m/s]
    Vec3 omega_i, omega_j;  ///< angular velocities, world frame [rad/s]
    Quat q_i, q_j;          ///< world_from_body
};

/// What the bond does. Force on i is -force_on_j.
struct BondResult {
    Vec3 force_on_j = Vec3::Zero();   ///< [N]
    Vec3 torque_on_i = Vec3::Zero();  ///< [N m]
    Vec3 torque_on_j = Vec3::Zero();  ///< [N m]
    double energy = 0.0;              ///< elastic energy U [J]
    double dissipation = 0.0;         ///< power dissipated by the dashpots, >= 0 [W]
    double normal_force = 0.0;        ///< F_n, positive = repulsive (compression) [N]
    double shear_force = 0.0;         ///< |force on j perpendicular to n| [N]
    double bending_moment = 0.0;      ///< |elastic moment on j perpendicular to the axis| [N m]
    double twist_moment = 0.0;        ///< elastic moment on j about the axis [N m]
    double strain = 0.0;              ///< (s - s_0) / s_0 [-]
    bool broken = false;              ///< s > s_max: no force, the bond is gone for good
};

/// Evaluates one bond. No loops, indices, allocation, I/O or exceptions. Bending and Damping
/// are chosen once at assembly (bending = off is the seed's plain two-force model); Observe
/// adds the output-only quantities (strain, shear force, moments), which the time loop skips.
template <bool Bending, bool Damping, bool Observe = true>
inline BondResult evaluate(const BondCoefficients& c, const BondRest& rest, const BondEnds& e) {
    BondResult out;
    const Vec3 d = e.x_j - e.x_i;
    const double s = d.norm();
    if constexpr (Observe) out.strain = (s - c.s_0) / c.s_0;
    if (s > c.s_max) {
        out.broken = true;
        return out;
    }
    const Vec3 n = d / s;

    // Normal spring: F_n = k_n (s_0 - s), positive = repulsive; force on j is +F_n n.
    double F_n = c.k_n * (c.s_0 - s);
    out.energy = 0.5 * c.k_n * sqr(s - c.s_0);

    // Shear spring on the mismatch of the two material contact points, s_t = P(n)(A_j - A_i).
    // U_t = 1/2 k_t (|w|^2 - (n.w)^2) with w = A_j - A_i; its gradient w.r.t. x_j is
    // -k_t (n.w)/s s_t, which is the seed's -k_t s_t up to the factor -(n.w)/s = s_0/s + O(s_t^2).
    const Vec3 t = e.q_i * rest.a_i;  // the bond axis carried by i, towards j at rest
    const Vec3 A_i = rest.l_i * t;
    const Vec3 A_j = rest.l_j * (e.q_j * rest.a_j);
    const Vec3 w = A_j - A_i;
    const double n_w = n.dot(w);
    const Vec3 s_t = w - n_w * n;
    const Vec3 k_t_s_t = c.k_t * s_t;
    Vec3 force_on_j = (n_w / s) * k_t_s_t;
    out.torque_on_i = A_i.cross(k_t_s_t);
    out.torque_on_j = -A_j.cross(k_t_s_t);
    out.energy += 0.5 * k_t_s_t.dot(s_t);

    if constexpr (Bending) {
        // Deviation of the relative rotation from its rest value, as a world-frame rotation.
        const Quat delta = e.q_j * rest.q_rel0.conjugate() * e.q_i.conjugate();
        const double w_d = delta.w();
        const Vec3 v = delta.vec();
        const double v_t = v.dot(t);
        // U_rot = 2 k_b (|v|^2 - (v.t)^2) + 2 k_tw (v.t)^2 and g = dU_rot/dv.
        const Vec3 g = 4.0 * c.k_b * (v - v_t * t) + 4.0 * c.k_tw * v_t * t;
        out.energy += 2.0 * c.k_b * (v.squaredNorm() - sqr(v_t)) + 2.0 * c.k_tw * sqr(v_t);
        // dv = (w dtheta_j + dtheta_j x v)/2 for a rotation of j, (-w dtheta_i + dtheta_i x v)/2
        // for one of i; t turns with i, which adds the last term to i's torque.
        const Vec3 v_x_g = v.cross(g);
        const Vec3 torque_rot_j = -0.5 * (w_d * g + v_x_g);
        const Vec3 torque_rot_i =
            0.5 * (w_d * g - v_x_g) - 4.0 * (c.k_tw - c.k_b) * v_t * t.cross(v);
        out.torque_on_i += torque_rot_i;
        out.torque_on_j += torque_rot_j;
        if constexpr (Observe) {
            out.twist_moment = torque_rot_j.dot(t);
            out.bending_moment = (torque_rot_j - out.twist_moment * t).norm();
        }
    }

    if constexpr (Damping) {
        // Dashpots act at the centre-line contact point B (B_i from i, B_j from j, B_j - B_i = -d)
        // so that they vanish for rigid motion and conserve angular momentum exactly.
        const double f_i = rest.l_i / (rest.l_i + rest.l_j);
        const Vec3 B_i = f_i * d;
        const Vec3 B_j = (f_i - 1.0) * d;
        const Vec3 dv = e.v_j - e.v_i + e.omega_j.cross(B_j) - e.omega_i.cross(B_i);
        const double v_n = dv.dot(n);
        const Vec3 v_t = dv - v_n * n;
        F_n -= c.d_n * v_n;
        const Vec3 F_t_damp = -c.d_t * v_t;
        force_on_j += F_t_damp;
        out.torque_on_j += B_j.cross(F_t_damp);
        out.torque_on_i -= B_i.cross(F_t_damp);
        out.dissipation = c.d_n * sqr(v_n) + c.d_t * v_t.squaredNorm();
        if constexpr (Bending) {
            const Vec3 omega_rel = e.omega_j - e.omega_i;
            const Vec3 omega_ax = omega_rel.dot(n) * n;
            const Vec3 omega_bend = omega_rel - omega_ax;
            const Vec3 torque_damp_j = -c.d_b * omega_bend - c.d_tw * omega_ax;
            out.torque_on_j += torque_damp_j;
            out.torque_on_i -= torque_damp_j;
            out.dissipation += c.d_b * omega_bend.squaredNorm() + c.d_tw * omega_ax.squaredNorm();
        }
    }

    force_on_j += F_n * n;
    out.force_on_j = force_on_j;
    out.normal_force = F_n;
    if constexpr (Observe) out.shear_force = (force_on_j - force_on_j.dot(n) * n).norm();
    return out;
}

/// Rest state for a bond created now (keep_original_shape on): zero force and torque exactly.
BondRest rest_from_current(const BondEnds& e, double r_i, double r_j);

/// Rest state whose zero-energy shape is straight (keep_original_shape off): the spheres carry
/// rotation-minimising frames whose body x axis is the local fiber tangent.
BondRest rest_straight(double s_0, double r_i, double r_j);

}  // namespace fiberdem
