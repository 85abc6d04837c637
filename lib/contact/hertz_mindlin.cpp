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
    // Cohesion needs both surfaces: the geometric mean is zero when either has none.
    c.k_c = std::sqrt(a.k_c * b.k_c);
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

}  // namespace fiberdem
