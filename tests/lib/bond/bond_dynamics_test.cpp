// Dynamics of bonded spheres under the Simulation loop (DESIGN.md §3.2 properties 1 and 2, §7;
// STYLE.md §7.5): momenta conserved to round-off, the axial pair against the exact damped
// oscillator, second-order energy drift when undamped, and an arc that straightens (off) or keeps
// its shape (on).

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/simulation.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

/// Bond term only.
std::vector<std::unique_ptr<ForceTerm>> bond_terms(Bonds& bonds, bool bending, bool damping) {
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(make_bond_term(bonds, bending, damping));
    return terms;
}

double estimated_dt(const Particles& p, const Bonds& bonds, bool bending) {
    const auto limits = bond_time_step_limits(p, bonds, bending);
    REQUIRE(limits.size() == 1);
    return limits[0].dt;
}

}  // namespace

// --- momentum ---

TEST_CASE("bond dynamics: a free fiber conserves linear and angular momentum to round-off",
          "[bond][dynamics][momentum]") {
    // 1000 steps of exact-in-exact-arithmetic updates: each adds O(eps) of the momentum scale, so
    // the drift stays near 1e-13; 1e-12 is the tolerance the design asks for.
    constexpr double momentum_tol = 1e-12;
    Random rng(101);
    const std::vector<FiberMaterial> materials{material_a, material_b};
    // Away from the origin, so that x × m v is large against the change it has to balance.
    Particles p = chain(helix(10, 2.0e-3, 0.5, 0.4e-3, Vec3(5e-3, -3e-3, 2e-3)), 0.5e-3, 1000.0);
    for (std::size_t k = 0; k < p.size(); ++k) {
        p.orientation[k] = rng.rotation();
        p.material[k] = static_cast<std::int32_t>(k % 2);
    }
    Bonds bonds;
    REQUIRE_FALSE(create_fiber_bonds(p, materials, {0, p.size(), false, 1.5e-3, true}, bonds));
    for (std::size_t k = 0; k < p.size(); ++k) {
        p.position[k] += rng.vector(0.02e-3);
        p.orientation[k] = turned(rng.vector(0.1), p.orientation[k]);
        p.velocity[k] = rng.vector(0.05);
        p.angular_velocity[k] = rng.vector(100.0);
    }
    const Momentum before = momentum(p);
    double P_scale = 0.0, L_scale = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        P_scale += p.mass[k] * p.velocity[k].norm();
        L_scale += p.position[k].norm() * p.mass[k] * p.velocity[k].norm() +
                   p.inertia[k] * p.angular_velocity[k].norm();
    }

    const double dt = 0.5 * estimated_dt(p, bonds, true);
    Simulation sim(p, bond_terms(bonds, true, true), dt, 0.0);
    for (int n = 0; n < 1000; ++n) sim.step();
    REQUIRE_FALSE(sim.divergence());
    REQUIRE(bonds.count_intact() == bonds.size());
    // The fiber did deform and dissipate: the test is not of a fiber at rest.
    CHECK(sim.energy().dissipated > 0.1 * sim.energy().total());

    const Momentum after = momentum(p);
    const double dP = (after.linear - before.linear).norm() / P_scale;
    const double dL = (after.angular - before.angular).norm() / L_scale;
    std::cout << "[measured] momentum over 1000 steps: |dP|/P = " << dP << ", |dL|/L = " << dL
              << "\n";
    CHECK(dP <= momentum_tol);
    CHECK(dL <= momentum_tol);
}

// --- two bonded spheres, axial: the damped oscillator ---

