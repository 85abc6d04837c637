#pragma once
// Hertz–Mindlin contact with tangential history and Coulomb friction, as LIGGGHTS `hertz` +
// `tangential history` (DESIGN.md §4, docs/contact_model.md). Value types only: the caller owns
// the history.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "lib/contact/contact_material.hpp"
#include "lib/math.hpp"

namespace fiberdem {

/// The part of the coefficients that depends on the two materials only. Built once per pair of
/// materials: the restitution calibration (an ODE solve, ~1 ms) runs here, never per contact.
struct HertzMindlinPair {
    double Y_star;     ///< 1/Y* = (1-nu_a^2)/E_a + (1-nu_b^2)/E_b [Pa]
    double G_star;     ///< 1/G* = 2(2-nu_a)(1+nu_a)/E_a + 2(2-nu_b)(1+nu_b)/E_b [Pa]
    double beta;       ///< damping parameter <= 0 that gives the pair restitution sqrt(e_a e_b)
    double mu;         ///< friction coefficient sqrt(mu_a mu_b) [-]
    double k_c = 0.0;  ///< cohesion energy density sqrt(k_c,a k_c,b) [J/m^3] (sphere_pair)

    static HertzMindlinPair from_materials(const ContactMaterial& a, const ContactMaterial& b);
};

/// Pair coefficients of one contact: the material pair and the two bodies (a wall: r = m = inf;
/// a fixed sphere: m = inf).
struct HertzMindlinCoefficients {
    double Y_star;  ///< [Pa]
    double G_star;  ///< [Pa]
    double R_star;  ///< effective radius r_a r_b / (r_a + r_b) [m]
    double m_star;  ///< effective mass m_a m_b / (m_a + m_b) [kg]
    double beta;    ///< damping parameter <= 0 (calibrated, hertz_beta_for_restitution)
    double mu;      ///< friction coefficient [-]

    static HertzMindlinCoefficients from(const HertzMindlinPair& pair, double r_a, double r_b,
                                         double m_a, double m_b);
    /// Convenience for tests and one-off use: solves the restitution calibration every call.
    static HertzMindlinCoefficients from(const ContactMaterial& a, const ContactMaterial& b,
                                         double r_a, double r_b, double m_a, double m_b);
};

/// The members of HertzMindlinCoefficients for W contacts at once (S = LanesOf<W>).
template <class S>
struct HertzMindlinCoefficientsOf {
    S Y_star, G_star, R_star, m_star, beta, mu;
};

/// Pair coefficients for every pair of n materials (symmetric), built once at assembly.
class HertzMindlinPairTable {
  public:
    HertzMindlinPairTable() = default;
    explicit HertzMindlinPairTable(const std::vector<ContactMaterial>& materials);
    const HertzMindlinPair& operator()(std::size_t a, std::size_t b) const {
        return pairs_[a * n_ + b];
    }
    std::size_t size() const { return n_; }

