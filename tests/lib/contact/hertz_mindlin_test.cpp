// Hertz–Mindlin contact (DESIGN.md §4, LIGGGHTS hertz + tangential history): coefficients and
// forces by hand, the energy as the integral of the normal force, and the Coulomb cap.

#include "lib/contact/hertz_mindlin.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "lib/contact/hertz_restitution.hpp"

using namespace fiberdem;

namespace {

// Round-off of a handful of flops.
constexpr double round_off = 1e-13;

const ContactMaterial glass{1.0e7, 0.3, 0.5, 0.4};
const ContactMaterial rubber{5.0e7, 0.25, 0.8, 0.3};
constexpr double r_a = 1.0e-3, r_b = 2.0e-3;  // [m]
constexpr double m_a = 1.0e-5, m_b = 8.0e-5;  // [kg]

HertzMindlinCoefficients pair() {
    return HertzMindlinCoefficients::from(glass, rubber, r_a, r_b, m_a, m_b);
}

}  // namespace

TEST_CASE("hertz mindlin: pair coefficients by hand", "[contact][hertz]") {
    const HertzMindlinCoefficients c = pair();
    CHECK(
        c.Y_star ==
        Approx(1.0 / ((1.0 - 0.3 * 0.3) / 1.0e7 + (1.0 - 0.25 * 0.25) / 5.0e7)).epsilon(round_off));
    CHECK(c.G_star == Approx(1.0 / (2.0 * (2.0 - 0.3) * (1.0 + 0.3) / 1.0e7 +
                                    2.0 * (2.0 - 0.25) * (1.0 + 0.25) / 5.0e7))
                          .epsilon(round_off));
    CHECK(c.R_star == Approx(1.0e-3 * 2.0e-3 / 3.0e-3).epsilon(round_off));
    CHECK(c.m_star == Approx(1.0e-5 * 8.0e-5 / 9.0e-5).epsilon(round_off));
    // Pair restitution sqrt(0.5 * 0.8) = sqrt(0.4); beta calibrated for the model without
    // attraction (hertz_restitution_test.cpp checks the calibration).
    CHECK(c.beta == hertz_beta_for_restitution(std::sqrt(0.4)));
    CHECK(c.mu == Approx(std::sqrt(0.4 * 0.3)).epsilon(round_off));

    // A wall is r = m = inf: the sphere's own radius and mass remain.
    constexpr double inf = std::numeric_limits<double>::infinity();
    const auto w = HertzMindlinCoefficients::from(glass, rubber, r_a, inf, m_a, inf);
    CHECK(w.R_star == Approx(r_a).epsilon(round_off));
    CHECK(w.m_star == Approx(m_a).epsilon(round_off));
}

TEST_CASE("hertz mindlin: a static overlap gives F = 4/3 Y* sqrt(R*) delta^(3/2) along n",
          "[contact][hertz]") {
    const HertzMindlinCoefficients c = pair();
    const Vec3 n = Vec3(1.0, -2.0, 0.5).normalized();
    const double delta = 2.0e-6;
    Vec3 xi = Vec3::Zero();
    const ContactResult r = hertz_mindlin(c, {delta, n, Vec3::Zero()}, xi, 1e-6);
    const double F = 4.0 / 3.0 * c.Y_star * std::sqrt(c.R_star) * std::pow(delta, 1.5);
    CHECK((r.force_on_a - F * n).norm() <= round_off * F);
    // U = 8/15 Y* sqrt(R*) delta^(5/2), the integral of F.
    CHECK(r.energy == Approx(8.0 / 15.0 * c.Y_star * std::sqrt(c.R_star) * std::pow(delta, 2.5))
                          .epsilon(round_off));
    CHECK(r.dissipation == 0.0);
    CHECK(xi == Vec3::Zero());
}

TEST_CASE("hertz mindlin: the normal force is minus the energy gradient", "[contact][hertz]") {
    // Central differences, h = 1e-6 delta: O(h^2) truncation, 1e-10 cancellation.
    constexpr double gradient_tol = 1e-7;
    const HertzMindlinCoefficients c = pair();
    const Vec3 n = Vec3::UnitZ();
    for (const double delta : {1e-7, 1e-6, 1e-5}) {
        const double h = 1e-6 * delta;
        Vec3 xi = Vec3::Zero();
        const double U_plus = hertz_mindlin(c, {delta + h, n, Vec3::Zero()}, xi, 0.0).energy;
        const double U_minus = hertz_mindlin(c, {delta - h, n, Vec3::Zero()}, xi, 0.0).energy;
        const double F = hertz_mindlin(c, {delta, n, Vec3::Zero()}, xi, 0.0).force_on_a.dot(n);
        CHECK((U_plus - U_minus) / (2.0 * h) == Approx(F).epsilon(gradient_tol));
    }
}