namespace {

/// Max over [0, 3 T] of |u(t) - u_exact(t)| / u_0 for two equal bonded spheres stretched by u_0
/// and released, with damping ratio D and step T / steps_per_period.
double axial_pair_error(double D, int steps_per_period) {
    const FiberMaterial m{1.0e7, 0.3, D, D};
    const double s_0 = 1.0e-3;
    Particles p = chain({Vec3::Zero(), Vec3(s_0, 0.0, 0.0)}, 0.5e-3, 1000.0);
    Bonds bonds;
    REQUIRE_FALSE(create_fiber_bonds(p, {m}, {0, 2, false, 1.5 * s_0, true}, bonds));
    const BondStiffness c = bonds.stiffness(0);
    const double m_star = bonds.coeff(0).m_star;

    // The relative coordinate u = s - s_0 obeys m* u'' = -k_n u - d_n u' with
    // d_n = 2 D sqrt(k_n m*): a damped oscillator with omega_0 = sqrt(k_n / m*) and damping ratio
    // D exactly. Motion stays on the axis, so shear, bending and twist never enter.
    const double omega_0 = std::sqrt(c.k_n / m_star);
    REQUIRE(c.d_n / (2.0 * std::sqrt(c.k_n * m_star)) == Approx(D).epsilon(1e-14));
    const double T = 2.0 * pi / omega_0;
    const double dt = T / steps_per_period;
    const double u_0 = 0.01 * s_0;
    p.position[1].x() += u_0;

    auto exact = [&](double t) {
        if (D < 1.0) {
            const double omega_d = omega_0 * std::sqrt(1.0 - D * D);
            return u_0 * std::exp(-D * omega_0 * t) *
                   (std::cos(omega_d * t) + D * omega_0 / omega_d * std::sin(omega_d * t));
        }
        return u_0 * std::exp(-omega_0 * t) * (1.0 + omega_0 * t);  // critical, D = 1
    };

    Simulation sim(p, bond_terms(bonds, true, true), dt, 0.0);
    double err = 0.0;
    for (int n = 0; n < 3 * steps_per_period; ++n) {
        sim.step();
        const double u = (p.position[1] - p.position[0]).norm() - s_0;
        err = std::max(err, std::abs(u - exact(sim.time())));
    }
    REQUIRE_FALSE(sim.divergence());
    return err / u_0;
}

}  // namespace

TEST_CASE("bond dynamics: two bonded spheres follow the exact damped oscillator to O(dt^2)",
          "[bond][dynamics][verification]") {
    // Velocity Verlet's phase error is (omega dt)^2 / 24 per radian; over 3 periods (19 rad) that
    // is 0.8 (omega dt)^2 of the amplitude, so (omega_0 dt)^2 bounds the error at dt = T / 1000.
    const double omega_dt = 2.0 * pi / 1000.0;
    const double error_tol = omega_dt * omega_dt;
    for (const double D : {0.1, 1.0}) {
        const double e1 = axial_pair_error(D, 1000);
        const double e2 = axial_pair_error(D, 2000);
        std::cout << "[measured] axial pair D = " << D << ": max |u - u_exact|/u_0 = " << e1
                  << " (dt = T/1000), " << e2 << " (dt = T/2000), ratio " << e1 / e2 << "\n";
        INFO("D = " << D << ": errors " << e1 << ", " << e2);
        CHECK(e1 <= error_tol);
        CHECK(e1 / e2 > 3.5);  // second order: 4 when dt halves
        CHECK(e1 / e2 < 4.5);
    }
}

// --- undamped energy drift ---

namespace {

/// max |E(t) - E_0| / E_0 over a fixed simulated time for a perturbed undamped fiber, with the
/// step dt_fraction of the estimated critical step.
double undamped_energy_drift(double dt_fraction) {
    const FiberMaterial undamped_a{1.0e7, 0.3, 0.0, 0.0};
    const FiberMaterial undamped_b{3.0e7, 0.4, 0.0, 0.0};
    Random rng(111);  // the same fiber and perturbation at every dt
    Particles p = chain(helix(6, 2.0e-3, 0.5, 0.4e-3, Vec3::Zero()), 0.5e-3, 1000.0);
    for (std::size_t k = 0; k < p.size(); ++k) {
        p.orientation[k] = rng.rotation();
        p.material[k] = static_cast<std::int32_t>(k % 2);
    }
    Bonds bonds;
    REQUIRE_FALSE(
        create_fiber_bonds(p, {undamped_a, undamped_b}, {0, p.size(), false, 1.5e-3, true}, bonds));
    for (std::size_t k = 0; k < p.size(); ++k) {
        p.velocity[k] = rng.vector(0.01);
        p.angular_velocity[k] = rng.vector(20.0);
    }
    const double dt_est = estimated_dt(p, bonds, true);
    const double dt = dt_fraction * dt_est;
    const double t_end = 400.0 * dt_est;
    Simulation sim(p, bond_terms(bonds, true, false), dt, 0.0);
    const double E_0 = sim.energy().total();
    double drift = 0.0;
    while (sim.time() < t_end) {
        sim.step();
        drift = std::max(drift, std::abs(sim.energy().total() - E_0) / E_0);
    }
    REQUIRE_FALSE(sim.divergence());
    return drift;
}

}  // namespace

