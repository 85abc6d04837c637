#include "lib/contact/hertz_mindlin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/contact/hertz_restitution.hpp"

namespace fiberdem {

HertzMindlinPair HertzMindlinPair::from_materials(const ContactMaterial& a,
                                                  const ContactMaterial& b) {
    HertzMindlinPair c{};
    c.Y_star = 1.0 / ((1.0 - sqr(a.nu)) / a.E + (1.0 - sqr(b.nu)) / b.E);
    c.G_star =
        1.0 / (2.0 * (2.0 - a.nu) * (1.0 + a.nu) / a.E + 2.0 * (2.0 - b.nu) * (1.0 + b.nu) / b.E);
    // Pair restitution and friction: geometric means of the two materials. The damping is
    // calibrated for the model without attraction (docs/contact_model.md), not LIGGGHTS' formula.
    c.beta = hertz_beta_for_restitution(std::sqrt(a.e * b.e));
    c.mu = std::sqrt(a.mu * b.mu);
    return c;
}

HertzMindlinCoefficients HertzMindlinCoefficients::from(const HertzMindlinPair& pair, double r_a,
                                                        double r_b, double m_a, double m_b) {
    // A wall is given as r = m = inf; 1/(1/x + 0) keeps the formulas finite.
    return HertzMindlinCoefficients{
        pair.Y_star, pair.G_star, 1.0 / (1.0 / r_a + 1.0 / r_b), 1.0 / (1.0 / m_a + 1.0 / m_b),
        pair.beta,   pair.mu};
}

HertzMindlinCoefficients HertzMindlinCoefficients::from(const ContactMaterial& a,
                                                        const ContactMaterial& b, double r_a,
                                                        double r_b, double m_a, double m_b) {
    return from(HertzMindlinPair::from_materials(a, b), r_a, r_b, m_a, m_b);
}

HertzMindlinPairTable::HertzMindlinPairTable(const std::vector<ContactMaterial>& materials)
    : n_(materials.size()), pairs_(n_ * n_) {
    for (std::size_t a = 0; a < n_; ++a)
        for (std::size_t b = a; b < n_; ++b)
            pairs_[a * n_ + b] = pairs_[b * n_ + a] =
                HertzMindlinPair::from_materials(materials[a], materials[b]);
}

std::vector<HertzMindlinPair> wall_pairs(const ContactMaterial& wall,
                                         const std::vector<ContactMaterial>& sphere_materials) {
    std::vector<HertzMindlinPair> out;
    for (const ContactMaterial& m : sphere_materials)
        out.push_back(HertzMindlinPair::from_materials(m, wall));
    return out;
}

ContactResult hertz_mindlin(const HertzMindlinCoefficients& c, const ContactKinematics& k, Vec3& xi,
                            double dt) {
    ContactResult out;
    const double sqrt_Rd = std::sqrt(c.R_star * k.delta);
    const double S_n = 2.0 * c.Y_star * sqrt_Rd;
    const double S_t = 8.0 * c.G_star * sqrt_Rd;
    const double k_n = 4.0 / 3.0 * c.Y_star * sqrt_Rd;
    const double k_t = S_t;
    const double gamma_n = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(S_n * c.m_star);
    const double gamma_t = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(S_t * c.m_star);

    const double v_n = k.v_rel.dot(k.n);
    const Vec3 v_t = k.v_rel - v_n * k.n;

    // Normal: elastic + damping; no attraction (the damping is calibrated for this clamp, so
    // that a normal impact still rebounds with the requested restitution).
    const double F_elastic = k_n * k.delta;
    const double F_n = std::max(0.0, F_elastic - gamma_n * v_n);
    // Power the normal force takes out of the relative motion beyond the elastic energy's rate:
    // gamma_n v_n^2, or F_elastic v_n while the clamp holds F_n at zero.
    const double normal_dissipation = (F_elastic - F_n) * v_n;

    // Tangential history: onto the current tangent plane (keeping its length), then advance.
    // The spring's energy at the previous step, with the stiffness at the previous overlap
    // delta + v_n dt, closes the energy balance below.
    const double xi_len = xi.norm();
    const double U_t_old = dt > 0.0 ? 0.5 * 8.0 * c.G_star *
                                          std::sqrt(c.R_star * std::max(0.0, k.delta + v_n * dt)) *
                                          sqr(xi_len)
                                    : 0.0;
    xi -= xi.dot(k.n) * k.n;
    const double xi_proj = xi.norm();
    if (xi_proj > 0.0) xi *= xi_len / xi_proj;
    xi += v_t * dt;

    Vec3 F_t = -k_t * xi - gamma_t * v_t;
    const double F_t_max = c.mu * F_n;
    const double F_t_len = F_t.norm();
    const bool sliding = F_t_len > F_t_max;
    if (sliding) {
        // Sliding: the force is capped at Coulomb (dashpot included), and the spring saturates:
        // it keeps its direction and holds at most the capped force. (LIGGGHTS caps only the
        // spring and lets the dashpot exceed mu F_n; resetting the spring to the whole capped
        // force instead would, at a small overlap where the dashpot dominates, stretch it to
        // mu F_n / k_t ~ delta^(-1/4).)
        F_t *= F_t_max / F_t_len;
        const double xi_len_now = xi.norm();
        if (k_t * xi_len_now > F_t_max) xi *= F_t_max / (k_t * xi_len_now);
    }
    const double U_t = 0.5 * k_t * xi.squaredNorm();
    // Tangential dissipation: the power the tangential force takes out of the relative motion,
    // less the rate of the spring's energy. The incremental Mindlin spring is not conservative
    // (its stiffness follows the overlap, and sliding resets it), so this balance, not the
    // dashpot and friction alone, is what keeps kinetic + elastic + dissipated constant.
    // Without a step (dt = 0): the instantaneous dashpot or friction power.
    const double tangential_dissipation =
        dt > 0.0 ? -F_t.dot(v_t) - (U_t - U_t_old) / dt
                 : (sliding ? -F_t.dot(v_t) : gamma_t * v_t.squaredNorm());
    out.dissipation = normal_dissipation + tangential_dissipation;
    out.force_on_a = F_n * k.n + F_t;
    out.energy = 0.4 * k_n * sqr(k.delta) + U_t;
    return out;
}

}  // namespace fiberdem
