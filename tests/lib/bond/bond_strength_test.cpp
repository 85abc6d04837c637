// Strength-based breakage (Potyondy & Cundall 2004): a pair pulled at constant speed breaks at
// the strain sigma_t / Y*, one twisted at constant rate at the twist that makes tau = tau_s; the
// elastic loads the criterion reads are the evaluator's own, the same in lanes and scalar; the
// break is recorded with its cause, place and energy.

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/simd/lanes.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

constexpr double r = 0.5e-3;      // [m]
constexpr double s_0 = 1.0e-3;    // touching spheres [m]
constexpr double s_max = 1.9e-3;  // far beyond the strength's strain [m]

/// `pairs` separate two-sphere fibers along y, each from x = 0 to x = s_0 (more than one run of
/// lanes plus a rest for the scalar kernel), of one material with the given strengths.
struct Pairs {
    Particles p;
    Bonds bonds;
};

Pairs pairs_of(std::size_t pairs, double sigma_t, double tau_s) {
    FiberMaterial m{1.0e7, 0.3, 0.0, 0.0};
    m.sigma_t = sigma_t;
    m.tau_s = tau_s;
    Pairs f;
    for (std::size_t k = 0; k < pairs; ++k) {
        const double y = 3.0e-3 * static_cast<double>(k);
        f.p.add(Vec3(0.0, y, 0.0), r, 1000.0, static_cast<std::int32_t>(k), 0);
        f.p.add(Vec3(s_0, y, 0.0), r, 1000.0, static_cast<std::int32_t>(k), 0);
        REQUIRE_FALSE(create_fiber_bonds(f.p, {m}, {2 * k, 2, false, s_max, false}, f.bonds));
    }
    return f;
}

TermEnergy evaluate_all(Pairs& f, bool bending, double time) {
    ForceTorque ft;
    ft.reset(f.p.size());
    return bending ? accumulate_bond_forces<true, false, true>(f.p, f.bonds, ft, time)
                   : accumulate_bond_forces<false, false, true>(f.p, f.bonds, ft, time);
}

}  // namespace

TEST_CASE("a pair pulled at constant speed breaks at the strain sigma_t / Y*", "[bond][strength]") {
    const double sigma_t = 2.0e4;  // [Pa]: strain 2.0e4 / Y* = 3.64e-3
    for (const bool bending : {false, true}) {
        Pairs f = pairs_of(9, sigma_t, 1.0e30);
        const BondCoefficients& c = f.bonds.coeff(0);
        REQUIRE(c.has_strength());
        const double expected = sigma_t / c.Y_star;  // T/A = Y* A (s - s_0)/s_0 / A
        const double v = 1.1e-3, dt = 1.0e-6;        // pull speed [m/s], step [s]
        double strain_at_break = -1.0, s_at_break = 0.0;
        TermEnergy e;
        for (int step = 0; step < 10000 && f.bonds.broken == 0; ++step) {
            const double t = step * dt;
            for (std::size_t k = 0; k < f.p.size(); k += 2) {
                f.p.position[k + 1].x() = s_0 + v * t;
                f.p.velocity[k + 1] = Vec3(v, 0.0, 0.0);
            }
            e = evaluate_all(f, bending, t);
            if (f.bonds.broken > 0) {
                s_at_break = s_0 + v * t;
                strain_at_break = v * t / s_0;
            }
        }
        // Every pair breaks in the first step past the strength, in tension, whatever the kernel.
        REQUIRE(f.bonds.broken == 9);
        CHECK(f.bonds.broken_by[int(BreakCause::tension)] == 9);
        CHECK(strain_at_break >= expected);
        CHECK(strain_at_break - expected <= v * dt / s_0 * (1.0 + 1e-9));
        // The record: each bond once, at the contact point, with the energy it held (this
        // state's: accumulate_bond_forces knows no step to go back by).
        const std::vector<BondBreak> breaks = f.bonds.take_breaks();
        REQUIRE(breaks.size() == 9);
        CHECK(f.bonds.breaks.empty());
        const double k_n = f.bonds.stiffness(0).k_n;
        const double u_now = 0.5 * k_n * (s_at_break - s_0) * (s_at_break - s_0);
        double released = 0.0;
        for (std::size_t k = 0; k < breaks.size(); ++k) {
            const BondBreak& b = breaks[k];
            CHECK(b.cause == BreakCause::tension);
            CHECK(b.time == Approx(strain_at_break * s_0 / v).epsilon(1e-12));
            const Vec3 x_i = f.p.position[f.bonds.i[b.bond]];
            const Vec3 x_j = f.p.position[f.bonds.j[b.bond]];
            CHECK((b.position - 0.5 * (x_i + x_j)).norm() < 1e-15);
            CHECK(b.energy == Approx(u_now).epsilon(1e-9));
            released += b.energy;
        }
        CHECK(e.released == Approx(released).epsilon(1e-12));
        CHECK(e.potential == 0.0);
    }
}