TEST_CASE("bond dynamics: undamped energy drift is second order in dt",
          "[bond][dynamics][verification]") {
    const double e1 = undamped_energy_drift(0.2);
    const double e2 = undamped_energy_drift(0.1);
    std::cout << "[measured] undamped fiber: max |E - E0|/E0 = " << e1 << " (dt = 0.2 dt_est), "
              << e2 << " (dt = 0.1 dt_est), ratio " << e1 / e2 << "\n";
    INFO("drift " << e1 << " -> " << e2);
    CHECK(e1 / e2 > 3.0);
    CHECK(e1 / e2 < 5.0);
    // And small: at a fifth of the critical step the drift is a few per cent at most.
    CHECK(e1 < 0.05);
}

// --- arc relaxation ---

namespace {

constexpr int arc_spheres = 10;
constexpr double arc_spacing = 1.0e-3;  // chord between neighbours [m]
constexpr double arc_radius = 0.5e-3;   // sphere radius [m]

/// A circular arc of 10 spheres in the xy plane turning by 90 degrees in all, spheres carrying the
/// rotation-minimising frame (body x = tangent by central difference; for a planar curve the
/// frame is the rotation about the plane normal z by the tangent's angle), bonded with damping
/// and bending.
struct Arc {
    Particles p;
    Bonds bonds;
};

Arc make_arc(bool keep_original_shape) {
    const double total_angle = pi / 2;
    const double step = total_angle / (arc_spheres - 1);
    const double R = arc_spacing / (2.0 * std::sin(step / 2));
    std::vector<Vec3> x;
    for (int k = 0; k < arc_spheres; ++k)
        x.push_back(R * Vec3(std::sin(k * step), 1.0 - std::cos(k * step), 0.0));
    Arc a;
    a.p = chain(x, arc_radius, 1000.0);
    for (int k = 0; k < arc_spheres; ++k) {
        const Vec3 tangent = x[std::min(k + 1, arc_spheres - 1)] - x[std::max(k - 1, 0)];
        const double angle = std::atan2(tangent.y(), tangent.x());
        a.p.orientation[k] = Quat(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
    }
    const FiberMaterial m{1.0e7, 0.3, 1.0, 1.0};
    REQUIRE_FALSE(create_fiber_bonds(
        a.p, {m}, {0, a.p.size(), false, 1.5 * arc_spacing, keep_original_shape}, a.bonds));
    return a;
}

double end_to_end(const Particles& p) { return (p.position.back() - p.position.front()).norm(); }

}  // namespace

TEST_CASE("bond dynamics: an arc without keep_original_shape relaxes to a straight fiber",
          "[bond][dynamics][relaxation]") {
    Arc a = make_arc(false);
    const double arc_length = (arc_spheres - 1) * arc_spacing;
    const double start = end_to_end(a.p);
    REQUIRE(start < 0.92 * arc_length);  // 2 R sin(45 deg) / (R pi / 2) = 0.90

    const double dt = 0.5 * estimated_dt(a.p, a.bonds, true);
    Simulation sim(a.p, bond_terms(a.bonds, true, true), dt, 0.0);
    while (sim.time() < 0.1) sim.step();
    REQUIRE_FALSE(sim.divergence());
    const double end = end_to_end(a.p);
    std::cout << "[measured] arc (off): end-to-end / arc length " << start / arc_length << " -> "
              << end / arc_length << " (relative difference " << (end - arc_length) / arc_length
              << ") after " << sim.steps() << " steps\n";
    CHECK(std::abs(end - arc_length) <= 0.01 * arc_length);
    CHECK(a.bonds.count_intact() == a.bonds.size());
}

TEST_CASE("bond dynamics: an arc with keep_original_shape stays exactly as inserted",
          "[bond][dynamics][relaxation]") {
    Arc a = make_arc(true);
    const std::vector<Vec3> x_0 = a.p.position;
    const double arc_length = (arc_spheres - 1) * arc_spacing;

    const double dt = 0.5 * estimated_dt(a.p, a.bonds, true);
    // The fiber starts with zero energy, so round-off (1e-35 J here) would count as energy
    // created; a strain of 1e-6 in one bond stores 1e-12 k_n s_0^2 / 2, far above round-off.
    const double energy_floor = 1e-12 * a.bonds.stiffness(0).k_n * arc_spacing * arc_spacing;
    Simulation sim(a.p, bond_terms(a.bonds, true, true), dt, energy_floor);
    double moved = 0.0;
    while (sim.time() < 0.1) {
        sim.step();
        for (int k = 0; k < arc_spheres; ++k)
            moved = std::max(moved, (a.p.position[k] - x_0[k]).norm());
    }
    REQUIRE_FALSE(sim.divergence());
    std::cout << "[measured] arc (on): largest displacement " << moved / arc_length
              << " of the arc length\n";
    CHECK(moved <= 1e-12 * arc_length);
}

// --- a bond that breaks takes its energy with it ---

namespace {

struct BreakBalance {
    double released = 0.0;  ///< energy booked as released by the breaks / initial total
    double worst = 0.0;     ///< max |total - total_0| / total_0 over the run
    double at_s_max = 0.0;  ///< what the two bonds hold at s = s_max, 1/2 k_n (s_max - s_0)^2 each
};

/// Three spheres in a row, the outer two thrown outwards at 10 m/s, undamped: both bonds break
/// (at 10 % strain, holding part of the kinetic energy), at dt = dt_c * fraction.
BreakBalance break_balance(double fraction) {
    const FiberMaterial m{1.0e7, 0.3, 0.0, 0.0};
    const double s_0 = 1.0e-3;
    Particles p =
        chain({Vec3::Zero(), Vec3(s_0, 0.0, 0.0), Vec3(2 * s_0, 0.0, 0.0)}, 0.5e-3, 1000.0);
    Bonds bonds;
    REQUIRE_FALSE(create_fiber_bonds(p, {m}, {0, 3, false, 1.1 * s_0, true}, bonds));
    p.velocity[0] = Vec3(-10.0, 0.0, 0.0);
    p.velocity[2] = Vec3(10.0, 0.0, 0.0);
    const double dt = fraction * estimated_dt(p, bonds, true);
    Simulation sim(p, bond_terms(bonds, true, false), dt, 0.0);
    const double total_0 = sim.energy().total();
    BreakBalance out;
    for (int n = 0; n < 100000 && bonds.count_intact() > 0; ++n) {
        sim.step();
        out.worst = std::max(out.worst, std::abs(sim.energy().total() - total_0) / total_0);
    }
    REQUIRE(bonds.count_intact() == 0);
    for (int n = 0; n < 10; ++n) sim.step();
    out.worst = std::max(out.worst, std::abs(sim.energy().total() - total_0) / total_0);
    CHECK(sim.energy().elastic == 0.0);
    out.released = sim.energy().broken_bonds / total_0;
    out.at_s_max = 2.0 * 0.5 * bonds.stiffness(0).k_n * sqr(0.1 * s_0) / total_0;
    return out;
}

}  // namespace

TEST_CASE("bond dynamics: the total energy is conserved across a break, to second order in dt",
          "[bond][dynamics][energy][breakage]") {
    const BreakBalance coarse = break_balance(0.1), fine = break_balance(0.05);
    std::cout << "[measured] across two breaks: released " << coarse.released
              << " of the total; |total - total_0| <= " << coarse.worst << " at dt_c / 10, "
              << fine.worst << " at dt_c / 20\n";
    // A large share of the energy leaves with the bonds: without the booking the total would
    // drop by it.
    CHECK(coarse.at_s_max > 0.2);
    // What they held when found beyond s_max: their energy at s_max, give or take the strain of
    // a step (about 5 % of the 10 % at break here).
    CHECK(coarse.released == Approx(coarse.at_s_max).epsilon(0.1));
    CHECK(fine.released == Approx(fine.at_s_max).epsilon(0.1));
    // Conserved as Verlet conserves it: small, and second order (a half step 1/4 the error;
    // 1/3 leaves room for the break landing at another point of the step).
    CHECK(coarse.worst < 1e-2);
    CHECK(fine.worst < coarse.worst / 3.0);
}
