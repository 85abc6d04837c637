// The sphere–sphere contact term against STYLE.md §7: its forces are minus the gradient of its
// energy (the Hertz energy in the centres; the tangential spring 1/2 k_t |xi|^2 in the slip of
// the contact point, at a frozen overlap), a rigid rotation of a colliding cluster rotates every
// force and torque and keeps the energy, a permutation of the spheres' storage (which swaps i
// and j of many pairs) changes nothing but the labels, and the forces and torques balance.

#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>

#include "lib/contact/sphere_contact_term.hpp"
#include "tests/lib/term_checks.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

constexpr double radius_a = 1.0e-3, radius_b = 1.5e-3;    // [m]
constexpr double density_a = 2500.0, density_b = 1200.0;  // [kg/m^3]
constexpr double dt = 1.0e-6;                             // [s]
// e = 1: no dashpots (beta = 0), so that the force is the elastic one alone.
const ContactMaterial elastic_a{1.0e7, 0.3, 1.0, 0.5};
const ContactMaterial elastic_b{3.0e7, 0.4, 1.0, 0.7};

SphereContactTerm term(const std::vector<ContactMaterial>& m) {
    return SphereContactTerm(m, nullptr, 0.3e-3, 1.0);
}

// Sphere a (radius radius_a, material 0) overlapping sphere b (radius_b, material 1) by delta along
// the unit vector n from b to a, at rest.
Particles pair(const Vec3& n, double delta) {
    Particles p;
    p.add(Vec3(0.4e-3, -0.2e-3, 0.1e-3), radius_a, density_a, 0, 0);
    p.add(p.position[0] - (radius_a + radius_b - delta) * n, radius_b, density_b, 1, 1);
    return p;
}

// 27 spheres of radii 0.9..1.1 mm on a lattice of 1.95 mm, two materials, random velocities and
// spins: many overlapping, moving pairs, some of them sliding (mu = 0.3, 0.5).
Particles cluster(Random& rng) {
    Particles p;
    for (int k = 0; k < 27; ++k) {
        const Vec3 x = 1.95e-3 * Vec3(k % 3, (k / 3) % 3, k / 9) + rng.vector(0.05e-3);
        p.add(x, rng.uniform(0.9e-3, 1.1e-3), k % 3 == 0 ? density_a : density_b, k, k % 2);
        p.velocity[k] = rng.vector(0.3);
        p.angular_velocity[k] = rng.vector(300.0);
    }
    return p;
}
const std::vector<ContactMaterial> damped{{1.0e7, 0.3, 0.5, 0.3}, {3.0e7, 0.4, 0.7, 0.5}};

// Two evaluations of a fresh term, the spheres moved by v dt between them: the second sees a
// tangential history built by the first.
Evaluation two_steps(Particles p) {
    SphereContactTerm t = term(damped);
    evaluate(t, p, dt);
    for (std::size_t k = 0; k < p.size(); ++k) p.position[k] += dt * p.velocity[k];
    return evaluate(t, p, dt, dt);
}

}  // namespace

TEST_CASE("sphere contacts: the normal force is minus the gradient of the Hertz energy",
          "[contact][gradient]") {
    // Central differences with h = 1e-4 delta: truncation (h / delta)^2 ~ 1e-8 of the force;
    // round-off 1e-16 U / h ~ 1e-12 of it.
    constexpr double fd_tolerance = 1e-6;
    // Torque of a normal force through both centres: round-off of r F.
    constexpr double round_off = 1e-14;
    Random rng(231);
    for (const double delta : {1e-6, 2e-5, 1e-4}) {
        const Vec3 n = rng.unit_vector();
        const Particles p0 = pair(n, delta);
        const std::vector<ContactMaterial> m{elastic_a, elastic_b};
        const Evaluation e0 = [&] {
            SphereContactTerm t = term(m);
            return evaluate(t, p0, dt);
        }();
        const double F = e0.ft.force[0].norm();
        REQUIRE(F > 0.0);
        const double h = 1e-4 * delta;
        for (std::size_t s = 0; s < 2; ++s)
            for (const Vec3& e : world_axes()) {
                const double dU = central_difference(
                    [&](double x) {
                        Particles p = p0;
                        p.position[s] += x * e;
                        SphereContactTerm t = term(m);  // fresh: xi = 0
                        return evaluate(t, p, dt).energy.potential;
                    },
                    h);
                CHECK(e0.ft.force[s].dot(e) == Approx(-dU).margin(fd_tolerance * F));
                // The energy does not depend on the orientations: no torque.
                CHECK(e0.ft.torque[s].norm() <= round_off * radius_b * F);
            }
    }
}

