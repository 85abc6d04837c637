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

#include <cstdint>
#include <type_traits>

#include "lib/bond/bond_coefficients.hpp"
#include "lib/math.hpp"

namespace fiberdem {

/// Rest state of a bond, fixed at creation (body frames of the two spheres). S is double, or
/// LanesOf<W> (lib/simd/lanes.hpp) for W bonds at once.
template <class S>
struct BondRestOf {
    Eigen::Matrix<S, 3, 1> a_i;   ///< unit attachment direction in i's body frame (towards j at
                                  ///< rest); also the bond axis t that twist is measured about
    Eigen::Matrix<S, 3, 1> a_j;   ///< unit attachment direction in j's body frame (towards i)
    Eigen::Quaternion<S> q_rel0;  ///< body_i_from_body_j at rest: q_i^* q_j
    S l_i;                        ///< lever of i: f_i s_0 [m]
    S l_j;                        ///< lever of j: f_j s_0 [m]
    S s_0;                        ///< rest length [m]
    S f_i;  ///< r_i / (r_i + r_j): where the centre line meets the contact plane [-]
    S f_j;  ///< r_j / (r_i + r_j) [-]
};
using BondRest = BondRestOf<double>;

/// The state of the two spheres that a bond reads.
template <class S>
struct BondEndsOf {
    Eigen::Matrix<S, 3, 1> x_i, x_j;          ///< centres [m]
    Eigen::Matrix<S, 3, 1> v_i, v_j;          ///< velocities [m/s]
    Eigen::Matrix<S, 3, 1> omega_i, omega_j;  ///< angular velocities, world frame [rad/s]
    Eigen::Quaternion<S> q_i, q_j;            ///< world_from_body
};
using BondEnds = BondEndsOf<double>;

/// Fully plastic moments of one bond (S = double) or of W bonds (Plastic evaluations).
template <class S>
struct BondYieldOf {
    S M_p;  ///< bending [N m]
    S T_p;  ///< twist [N m]
};

/// What the bond does. Force on i is -force_on_j.
template <class S>
struct BondResultOf {
    using V = Eigen::Matrix<S, 3, 1>;
    V force_on_j = V::Zero();     ///< [N]
    V torque_on_i = V::Zero();    ///< [N m]
    V torque_on_j = V::Zero();    ///< [N m]
    S energy = 0.0;               ///< elastic energy U [J]
    S dissipation = 0.0;          ///< power dissipated by the dashpots, >= 0 [W]
    S length = 0.0;               ///< s = |x_j - x_i| [m]
    double normal_force = 0.0;    ///< F_n, positive = repulsive (compression) [N] (Observe)
    double shear_force = 0.0;     ///< |force on j perpendicular to n| [N] (Observe)
    double bending_moment = 0.0;  ///< |elastic moment on j perpendicular to the axis| [N m]
    double twist_moment = 0.0;    ///< elastic moment on j about the axis [N m] (Observe)
    double strain = 0.0;          ///< (s - s_0) / s_0 [-] (Observe)
    bool broken = false;          ///< s > s_max: no force, the bond is gone for good
    // The elastic springs' loads (Stress only): what the beam strength criterion reads.
    S tension = 0.0;  ///< k_n (s - s_0), positive = tension [N]
    S shear = 0.0;    ///< |k_t s_t| [N]
    S bending = 0.0;  ///< |elastic moment on j perpendicular to the axis| [N m]
    S twist = 0.0;    ///< |elastic moment on j about the axis| [N m]
    // Plastic only: the work of this evaluation's plastic flow (> 0 when the bond yielded), and
    // the rest relative rotation that the flow leaves (q_i^* Delta_e^* q_j).
    S plastic = 0.0;  ///< [J]
    Eigen::Quaternion<S> q_rel0{S(1.0), S(0.0), S(0.0), S(0.0)};
};
using BondResult = BondResultOf<double>;

/// Evaluates one bond (S = double) or W (S = LanesOf<W>; the caller checks breakage from
/// `length`). No loops, indices, allocation, I/O or exceptions. Bending and Damping are chosen
/// once at assembly (bending = off is the seed's plain two-force model); Observe adds the
/// output-only quantities (strain, shear force, moments), which the time loop skips. Always
/// inlined into the bond loop, so that the result never goes through memory.
/// k: the bond's stiffness and damping (BondScalesOf::at of its rest length); s_max: its
/// breaking length (S = double only). Stress adds the elastic loads that the strength criterion
/// reads (tension, shear, bending, twist), branch-free in lanes too. Plastic (with Bending):
/// the bending and twisting moments are capped at yield->M_p, T_p, and the flow beyond them is
/// returned in `plastic` and `q_rel0` (docs/bond_model.md).
template <bool Bending, bool Damping, bool Observe = true, class S = double, bool Stress = false,
          bool Plastic = false>
[[gnu::always_inline]] inline BondResultOf<S> evaluate(const BondStiffnessOf<S>& c, double s_max,
                                                       const BondRestOf<S>& rest,
                                                       const BondEndsOf<S>& e,
                                                       const BondYieldOf<S>* yield = nullptr) {
    static_assert(Bending || !Plastic, "plastic flow needs the bending and twisting springs");
    using V = Eigen::Matrix<S, 3, 1>;
    using Q = Eigen::Quaternion<S>;
    using std::sqrt;
    constexpr bool scalar = std::is_same_v<S, double>;
    BondResultOf<S> out;
    const V d = e.x_j - e.x_i;
    const S s = sqrt(d.squaredNorm());
    out.length = s;
    if constexpr (scalar) {
        if constexpr (Observe) out.strain = (s - rest.s_0) / rest.s_0;
        if (s > s_max) {
            out.broken = true;
            return out;
        }
    }
    const S inv_s = S(1.0) / s;
    const V n = inv_s * d;

    // Normal spring: F_n = k_n (s_0 - s), positive = repulsive; force on j is +F_n n.
    const S k_n = c.k_n;
    S F_n = k_n * (rest.s_0 - s);
    out.energy = S(0.5) * k_n * (s - rest.s_0) * (s - rest.s_0);

    // Shear spring on the mismatch of the two material contact points, s_t = P(n)(A_j - A_i).
    // U_t = 1/2 k_t (|w|^2 - (n.w)^2) with w = A_j - A_i; its gradient w.r.t. x_j is
    // -k_t (n.w)/s s_t, which is the seed's -k_t s_t up to the factor -(n.w)/s = s_0/s + O(s_t^2).
    const V t = e.q_i * rest.a_i;  // the bond axis carried by i, towards j at rest
    const V A_i = rest.l_i * t;
    const V A_j = rest.l_j * (e.q_j * rest.a_j);
    const V w = A_j - A_i;
    const S n_w = n.dot(w);
    const V s_t = w - n_w * n;
    const V k_t_s_t = c.k_t * s_t;
    V force_on_j = (n_w * inv_s) * k_t_s_t;
    out.torque_on_i = A_i.cross(k_t_s_t);
    out.torque_on_j = k_t_s_t.cross(A_j);
    out.energy += S(0.5) * k_t_s_t.dot(s_t);
    if constexpr (Stress) {
        out.tension = -F_n;
        out.shear = sqrt(k_t_s_t.squaredNorm());
    }

    if constexpr (Bending) {
        // Deviation of the relative rotation from its rest value, as a world-frame rotation.
        const Q delta = e.q_j * rest.q_rel0.conjugate() * e.q_i.conjugate();
        S w_d = delta.w();
        V v = delta.vec();
        if constexpr (Plastic) {
            // Return mapping: the bending and twisting parts of v are scaled back so that their
            // spring moments 2 k |v_part| (= k phi to O(phi^3)) stay within M_p and T_p; the
            // rest rotation follows the rest of the deviation. The work of the flow is the
            // capped moment times the plastic increment of 2 |v_part|, M_p (m - M_p)/k, which
            // is the trapezoid rule over a step that is capped at both ends (the energy drop,
            // (m^2 - M_p^2)/(2k), would add (m - M_p)^2/(2k) per step: an O(dt) drift of total).
            const S one(1.0);
            const S v_tw = v.dot(t);
            const V v_b = v - v_tw * t;
            const S v_b2 = v_b.squaredNorm();
            const S m_b = (S(2.0) * c.k_b) * sqrt(v_b2);
            const S m_tw = (S(2.0) * c.k_tw) * sqrt(v_tw * v_tw);
            const S keep_b = if_greater(m_b, yield->M_p, yield->M_p / m_b, one);
            const S keep_tw = if_greater(m_tw, yield->T_p, yield->T_p / m_tw, one);
            v = keep_b * v_b + (keep_tw * v_tw) * t;
            // M_p (m - M_p)/k = 4 k keep (1 - keep) |v_part|^2, finite when M_p is infinite.
            out.plastic = S(4.0) * (c.k_b * (keep_b * (one - keep_b)) * v_b2 +
                                    c.k_tw * (keep_tw * (one - keep_tw)) * (v_tw * v_tw));
            const S w_abs = sqrt(one - v.squaredNorm());
            w_d = if_greater(S(0.0), w_d, -w_abs, w_abs);
            // Delta_e = q_j q_rel0'^* q_i^*: the rest rotation that leaves the capped deviation.
            out.q_rel0 = e.q_i.conjugate() * Q(w_d, -v.x(), -v.y(), -v.z()) * e.q_j;
        }
        const S v_t = v.dot(t);
        // U_rot = 2 k_b (|v|^2 - (v.t)^2) + 2 k_tw (v.t)^2 and g = dU_rot/dv.
        const S k_b = c.k_b;
        const S k_tw_b_v_t = (S(4.0) * (c.k_tw - c.k_b)) * v_t;
        const V g = (S(4.0) * k_b) * v + k_tw_b_v_t * t;
        out.energy += S(2.0) * k_b * v.squaredNorm() + S(0.5) * k_tw_b_v_t * v_t;
        // dv = (w dtheta_j + dtheta_j x v)/2 for a rotation of j, (-w dtheta_i + dtheta_i x v)/2
        // for one of i; t turns with i, which adds the last term to i's torque.
        const V v_x_g = v.cross(g);
        const V w_g = w_d * g;
        const V torque_rot_j = S(-0.5) * (w_g + v_x_g);
        const V torque_rot_i = S(0.5) * (w_g - v_x_g) - k_tw_b_v_t * t.cross(v);
        out.torque_on_i += torque_rot_i;
        out.torque_on_j += torque_rot_j;
        if constexpr (Stress) {
            // |M|^2 - M_tw^2 >= 0 up to round-off, which the guard keeps from the square root.
            const S m_tw = torque_rot_j.dot(t);
            const S m_b2 = torque_rot_j.squaredNorm() - m_tw * m_tw;
            out.twist = sqrt(m_tw * m_tw);
            out.bending = sqrt(if_greater(m_b2, S(0.0), m_b2, S(0.0)));
        }
        if constexpr (Observe && scalar) {
            out.twist_moment = torque_rot_j.dot(t);
            out.bending_moment = (torque_rot_j - out.twist_moment * t).norm();
        }
    }

    if constexpr (Damping) {
        // Dashpots act at the centre-line contact point B (B_i = f_i d from i, B_j = (f_i - 1) d
        // from j) so that they vanish for rigid motion and conserve angular momentum exactly.
        // omega_j x B_j - omega_i x B_i = d x omega_B with omega_B = f_i omega_i + (1-f_i) omega_j.
        const V omega_B = rest.f_i * e.omega_i + (S(1.0) - rest.f_i) * e.omega_j;
        const V dv = e.v_j - e.v_i + d.cross(omega_B);
        const S v_n = dv.dot(n);
        const V v_tan = dv - v_n * n;
        const S d_n = c.d_n, d_t = c.d_t;
        F_n -= d_n * v_n;
        const V F_t_damp = -d_t * v_tan;
        force_on_j += F_t_damp;
        // B x F for both ends from one cross product: B_j x F = (f_i - 1) d x F, B_i x F = f_i d x
        // F.
        const V d_x_F = d.cross(F_t_damp);
        out.torque_on_j += (rest.f_i - S(1.0)) * d_x_F;
        out.torque_on_i -= rest.f_i * d_x_F;
        out.dissipation = d_n * v_n * v_n + d_t * v_tan.squaredNorm();
        if constexpr (Bending) {
            const S d_b = c.d_b, d_tw = c.d_tw;
            const V omega_rel = e.omega_j - e.omega_i;
            const S omega_n = omega_rel.dot(n);
            const V omega_bend = omega_rel - omega_n * n;
            const V torque_damp_j = -d_b * omega_bend - (d_tw * omega_n) * n;
            out.torque_on_j += torque_damp_j;
            out.torque_on_i -= torque_damp_j;
            out.dissipation += d_b * omega_bend.squaredNorm() + d_tw * omega_n * omega_n;
        }
    }

    force_on_j += F_n * n;
    out.force_on_j = force_on_j;
    if constexpr (scalar) {
        out.normal_force = F_n;
        if constexpr (Observe) out.shear_force = (force_on_j - force_on_j.dot(n) * n).norm();
    }
    return out;
}

/// The same for one bond, or W bonds of one coefficient set, from the set and the rest length.
template <bool Bending, bool Damping, bool Observe = true, class S = double, bool Stress = false,
          bool Plastic = false>
[[gnu::always_inline]] inline BondResultOf<S> evaluate(const BondCoefficients& c,
                                                       const BondRestOf<S>& rest,
                                                       const BondEndsOf<S>& e) {
    const BondScales& k = c.scales;
    const BondScalesOf<S> scales{S(k.Y_A), S(k.G_A), S(k.Y_I), S(k.G_J),
                                 S(k.C_n), S(k.C_t), S(k.C_b), S(k.C_tw)};
    const BondYieldOf<S> yield{S(c.M_p), S(c.T_p)};
    return evaluate<Bending, Damping, Observe, S, Stress, Plastic>(scales.at(rest.s_0), c.s_max,
                                                                   rest, e, &yield);
}

/// How a bond broke: beyond maxDistanceBond, or by the beam criterion in tension or shear.
enum class BreakCause : std::uint8_t { stretch = 0, tension = 1, shear = 2 };
inline constexpr int break_causes = 3;
inline const char* name(BreakCause c) {
    return c == BreakCause::stretch ? "stretch" : c == BreakCause::tension ? "tension" : "shear";
}

/// The beam criterion of Potyondy & Cundall (2004) on the elastic loads of a Stress evaluation:
/// sigma = T/A + |M_b| r*/I, tau = |F_t|/A + |M_tw| r*/J (J = 2I). Tension when sigma >=
/// sigma_t, else shear when tau >= tau_s, else nothing (-1).
inline int strength_break(const BondCoefficients& c, double tension, double shear, double bending,
                          double twist) {
    const double sigma = tension / c.A + bending * c.r_star / c.I_area;
    const double tau = shear / c.A + twist * c.r_star / (2.0 * c.I_area);
    if (sigma >= c.tensile_strength) return static_cast<int>(BreakCause::tension);
    if (tau >= c.shear_strength) return static_cast<int>(BreakCause::shear);
    return -1;
}

/// Rest state for a bond created now (keep_original_shape on): zero force and torque exactly.
BondRest rest_from_current(const BondEnds& e, double r_i, double r_j);

/// Rest state whose zero-energy shape is straight (keep_original_shape off): the spheres carry
/// rotation-minimising frames whose body x axis is the local fiber tangent.
BondRest rest_straight(double s_0, double r_i, double r_j);

}  // namespace fiberdem
