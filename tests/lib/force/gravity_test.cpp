// Uniform gravity against its formulas (STYLE.md §7): F = m g on every sphere, no torque, the
// external potential -sum m g.x, whose gradient the force is, by hand on two spheres.

#include "lib/force/gravity.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "tests/lib/term_checks.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

// Round-off of m g and of a dot product of three terms.
constexpr double round_off = 1e-15;

const Vec3 g(0.5, -1.0, -9.81);  // [m/s^2]: not along an axis

Particles two_spheres() {
    Particles p;
    p.add(Vec3(0.01, 0.02, -0.03), 1.0e-3, 2500.0, 0, 0);
    p.add(Vec3(-0.2, 0.0, 0.5), 2.0e-3, 1000.0, 1, 0);
    p.velocity[1] = Vec3(1.0, 2.0, 3.0);  // gravity does not see velocities
    p.angular_velocity[1] = Vec3(5.0, 0.0, 0.0);
    return p;
}

}  // namespace

TEST_CASE("gravity: F = m g, no torque and potential -m g.x on two spheres by hand",
          "[force][gravity]") {
    const Particles p = two_spheres();
    GravityTerm term(g);
    const Evaluation e = evaluate(term, p, 1e-6);
    const double m0 = 2500.0 * 4.0 / 3.0 * pi * 1.0e-9;  // [kg]
    const double m1 = 1000.0 * 4.0 / 3.0 * pi * 8.0e-9;  // [kg]
    const Vec3 F0 = m0 * Vec3(0.5, -1.0, -9.81), F1 = m1 * Vec3(0.5, -1.0, -9.81);
    CHECK((e.ft.force[0] - F0).norm() <= round_off * F0.norm());
    CHECK((e.ft.force[1] - F1).norm() <= round_off * F1.norm());
    CHECK(e.ft.torque[0] == Vec3::Zero());
    CHECK(e.ft.torque[1] == Vec3::Zero());
    // -m g.x: sphere 0: -m0 (0.5 * 0.01 + 1.0 * 0.02 + 9.81 * 0.03) with the signs of g and x,
    // i.e. -m0 (0.005 - 0.02 + 0.2943); sphere 1: -m1 (0.5 * -0.2 + 0 - 9.81 * 0.5).
    const double U = -m0 * (0.005 - 0.02 + 0.2943) - m1 * (-0.1 - 4.905);
    CHECK(e.energy.external == Approx(U).epsilon(round_off * 10));
    CHECK(e.energy.potential == 0.0);
    CHECK(e.energy.dissipation == 0.0);
    CHECK(e.energy.work == 0.0);
}

TEST_CASE("gravity: the force is minus the gradient of the potential", "[force][gravity]") {
    // The potential is linear in x: central differences are exact but for round-off of
    // U ~ 0.05 m g over h = 1e-6 m.
    constexpr double fd_tolerance = 1e-8;
    const Particles p0 = two_spheres();
    GravityTerm term(g);
    const Evaluation e0 = evaluate(term, p0, 1e-6);
    for (std::size_t s = 0; s < p0.size(); ++s)
        for (const Vec3& e : world_axes()) {
            const double dU = central_difference(
                [&](double x) {
                    Particles p = p0;
                    p.position[s] += x * e;
                    return evaluate(term, p, 1e-6).energy.external;
                },
                1e-6);
            CHECK(e0.ft.force[s].dot(e) ==
                  Approx(-dU).margin(fd_tolerance * e0.ft.force[s].norm()));
        }
}

TEST_CASE("gravity: many spheres in any storage order get m g each and the summed potential",
          "[force][gravity]") {
    constexpr double sum_round_off = 1e-13;  // a sum of 1000 terms in another order
    Random rng(261);
    Particles p;
    for (int k = 0; k < 1000; ++k) p.add(rng.vector(0.1), rng.uniform(0.5e-3, 1e-3), 2000.0, k, 0);
    GravityTerm term(g);
    const Evaluation e = evaluate(term, p, 1e-6);
    double U = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        CHECK(e.ft.force[k] == p.mass[k] * g);
        U -= p.mass[k] * g.dot(p.position[k]);
    }
    double scale = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) scale += std::abs(p.mass[k] * g.dot(p.position[k]));
    CHECK(std::abs(e.energy.external - U) <= sum_round_off * scale);
    const std::vector<std::size_t> perm = permutation(p.size(), rng);
    const Evaluation e1 = evaluate(term, permuted(p, perm), 1e-6);
    for (std::size_t k = 0; k < p.size(); ++k) CHECK(e1.ft.force[perm[k]] == e.ft.force[k]);
    CHECK(std::abs(e1.energy.external - U) <= sum_round_off * scale);
}
