// The restitution calibration of the Hertz contact without attraction (docs/contact_model.md):
// the undamped contact time is Hertz's, the calibrated beta reproduces e, and the clamp needs
// more damping than LIGGGHTS' formula, which it approaches as e -> 1.

#include "lib/contact/hertz_restitution.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>

#include "lib/math.hpp"

using namespace fiberdem;

TEST_CASE("hertz restitution: the undamped impact is elastic and lasts 3.2181 impact units",
          "[contact][hertz][restitution]") {
    // The integration's own accuracy (graded RK4, h <= 1e-3): 1e-8.
    constexpr double ode_tol = 1e-8;
    // 2 (5/4)^(2/5) (2/5) B(2/5, 1/2), with B(2/5, 1/2) = Gamma(2/5) Gamma(1/2) / Gamma(9/10).
    const double exact =
        2.0 * std::pow(1.25, 0.4) * 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    CHECK(exact == Approx(3.2181).epsilon(1e-4));
    CHECK(hertz_undamped_duration() == Approx(exact).epsilon(1e-14));
    const HertzImpact i = hertz_impact(0.0);
    CHECK(i.restitution == Approx(1.0).epsilon(ode_tol));
    CHECK(i.duration == Approx(exact).epsilon(ode_tol));
}

TEST_CASE("hertz restitution: the calibrated beta reproduces e, with more damping than LIGGGHTS'",
          "[contact][hertz][restitution]") {
    for (const double e : {0.05, 0.3, 0.5, 0.9, 0.99}) {
        const double beta = hertz_beta_for_restitution(e);
        const double beta_liggghts = std::log(e) / std::sqrt(sqr(std::log(e)) + sqr(pi));
        INFO("e = " << e);
        CHECK(hertz_impact(beta).restitution == Approx(e).epsilon(1e-9));
        // Without the clamp LIGGGHTS' beta is exact; the clamp removes the dashpot's pull at the
        // end of the contact, which raises e, so more damping is needed.
        CHECK(beta < beta_liggghts);
        CHECK(hertz_impact(beta_liggghts).restitution > e);
        std::cout << "[measured] e = " << e << ": beta = " << beta << " (LIGGGHTS " << beta_liggghts
                  << "), LIGGGHTS' beta with the clamp gives e = "
                  << hertz_impact(beta_liggghts).restitution << "\n";
    }
    // e -> 1: the two agree to first order in ln e (the pull is of second order).
    const double e = 0.999;
    CHECK(hertz_beta_for_restitution(e) ==
          Approx(std::log(e) / std::sqrt(sqr(std::log(e)) + sqr(pi))).epsilon(0.01));
    CHECK(hertz_beta_for_restitution(1.0) == 0.0);
}