TEST_CASE(
    "sphere contacts: tangential force and torques are minus the spring energy's gradient "
    "in the slip",
    "[contact][gradient]") {
    // At a frozen overlap the history grows by the contact point's slip v_t dt, so the spring
    // energy 1/2 k_t |xi|^2 of one evaluation from xi = 0 is a function of the velocities; its
    // gradient in v dt is minus the tangential force, in omega dt minus the torque. The energy
    // is quadratic in the slip: central differences are exact but for the round-off of the
    // Hertz energy (~1e3 times the spring's) over h: ~1e-10 of the force.
    constexpr double fd_tolerance = 1e-7;
    Random rng(232);
    const std::vector<ContactMaterial> m{elastic_a, elastic_b};
    for (int trial = 0; trial < 4; ++trial) {
        const Vec3 n = rng.unit_vector();
        const double delta = rng.uniform(5e-6, 5e-5);
        Particles p0 = pair(n, delta);
        // Slips of about 1 % of the overlap: the spring k_t |xi| stays below mu F_n (sticking).
        const double v = 0.01 * delta / dt;
        for (std::size_t s = 0; s < 2; ++s) {
            p0.velocity[s] = rng.vector(v);
            p0.angular_velocity[s] = rng.vector(v / radius_b);
        }
        const Evaluation e0 = [&] {
            SphereContactTerm t = term(m);
            return evaluate(t, p0, dt);
        }();
        const Vec3 F_t = e0.ft.force[0] - e0.ft.force[0].dot(n) * n;
        REQUIRE(F_t.norm() > 1e-3 * e0.ft.force[0].norm());
        const double scale = e0.ft.force[0].norm();
        const double h = 1e-3 * v;
        for (std::size_t s = 0; s < 2; ++s)
            for (const Vec3& e : world_axes()) {
                const Vec3 e_t = e - e.dot(n) * n;  // tangential part of the slip
                const double dU_dv = central_difference(
                    [&](double x) {
                        Particles p = p0;
                        p.velocity[s] += x * e_t;
                        SphereContactTerm t = term(m);
                        return evaluate(t, p, dt).energy.potential;
                    },
                    h);
                CHECK(e0.ft.force[s].dot(e_t) == Approx(-dU_dv / dt).margin(fd_tolerance * scale));
                const double dU_dw = central_difference(
                    [&](double x) {
                        Particles p = p0;
                        p.angular_velocity[s] += x / radius_b * e;
                        SphereContactTerm t = term(m);
                        return evaluate(t, p, dt).energy.potential;
                    },
                    h);
                CHECK(e0.ft.torque[s].dot(e) ==
                      Approx(-dU_dw * radius_b / dt).margin(fd_tolerance * scale * radius_b));
            }
    }
}

TEST_CASE("sphere contacts: a rigid rotation rotates every force and torque and keeps the energy",
          "[contact][invariance]") {
    // Round-off of sums of a few contact forces, taken in another order when the cell list
    // finds the pairs in another order.
    constexpr double round_off = 1e-12;
    Random rng(233);
    const Particles p = cluster(rng);
    const Evaluation e0 = two_steps(p);
    REQUIRE(e0.energy.potential > 0.0);
    const double F = max_norm(e0.ft.force), T = max_norm(e0.ft.torque);
    for (int trial = 0; trial < 3; ++trial) {
        const Mat3 R = rng.rotation().toRotationMatrix();
        const Vec3 c = rng.vector(0.01);
        const Evaluation e1 = two_steps(rotated(p, R, c));
        for (std::size_t k = 0; k < p.size(); ++k) {
            CHECK((e1.ft.force[k] - R * e0.ft.force[k]).norm() <= round_off * F);
            CHECK((e1.ft.torque[k] - R * e0.ft.torque[k]).norm() <= round_off * T);
        }
        CHECK(e1.energy.potential == Approx(e0.energy.potential).epsilon(round_off));
        CHECK(e1.energy.dissipation == Approx(e0.energy.dissipation).epsilon(1e-9));
    }
}

TEST_CASE("sphere contacts: permuting the spheres' storage swaps i and j and changes only labels",
          "[contact][invariance]") {
    constexpr double round_off = 1e-12;  // sums of a few forces in another order
    Random rng(234);
    const Particles p = cluster(rng);
    const Evaluation e0 = two_steps(p);
    const double F = max_norm(e0.ft.force), T = max_norm(e0.ft.torque);
    for (int trial = 0; trial < 3; ++trial) {
        const std::vector<std::size_t> perm = permutation(p.size(), rng);
        const Evaluation e1 = two_steps(permuted(p, perm));
        for (std::size_t k = 0; k < p.size(); ++k) {
            CHECK((e1.ft.force[perm[k]] - e0.ft.force[k]).norm() <= round_off * F);
            CHECK((e1.ft.torque[perm[k]] - e0.ft.torque[k]).norm() <= round_off * T);
        }
        CHECK(e1.energy.potential == Approx(e0.energy.potential).epsilon(round_off));
    }
}

TEST_CASE("sphere contacts: forces sum to zero and torques plus r x F to zero about any point",
          "[contact][balance]") {
    // Both spheres' torques act at the same contact point (the middle of the overlap), so the
    // balance holds to the round-off of the sums.
    constexpr double round_off = 1e-12;
    Random rng(235);
    const Particles p = cluster(rng);
    const Evaluation e = two_steps(p);
    const double F = max_norm(e.ft.force);
    REQUIRE(F > 0.0);
    Vec3 sum = Vec3::Zero();
    for (const Vec3& f : e.ft.force) sum += f;
    CHECK(sum.norm() <= round_off * F);
    for (const Vec3& o : {Vec3(Vec3::Zero()), Vec3(0.1, -0.2, 0.3)}) {
        Vec3 moment = Vec3::Zero();
        for (std::size_t k = 0; k < p.size(); ++k)
            moment +=
                e.ft.torque[k] + (p.position[k] + dt * p.velocity[k] - o).cross(e.ft.force[k]);
        CHECK(moment.norm() <= round_off * F * (0.01 + o.norm()));
    }
}
