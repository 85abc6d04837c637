// The bond network's time-step estimate (DESIGN.md §5) against the exact stability limit of a
// linearised pair, and the divergence check of the Simulation on either side of it.

// GCC 12 reports a false -Wmaybe-uninitialized inside Eigen 3.4's eigen solver when Eigen is not
// a system include (CMake makes it one; a plain -I does not).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Eigenvalues>
#pragma GCC diagnostic pop
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/force/gravity.hpp"
#include "lib/simulation.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

constexpr double fd_step = 1e-6;  // relative to s_0 for displacements, in rad for rotations
// Central differences of exact forces at the rest state: O(h^2) ~ 1e-12 relative, so the
// stiffness matrix is symmetric and its rigid modes vanish to this level.
constexpr double stiffness_tol = 1e-6;

/// (F_i, tau_i, F_j, tau_j) at the ends with generalised coordinate k moved by h (0-2 x_i, 3-5
/// rotation of i, 6-8 x_j, 9-11 rotation of j; rotations world frame, on the left).
Vec12 generalized_force(const BondCoefficients& c, const BondRest& rest, BondEnds e, int k,
                        double h) {
    const Vec3 d = h * Vec3::Unit(k % 3);
    switch (k / 3) {
        case 0:
            e.x_i += d;
            break;
        case 1:
            e.q_i = turned(d, e.q_i);
            break;
        case 2:
            e.x_j += d;
            break;
        default:
            e.q_j = turned(d, e.q_j);
            break;
    }
    const BondResult r = evaluate<true, false>(c, rest, e);
    Vec12 g;
    g << -r.force_on_j, r.torque_on_i, r.force_on_j, r.torque_on_j;
    return g;
}

struct Pair {
    Particles p;
    Bonds bonds;
};

/// Two equal spheres, undamped, bonded at rest with random orientations.
Pair undamped_pair(Random& rng) {
    Pair a;
    const FiberMaterial m{1.0e7, 0.3, 0.0, 0.0};
    a.p = chain({Vec3::Zero(), Vec3(1.0e-3, 0.0, 0.0)}, 0.5e-3, 1000.0);
    a.p.orientation[0] = rng.rotation();
    a.p.orientation[1] = rng.rotation();
    REQUIRE_FALSE(create_fiber_bonds(a.p, {m}, {0, 2, false, 1.5e-3, true}, a.bonds));
    return a;
}

/// Highest angular frequency of the linearised 12-dof pair: sqrt of the largest eigenvalue of
/// M^-1/2 K M^-1/2, K = -d(forces, torques)/d(x, theta) by central differences.
double exact_omega_max(const Pair& a) {
    const BondCoefficients& c = a.bonds.coeff(0);
    const BondRest rest = a.bonds.rest(0);
    const Particles& p = a.p;
    const BondEnds e{p.position[0], p.position[1], Vec3::Zero(),     Vec3::Zero(),
                     Vec3::Zero(),  Vec3::Zero(),  p.orientation[0], p.orientation[1]};
    Mat12 K;
    Vec12 inv_sqrt_mass;
    for (int k = 0; k < 12; ++k) {
        const bool rotation = (k / 3) % 2 == 1;
        const double h = rotation ? fd_step : fd_step * rest.s_0;
        K.col(k) = -(generalized_force(c, rest, e, k, h) - generalized_force(c, rest, e, k, -h)) /
                   (2.0 * h);
        const int sphere = k / 6;
        inv_sqrt_mass[k] = 1.0 / std::sqrt(rotation ? p.inertia[sphere] : p.mass[sphere]);
    }
    const Mat12 A = inv_sqrt_mass.asDiagonal() * K * inv_sqrt_mass.asDiagonal();
    const double asymmetry = (A - A.transpose()).norm() / A.norm();
    CHECK(asymmetry <= stiffness_tol);
    const Eigen::SelfAdjointEigenSolver<Mat12> solver(0.5 * (A + A.transpose()));
    const Vec12 lambda = solver.eigenvalues();  // ascending
    // Six rigid-body modes (3 translations, 3 rotations) have zero frequency.
    for (int k = 0; k < 6; ++k) CHECK(std::abs(lambda[k]) <= stiffness_tol * lambda[11]);
    CHECK(lambda[6] > 1e-3 * lambda[11]);
    return std::sqrt(lambda[11]);
}

}  // namespace

TEST_CASE("bond time step: the estimate for a pair is below the exact limit and within 3x of it",
          "[bond][time step]") {
    Random rng(121);
    const Pair a = undamped_pair(rng);
    const double dt_exact = 2.0 / exact_omega_max(a);  // Verlet: stable for omega dt < 2
    const auto limits = bond_time_step_limits(a.p, a.bonds, true);
    REQUIRE(limits.size() == 1);
    const double dt_est = limits[0].dt;
    std::cout << "[measured] pair time step: estimate " << dt_est << " s, exact " << dt_exact
              << " s, ratio exact/estimate " << dt_exact / dt_est << " (mode " << limits[0].mode
              << ")\n";
    CHECK(dt_est <= dt_exact);
    CHECK(dt_est >= dt_exact / 3.0);
    CHECK(limits[0].zeta == 0.0);
}