TEST_CASE("hertz mindlin: normal damping is gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*)",
          "[contact][hertz][damping]") {
    const HertzMindlinCoefficients c = pair();
    const Vec3 n = Vec3::UnitZ();
    const double delta = 2.0e-6, v_n = -0.3;  // approaching
    Vec3 xi = Vec3::Zero();
    const ContactResult r = hertz_mindlin(c, {delta, n, v_n * n}, xi, 1e-6);
    const double S_n = 2.0 * c.Y_star * std::sqrt(c.R_star * delta);
    const double gamma_n = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(S_n * c.m_star);
    const double F_n = 4.0 / 3.0 * c.Y_star * std::sqrt(c.R_star * delta) * delta - gamma_n * v_n;
    CHECK(gamma_n > 0.0);
    CHECK(r.force_on_a.dot(n) == Approx(F_n).epsilon(round_off));
    CHECK(r.dissipation == Approx(gamma_n * v_n * v_n).epsilon(round_off));

    // Separating fast, the dashpot would pull: the normal force is clamped at zero instead, and
    // the power lost is the elastic force's work on the separation, F_elastic v_n.
    const ContactResult pulling = hertz_mindlin(c, {delta, n, 100.0 * n}, xi, 1e-6);
    CHECK(pulling.force_on_a.dot(n) == 0.0);
    CHECK(pulling.dissipation ==
          Approx(4.0 / 3.0 * c.Y_star * std::sqrt(c.R_star * delta) * delta * 100.0)
              .epsilon(round_off));
}

TEST_CASE("hertz mindlin: tangential spring with history and the Coulomb cap",
          "[contact][hertz][friction]") {
    const HertzMindlinCoefficients c = pair();
    const Vec3 n = Vec3::UnitZ();
    const double delta = 2.0e-6, dt = 1e-7;
    const double k_n = 4.0 / 3.0 * c.Y_star * std::sqrt(c.R_star * delta);
    const double k_t = 8.0 * c.G_star * std::sqrt(c.R_star * delta);
    const double gamma_t = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(k_t * c.m_star);

    SECTION("sticking: F_t = -k_t xi - gamma_t v_t with xi = v_t dt") {
        const Vec3 v_t(1e-3, 0.0, 0.0);
        Vec3 xi = Vec3::Zero();
        const ContactResult r = hertz_mindlin(c, {delta, n, v_t}, xi, dt);
        CHECK((xi - v_t * dt).norm() <= round_off * v_t.norm() * dt);
        const Vec3 F_t = -k_t * v_t * dt - gamma_t * v_t;
        REQUIRE(F_t.norm() < c.mu * k_n * delta);  // really sticking
        CHECK((r.force_on_a - (k_n * delta * n + F_t)).norm() <= round_off * k_n * delta);
    }
    SECTION("sliding: |F_t| = mu F_n and the spring holds the capped force") {
        const Vec3 v_t(0.0, 2.0, 0.0);
        Vec3 xi(0.0, 1e-5, 0.0);
        const ContactResult r = hertz_mindlin(c, {delta, n, v_t}, xi, dt);
        const double F_n = r.force_on_a.dot(n);
        const Vec3 F_t = r.force_on_a - F_n * n;
        CHECK(F_n == Approx(k_n * delta).epsilon(round_off));
        CHECK(F_t.norm() == Approx(c.mu * F_n).epsilon(round_off));
        CHECK(F_t.normalized().dot(-v_t.normalized()) == Approx(1.0).epsilon(round_off));
        CHECK((-k_t * xi - F_t).norm() <= round_off * F_t.norm());
        // Dissipated: the friction power less the rate of the spring's energy, which the
        // reset from |xi| = 1e-5 m to mu F_n / k_t released within the step.
        const double U_before = 0.5 * k_t * 1e-5 * 1e-5;
        const double U_after = 0.5 * sqr(c.mu * F_n) / k_t;
        CHECK(r.dissipation ==
              Approx(-F_t.dot(v_t) - (U_after - U_before) / dt).epsilon(round_off));
    }
    SECTION("the history is turned onto the current tangent plane, keeping its length") {
        // Short enough to stick: k_t |xi| well below mu k_n delta.
        const double xi_len = 0.1 * c.mu * k_n * delta / k_t;
        Vec3 xi(xi_len, 0.0, 0.0);
        const Vec3 tilted = Vec3(0.1, 0.0, 1.0).normalized();
        hertz_mindlin(c, {delta, tilted, Vec3::Zero()}, xi, dt);
        CHECK(std::abs(xi.dot(tilted)) <= round_off * xi_len);
        CHECK(xi.norm() == Approx(xi_len).epsilon(round_off));
    }
}
