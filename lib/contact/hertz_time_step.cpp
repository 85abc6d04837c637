#include "lib/contact/hertz_time_step.hpp"

#include <cmath>

#include "lib/contact/hertz_restitution.hpp"

namespace fiberdem {

std::vector<TimeStepLimit> hertz_time_step_limits(const std::string& term,
                                                  const HertzMindlinCoefficients& c, double v) {
    // Largest overlap of a Hertz impact at speed v, and the tangent stiffness there.
    const double delta_max =
        std::pow(15.0 * c.m_star * v * v / (16.0 * c.Y_star * std::sqrt(c.R_star)), 0.4);
    const double sqrt_Rd = std::sqrt(c.R_star * delta_max);
    const double S_n = 2.0 * c.Y_star * sqrt_Rd;
    const double omega_n = std::sqrt(S_n / c.m_star);
    const double gamma_n = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(S_n * c.m_star);
    const double zeta_n = gamma_n / (2.0 * std::sqrt(S_n * c.m_star));

    // Tangential: the same damping law on the rotation-softened effective mass m*/3.5.
    constexpr double rotation_factor = 3.5;
    const double k_t = 8.0 * c.G_star * sqrt_Rd;
    const double m_t = c.m_star / rotation_factor;
    const double omega_t = std::sqrt(k_t / m_t);
    const double gamma_t = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(k_t * c.m_star);
    const double zeta_t = gamma_t / (2.0 * std::sqrt(k_t * m_t));

    // Undamped Hertz contact time (3.2181 (m*/K)^(2/5) v^(-1/5), K = 4/3 Y* sqrt(R*)).
    const double K = 4.0 / 3.0 * c.Y_star * std::sqrt(c.R_star);
    const double t_c = hertz_undamped_duration() * std::pow(c.m_star / K, 0.4) * std::pow(v, -0.2);

    return {TimeStepLimit{term, "Hertz normal at impact speed",
                          damped_critical_step(omega_n, zeta_n), omega_n, zeta_n},
            TimeStepLimit{term, "Mindlin tangential with rotation",
                          damped_critical_step(omega_t, zeta_t), omega_t, zeta_t},
            TimeStepLimit{term, "Hertz collision time / 20", t_c / 20.0, 2.0 * pi / t_c, zeta_n}};
}

void keep_smallest(std::vector<TimeStepLimit>& best, const std::vector<TimeStepLimit>& limits) {
    if (best.empty()) {
        best = limits;
        return;
    }
    for (std::size_t k = 0; k < limits.size() && k < best.size(); ++k)
        if (limits[k].dt < best[k].dt) best[k] = limits[k];
}

}  // namespace fiberdem
