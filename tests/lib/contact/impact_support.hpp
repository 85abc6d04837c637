#pragma once
// A normal impact run to its end: the restitution and the contact duration measured from the
// overlap and the normal velocity of a Simulation, shared by the sphere–sphere and the wall tests.

#include <cmath>
#include <functional>

#include "lib/math.hpp"
#include "lib/simulation.hpp"

namespace fiberdem::test {

struct MeasuredImpact {
    double restitution = 0.0;  ///< -v_n(after) / v_n(before)
    double duration = 0.0;     ///< time with overlap > 0 [s], crossings interpolated in the step
    bool complete = false;     ///< the contact began and ended within max_time
};

/// Steps `sim` until the contact has begun and ended (or max_time [s]). overlap() [m] > 0 in
/// contact; approach_speed() [m/s] > 0 while approaching. Without other forces both speeds are
/// constant outside the contact, so they are read at the first step after it.
inline MeasuredImpact run_impact(Simulation& sim, const std::function<double()>& overlap,
                                 const std::function<double()>& approach_speed, double max_time) {
    MeasuredImpact m;
    const double v_in = approach_speed();
    double t_in = -1.0;
    double prev = overlap();
    while (sim.time() < max_time) {
        const double t_prev = sim.time();
        sim.step();
        const double now = overlap();
        if (t_in < 0.0 && prev <= 0.0 && now > 0.0) t_in = t_prev + sim.dt() * -prev / (now - prev);
        if (t_in >= 0.0 && prev > 0.0 && now <= 0.0) {
            const double t_out = t_prev + sim.dt() * prev / (prev - now);
            m.duration = t_out - t_in;
            m.restitution = -approach_speed() / v_in;
            m.complete = true;
            return m;
        }
        prev = now;
    }
    return m;
}

/// Undamped Hertz contact duration [s] for effective mass m* [kg], radius R* [m], modulus Y*
/// [Pa], speed v [m/s]: 2 (5/4)^(2/5) (2/5) B(2/5, 1/2) (m*/K)^(2/5) v^(-1/5), K = 4/3 Y* sqrt(R*)
/// (Johnson, Contact Mechanics, §11.4: t_c = 2.868 (m*^2/(R* Y*^2 v))^(1/5)).
inline double hertz_contact_time(double m_star, double R_star, double Y_star, double v) {
    const double K = 4.0 / 3.0 * Y_star * std::sqrt(R_star);
    const double beta_fn = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    return 2.0 * std::pow(1.25, 0.4) * 0.4 * beta_fn * std::pow(m_star / K, 0.4) *
           std::pow(v, -0.2);
}

}  // namespace fiberdem::test