TEST_CASE("bond time step: below the estimate a run stays bounded, at 3x critical it diverges",
          "[bond][time step][divergence]") {
    Random rng(122);
    Pair a = undamped_pair(rng);
    const double dt_exact = 2.0 / exact_omega_max(a);
    const double dt_est = bond_time_step_limits(a.p, a.bonds, true).at(0).dt;
    // A random kick excites every mode, the fastest included.
    const std::vector<Vec3> v{rng.vector(0.01), rng.vector(0.01)};
    const std::vector<Vec3> omega{rng.vector(20.0), rng.vector(20.0)};
    auto run = [&](double dt, int steps, double& max_drift) {
        Pair b = a;
        b.p.velocity = v;
        b.p.angular_velocity = omega;
        std::vector<std::unique_ptr<ForceTerm>> terms;
        terms.push_back(make_bond_term(b.bonds, true, false));
        Simulation sim(b.p, std::move(terms), dt, 0.0);
        const double E_0 = sim.energy().total();
        max_drift = 0.0;
        for (int n = 0; n < steps && !sim.divergence(); ++n) {
            sim.step();
            max_drift = std::max(max_drift, std::abs(sim.energy().total() - E_0) / E_0);
        }
        return sim.divergence();
    };

    double drift = 0.0;
    const auto stable = run(0.95 * dt_est, 20000, drift);
    std::cout << "[measured] pair at 0.95 dt_est: max |E - E0|/E0 = " << drift << "\n";
    CHECK_FALSE(stable);
    // Bounded: Verlet's energy error oscillates without growth; near omega dt = 2 it is O(1) of
    // the fastest mode's share, never a doubling.
    CHECK(drift < 0.5);

    const auto unstable = run(3.0 * dt_exact, 1000, drift);
    REQUIRE(unstable);
    std::cout << "[measured] pair at 3 dt_exact: " << *unstable << "\n";
    CHECK_FALSE(unstable->empty());
}

TEST_CASE("divergence check: an unstable pair falling fast is caught as early as one at rest",
          "[bond][divergence]") {
    // Uniform gravity and a common velocity change nothing in the motion relative to the centre
    // of mass, so the check, which watches the internal energy, fires at the same step. The
    // lab-frame check alone has the fall's kinetic energy in its budget: it fires only once the
    // bond broke at maxDistanceBond and the energy it took (booked as released) shows the growth,
    // twice as late (measured: step 57 against 28).
    Random rng(7);
    Pair a = undamped_pair(rng);
    // 1 % above the exact limit: the unstable mode's amplitude grows about 1.3x per step.
    const double dt = 1.01 * 2.0 / exact_omega_max(a);
    // A transverse kick (shear and rotation, not the fastest mode) and a round-off-sized spin.
    const std::vector<Vec3> v{Vec3(0.0, -0.01, 0.0), Vec3(0.0, 0.01, 0.0)};
    const std::vector<Vec3> omega{rng.vector(1e-9), rng.vector(1e-9)};
    auto steps_to_divergence = [&](const Vec3& v_common, const Vec3& g, bool lab_only) {
        Pair b = a;
        for (std::size_t i = 0; i < 2; ++i) {
            b.p.velocity[i] = v[i] + v_common;
            b.p.angular_velocity[i] = omega[i];
        }
        std::vector<std::unique_ptr<ForceTerm>> terms;
        terms.push_back(make_bond_term(b.bonds, true, false));
        terms.push_back(std::make_unique<GravityTerm>(g));
        if (lab_only) terms.push_back(std::make_unique<test::NoForceTerm>());
        Simulation sim(b.p, std::move(terms), dt, 0.0);
        int n = 0;
        while (!sim.divergence() && n < 100000) {
            sim.step();
            ++n;
        }
        return n;
    };
    const Vec3 fall(3.0, -1.0, -30.0);  // [m/s]
    const Vec3 g(0.0, 0.0, -9.81);
    const int at_rest = steps_to_divergence(Vec3::Zero(), Vec3::Zero(), false);
    const int falling = steps_to_divergence(fall, g, false);
    const int falling_lab = steps_to_divergence(fall, g, true);
    std::cout << "[measured] divergence caught at step " << at_rest << " at rest, " << falling
              << " falling at 30 m/s, " << falling_lab << " by the lab-frame check alone\n";
    CHECK(at_rest < 100);
    CHECK(std::abs(falling - at_rest) <= 1);
    CHECK(falling_lab > 3 * falling / 2);
}