TEST_CASE("a pair twisted at constant rate breaks in shear at tau_s", "[bond][strength]") {
    const double tau_s = 3.0e3;  // [Pa]
    Pairs f = pairs_of(5, 1.0e30, tau_s);
    const BondCoefficients& c = f.bonds.coeff(0);
    const double k_tw = f.bonds.stiffness(0).k_tw;
    // Pure twist about the bond axis x: no shear of the contact points, M_tw = k_tw sin(phi)
    // (U = 2 k_tw sin^2(phi/2)), tau = M_tw r* / J.
    const double J = 2.0 * c.I_area;
    const double expected = std::asin(tau_s * J / (c.r_star * k_tw));
    REQUIRE(expected < 0.5);
    const double rate = 10.0, dt = 1.0e-5;  // [rad/s], [s]
    double phi_at_break = -1.0;
    for (int step = 0; step < 100000 && f.bonds.broken == 0; ++step) {
        const double phi = rate * step * dt;
        for (std::size_t k = 1; k < f.p.size(); k += 2)
            f.p.orientation[k] = Quat(Eigen::AngleAxisd(phi, Vec3::UnitX()));
        evaluate_all(f, true, step * dt);
        if (f.bonds.broken > 0) phi_at_break = phi;
    }
    REQUIRE(f.bonds.broken == 5);
    CHECK(f.bonds.broken_by[int(BreakCause::shear)] == 5);
    CHECK(phi_at_break >= expected);
    CHECK(phi_at_break - expected <= rate * dt * (1.0 + 1e-9));
}

TEST_CASE("the criterion's loads are the evaluator's elastic forces, in lanes as in scalar",
          "[bond][strength]") {
    Random rng(2204);
    for (int trial = 0; trial < 20; ++trial) {
        const RandomBond b = random_bond(rng, 0.05, 0.2, 0.1);
        const BondResult s = evaluate<true, false, true, double, true>(b.c, b.rest, b.ends);
        // Without damping, the observed normal force and moments are the elastic ones.
        CHECK(s.tension == Approx(-s.normal_force).epsilon(1e-12));
        CHECK(s.bending == Approx(s.bending_moment).epsilon(1e-12));
        CHECK(s.twist == Approx(std::abs(s.twist_moment)).epsilon(1e-12));
        // Shear spring: k_t |P(n)(A_j - A_i)|.
        const Vec3 n = (b.ends.x_j - b.ends.x_i).normalized();
        const Vec3 w =
            b.rest.l_j * (b.ends.q_j * b.rest.a_j) - b.rest.l_i * (b.ends.q_i * b.rest.a_i);
        CHECK(s.shear == Approx(b.k.k_t * (w - n.dot(w) * n).norm()).epsilon(1e-12));
        // The same loads in every lane.
        using L = LanesOf<4>;
        const BondRestOf<L> rest{lanes3<L>([&](int) { return b.rest.a_i; }),
                                 lanes3<L>([&](int) { return b.rest.a_j; }),
                                 lanes_q<L>([&](int) { return b.rest.q_rel0; }),
                                 L(b.rest.l_i),
                                 L(b.rest.l_j),
                                 L(b.rest.s_0),
                                 L(b.rest.f_i),
                                 L(b.rest.f_j)};
        const BondEndsOf<L> ends{lanes3<L>([&](int) { return b.ends.x_i; }),
                                 lanes3<L>([&](int) { return b.ends.x_j; }),
                                 lanes3<L>([&](int) { return b.ends.v_i; }),
                                 lanes3<L>([&](int) { return b.ends.v_j; }),
                                 lanes3<L>([&](int) { return b.ends.omega_i; }),
                                 lanes3<L>([&](int) { return b.ends.omega_j; }),
                                 lanes_q<L>([&](int) { return b.ends.q_i; }),
                                 lanes_q<L>([&](int) { return b.ends.q_j; })};
        const BondResultOf<L> l = evaluate<true, false, false, L, true>(b.c, rest, ends);
        for (int k = 0; k < 4; ++k) {
            CHECK(l.tension[k] == Approx(s.tension).epsilon(1e-14));
            CHECK(l.shear[k] == Approx(s.shear).epsilon(1e-14));
            CHECK(l.bending[k] == Approx(s.bending).epsilon(1e-12).margin(1e-20));
            CHECK(l.twist[k] == Approx(s.twist).epsilon(1e-12).margin(1e-20));
        }
    }
}

TEST_CASE("the beam criterion: sigma = T/A + |M_b| r*/I, tau = |F_t|/A + |M_tw| r*/J",
          "[bond][strength]") {
    BondCoefficients c{};
    c.A = 2.0;
    c.I_area = 0.5;
    c.r_star = 1.0;
    c.tensile_strength = 10.0;
    c.shear_strength = 5.0;
    // sigma = 8/2 + 3 * 1/0.5 = 10: breaks in tension (>=).
    CHECK(strength_break(c, 8.0, 0.0, 3.0, 0.0) == int(BreakCause::tension));
    CHECK(strength_break(c, 7.9, 0.0, 3.0, 0.0) == -1);
    // Compression relieves bending: sigma = -4/2 + 6 * 2 = 10.
    CHECK(strength_break(c, -4.0, 0.0, 6.0, 0.0) == int(BreakCause::tension));
    // tau = 6/2 + 2 * 1/1 = 5: shear.
    CHECK(strength_break(c, 0.0, 6.0, 0.0, 2.0) == int(BreakCause::shear));
    CHECK(strength_break(c, 0.0, 6.0, 0.0, 1.9) == -1);
    // Infinite strengths never break.
    c.tensile_strength = c.shear_strength = std::numeric_limits<double>::infinity();
    CHECK_FALSE(c.has_strength());
    CHECK(strength_break(c, 1e300, 1e300, 1e300, 1e300) == -1);
}
