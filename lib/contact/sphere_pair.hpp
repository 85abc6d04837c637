#pragma once
// One sphere–sphere contact (DESIGN.md §4): the kinematics of the pair (overlap, normal, lever
// arms to the contact point, the relative velocity there, R* and m* with fixed spheres) and the
// Hertz–Mindlin force. A pure function of the two spheres and the pair's history, templated on
// the number type like the bond's evaluate (S = double, or LanesOf<W> for W pairs at once): the
// contact loop (sphere_contact_term.cpp), the reference loop (reference_contacts.hpp) and the
// tests call this one function.

#include "lib/contact/hertz_mindlin.hpp"
#include "lib/math.hpp"

namespace fiberdem {

/// What the pair evaluation reads of one sphere.
template <class S>
struct SphereOf {
    using V = Eigen::Matrix<S, 3, 1>;
    V v;          ///< velocity [m/s]
    V omega;      ///< angular velocity [rad/s]
    S r;          ///< radius [m]
    S m;          ///< mass [kg]
    S fixed = 0;  ///< 1 when the sphere is fixed (infinitely heavy), else 0
};

/// What a touching pair gives its spheres, and its energy bookkeeping.
template <class S>
struct SpherePairResultOf {
    using V = Eigen::Matrix<S, 3, 1>;
    V force_on_i;   ///< [N]; sphere j gets -force_on_i
    V torque_on_i;  ///< [N m]
    V torque_on_j;  ///< [N m]
    S energy;       ///< Hertz elastic + tangential spring + cohesion energy [J]
    S dissipation;  ///< [W] (ContactResult::dissipation)
    S delta;        ///< overlap [m]
};

using SpherePairResult = SpherePairResultOf<double>;

/// Spheres i and j with centre difference d = x_i - x_j and dist2 = |d|^2 (touching: dist2 <
/// (r_i + r_j)^2; the caller's test and this evaluation must see the same overlap). pair: the
/// material pair's coefficients (Y*, G*, beta, mu, k_c, of type S). Advances the pair's
/// tangential history xi [m] by one step dt [s].
///
/// Cohesion (LIGGGHTS `cohesion sjkr`): an attraction k_c A_c along the normal, A_c = pi a^2
/// the area of the circle where the two spheres' surfaces intersect,
/// a^2 = (R^2 - d^2)(d^2 - dr^2) / (4 d^2) with R = r_i + r_j, dr = r_i - r_j, d = |x_i - x_j|.
/// It is conservative, with energy U_c = -k_c pi/4 delta^2 ((2R + d)/3 - dr^2/d) (the integral
/// of k_c A_c from d to R, in a form without cancellation). k_c = 0 changes no bit.
///
/// Both lever arms end at the middle of the overlap, arm_i = -(r_i - delta/2) n and
/// arm_j = +(r_j - delta/2) n, the same point seen from both centres, so that the torques
/// conserve angular momentum exactly. A fixed sphere counts as infinitely heavy (two fixed
/// spheres never meet: the contact loops skip them).
template <class S, class Pair>
[[gnu::always_inline]] inline SpherePairResultOf<S> sphere_pair(
    const Pair& pair, const SphereOf<S>& i, const SphereOf<S>& j, const Eigen::Matrix<S, 3, 1>& d,
    const S& dist2, Eigen::Matrix<S, 3, 1>& xi, double dt) {
    using V = Eigen::Matrix<S, 3, 1>;
    using std::sqrt;
    const S r_sum = i.r + j.r;
    const S dist = sqrt(dist2);
    const S delta = r_sum - dist;
    const S inv_dist = S(1.0) / dist;
    const V n_ji = inv_dist * d;  // one division, not three
    const V arm_i = -(i.r - 0.5 * delta) * n_ji;
    const V arm_j = (j.r - 0.5 * delta) * n_ji;
    const V v_rel = i.v + i.omega.cross(arm_i) - j.v - j.omega.cross(arm_j);
    // R* = r_i r_j / (r_i + r_j) and m* = m_i m_j / (m_i + m_j) from one division.
    const S m_sum = i.m + j.m;
    const S q = S(1.0) / (r_sum * m_sum);
    const S m_star = if_greater(i.fixed, S(0.5), j.m,
                                if_greater(j.fixed, S(0.5), i.m, S(i.m * j.m * r_sum * q)));
    const HertzMindlinCoefficientsOf<S> c{pair.Y_star, pair.G_star, i.r * j.r * m_sum * q,
                                          m_star,      pair.beta,   pair.mu};
    const S dr = i.r - j.r;
    const S dr2 = dr * dr;
    const S F_coh =
        pair.k_c * (S(pi / 4.0) * (r_sum * r_sum - dist2) * (dist2 - dr2) * (inv_dist * inv_dist));
    const S U_coh = -(pair.k_c * (S(pi / 4.0) * (delta * delta) *
                                  ((S(2.0) * r_sum + dist) * S(1.0 / 3.0) - dr2 * inv_dist)));
    const ContactResultOf<S> res =
        hertz_mindlin<S>(c, ContactKinematicsOf<S>{delta, n_ji, v_rel, d, dist2}, xi, dt, F_coh);
    return {res.force_on_a,
            arm_i.cross(res.force_on_a),
            res.force_on_a.cross(arm_j),
            res.energy + U_coh,
            res.dissipation,
            delta};
}

}  // namespace fiberdem