  private:
    std::size_t n_ = 0;
    std::vector<HertzMindlinPair> pairs_;
};

/// The pair of a wall material with each sphere material, indexed by sphere material.
std::vector<HertzMindlinPair> wall_pairs(const ContactMaterial& wall,
                                         const std::vector<ContactMaterial>& sphere_materials);

/// Geometry and kinematics of one contact, from body a's side: n points from b to a. S is
/// double, or LanesOf<W> (lib/simd/lanes.hpp) for W contacts at once.
template <class S>
struct ContactKinematicsOf {
    using V = Eigen::Matrix<S, 3, 1>;
    S delta;  ///< overlap [m], > 0 in contact
    V n;      ///< unit normal, from b towards a
    V v_rel;  ///< velocity of a's contact point relative to b's [m/s]
    /// n times any positive length l, and l^2: for two spheres the centre difference, from which
    /// n is made. The history's rotation uses it, so that it need not wait for n's square root
    /// and division (the longest chain of the contact).
    V n_long = n;
    S n_long2 = 1.0;
};
using ContactKinematics = ContactKinematicsOf<double>;

template <class S>
struct ContactResultOf {
    using V = Eigen::Matrix<S, 3, 1>;
    V force_on_a = V::Zero();  ///< [N], applied at the contact point
    S energy = 0.0;            ///< Hertz elastic energy + tangential spring energy [J]
    S dissipation = 0.0;  ///< power lost to damping and sliding [W]; the tangential part is the
                          ///< balance of the incremental spring, briefly < 0 when its stiffness
                          ///< grows with the overlap
};
using ContactResult = ContactResultOf<double>;

/// Evaluates the contact and advances the tangential history xi [m] by one step dt [s]:
/// xi is rotated onto the current tangent plane, incremented by v_t dt, and rescaled when the
/// Coulomb limit |F_t| <= mu F_n is reached. The normal force F_n >= 0 never attracts.
/// C: HertzMindlinCoefficients, or the same members as S for W contacts. Without branches, so
/// that W contacts take one path: every choice is an if_greater (a > b ? x : y, lane by lane).
/// Inline: it runs inside the contact loops, compiled for the CPU (lib/cpu_dispatch.hpp).
/// attraction [N] >= 0: a conservative normal pull (cohesion) subtracted from the clamped normal
/// force; +0 changes no bit.
template <class S = double, class C>
[[gnu::always_inline]] inline ContactResultOf<S> hertz_mindlin(const C& c,
                                                               const ContactKinematicsOf<S>& k,
                                                               Eigen::Matrix<S, 3, 1>& xi,
                                                               double dt,
                                                               const S& attraction = S(0.0)) {
    using V = Eigen::Matrix<S, 3, 1>;
    using std::sqrt;
    const S zero = 0.0, one = 1.0;
    ContactResultOf<S> out;
    const S sqrt_Rd = sqrt(c.R_star * k.delta);
    const S S_n = 2.0 * c.Y_star * sqrt_Rd;
    const S S_t = 8.0 * c.G_star * sqrt_Rd;
    const S k_n = 4.0 / 3.0 * c.Y_star * sqrt_Rd;
    const S k_t = S_t;
    const S gamma_n = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * sqrt(S_n * c.m_star);
    const S gamma_t = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * sqrt(S_t * c.m_star);

    const S v_n = k.v_rel.dot(k.n);
    const V v_t = k.v_rel - v_n * k.n;

    // Normal: elastic + damping; no attraction (the damping is calibrated for this clamp, so
    // that a normal impact still rebounds with the requested restitution).
    const S F_elastic = k_n * k.delta;
    const S F_pushing = F_elastic - gamma_n * v_n;
    const S F_n = if_greater(F_pushing, zero, F_pushing, zero);
    // Power the normal force takes out of the relative motion beyond the elastic energy's rate:
    // gamma_n v_n^2, or F_elastic v_n while the clamp holds F_n at zero.
    const S normal_dissipation = (F_elastic - F_n) * v_n;

    // Tangential history: onto the current tangent plane (keeping its length), then advance.
    // The spring's energy at the previous step, with the stiffness at the previous overlap
    // delta + v_n dt, closes the energy balance below. Squared lengths throughout: the common
    // path (sticking) takes two square roots here, not four.
    const S xi_len2 = xi.squaredNorm();
    const S delta_old = k.delta + v_n * dt;
    const S U_t_old =
        dt > 0.0 ? S(0.5 * 8.0 * c.G_star *
                     sqrt(c.R_star * if_greater(delta_old, zero, delta_old, zero)) * xi_len2)
                 : zero;
    // Its part along the normal is (xi . n_long) / l^2 n_long; what remains has the squared
    // length proj2 / l^2. A history that turned by more than 89.9 degrees in one step keeps no
    // direction worth rescaling: it is dropped.
    const S xi_l = xi.dot(k.n_long);
    const S len2_l2 = xi_len2 * k.n_long2;
    const S proj2 = len2_l2 - xi_l * xi_l;
    const S keep = if_greater(proj2, 1e-6 * len2_l2, sqrt(len2_l2 / proj2), zero);
    xi = keep * (xi - (xi_l / k.n_long2) * k.n_long) + v_t * S(dt);

    V F_t = -k_t * xi - gamma_t * v_t;
    const S F_t_max = c.mu * F_n;
    const S F_t_len2 = F_t.squaredNorm();
    const S F_t_max2 = F_t_max * F_t_max;
    // Sliding (F_t_len2 > F_t_max2): the force is capped at Coulomb (dashpot included), and the
    // spring saturates: it keeps its direction and holds at most the capped force. (LIGGGHTS
    // caps only the spring and lets the dashpot exceed mu F_n; resetting the spring to the whole
    // capped force instead would, at a small overlap where the dashpot dominates, stretch it to
    // mu F_n / k_t ~ delta^(-1/4).) Sticking multiplies both by one, which changes no bit.
    F_t *= if_greater(F_t_len2, F_t_max2, F_t_max / sqrt(F_t_len2), one);
    const S spring = k_t * sqrt(xi.squaredNorm());
    xi *= if_greater(F_t_len2, F_t_max2, if_greater(spring, F_t_max, F_t_max / spring, one), one);
    const S U_t = 0.5 * k_t * xi.squaredNorm();
    // Tangential dissipation: the power the tangential force takes out of the relative motion,
    // less the rate of the spring's energy. The incremental Mindlin spring is not conservative
    // (its stiffness follows the overlap, and sliding resets it), so this balance, not the
    // dashpot and friction alone, is what keeps kinetic + elastic + dissipated constant.
    // Without a step (dt = 0): the instantaneous dashpot or friction power.
    const S tangential_dissipation =
        dt > 0.0 ? S(-F_t.dot(v_t) - (U_t - U_t_old) / dt)
                 : if_greater(F_t_len2, F_t_max2, S(-F_t.dot(v_t)), S(gamma_t * v_t.squaredNorm()));
    out.dissipation = normal_dissipation + tangential_dissipation;
    out.force_on_a = (F_n - attraction) * k.n + F_t;
    out.energy = 0.4 * k_n * (k.delta * k.delta) + U_t;
    return out;
}

}  // namespace fiberdem
