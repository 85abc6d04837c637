// Background drag against its formulas (STYLE.md §7): F = -c m v, T = -c I omega on every sphere
// by hand, the dissipation c (m v^2 + I omega^2) is minus the power of the drag, and the stable
// step is 1/c.

#include "lib/force/viscous_damping.hpp"

#include <catch2/catch.hpp>

#include "tests/lib/term_checks.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

// Round-off of c m v and of a sum of a few products.
constexpr double round_off = 1e-15;

Particles two_spheres() {
    Particles p;
    p.add(Vec3(0.01, 0.02, -0.03), 1.0e-3, 2500.0, 0, 0);
    p.add(Vec3(-0.2, 0.0, 0.5), 2.0e-3, 1000.0, 1, 0);
    p.velocity[0] = Vec3(0.1, -0.2, 0.3);
    p.angular_velocity[0] = Vec3(10.0, 0.0, -20.0);
    p.velocity[1] = Vec3(0.0, 0.5, 0.0);
    p.angular_velocity[1] = Vec3(0.0, 0.0, 0.0);
    return p;
}

}  // namespace

TEST_CASE("viscous damping: F = -c m v and T = -c I omega on two spheres by hand",
          "[force][damping]") {
    const Particles p = two_spheres();
    ViscousDampingTerm term(3.0);  // c [1/s]
    const Evaluation e = evaluate(term, p, 1e-6);
    const double m0 = 2500.0 * 4.0 / 3.0 * pi * 1.0e-9, I0 = 0.4 * m0 * 1.0e-6;  // [kg], [kg m^2]
    const double m1 = 1000.0 * 4.0 / 3.0 * pi * 8.0e-9;                          // [kg]
    const Vec3 F0 = -3.0 * m0 * Vec3(0.1, -0.2, 0.3);
    const Vec3 T0 = -3.0 * I0 * Vec3(10.0, 0.0, -20.0);
    const Vec3 F1 = -3.0 * m1 * Vec3(0.0, 0.5, 0.0);
    CHECK((e.ft.force[0] - F0).norm() <= round_off * F0.norm());
    CHECK((e.ft.torque[0] - T0).norm() <= round_off * T0.norm());
    CHECK((e.ft.force[1] - F1).norm() <= round_off * F1.norm());
    CHECK(e.ft.torque[1] == Vec3::Zero());
    // c (m v^2 + I omega^2): 3 (m0 (0.01 + 0.04 + 0.09) + I0 (100 + 400)) + 3 m1 0.25.
    const double D = 3.0 * (m0 * 0.14 + I0 * 500.0) + 3.0 * m1 * 0.25;
    CHECK(e.energy.dissipation == Approx(D).epsilon(10 * round_off));
    CHECK(e.energy.potential == 0.0);
    CHECK(e.energy.external == 0.0);
}

TEST_CASE("viscous damping: the dissipation is minus the drag's power, on many spheres",
          "[force][damping]") {
    constexpr double sum_round_off = 1e-13;  // sums of 1000 positive terms in another order
    Random rng(262);
    Particles p;
    for (int k = 0; k < 1000; ++k) {
        p.add(rng.vector(0.1), rng.uniform(0.5e-3, 1e-3), 2000.0, k, 0);
        p.velocity[k] = rng.vector(1.0);
        p.angular_velocity[k] = rng.vector(1000.0);
    }
    ViscousDampingTerm term(7.5);
    const Evaluation e = evaluate(term, p, 1e-6);
    double power = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        CHECK(e.ft.force[k] == -7.5 * p.mass[k] * p.velocity[k]);
        CHECK(e.ft.torque[k] == -7.5 * p.inertia[k] * p.angular_velocity[k]);
        power += e.ft.force[k].dot(p.velocity[k]) + e.ft.torque[k].dot(p.angular_velocity[k]);
    }
    CHECK(e.energy.dissipation == Approx(-power).epsilon(sum_round_off));
}

TEST_CASE("viscous damping: a pure drag is stable below dt = 1/c", "[force][damping]") {
    ViscousDampingTerm term(4.0);
    const auto limits = term.time_step_limits(two_spheres());
    REQUIRE(limits.size() == 1);
    CHECK(limits[0].dt == 1.0 / 4.0);
}
