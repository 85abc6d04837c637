// `fiberdem verify` (DESIGN.md §5, §7): the verification cases converge at the order and to the
// tolerance they state, the exact references agree with each other, the critical-step estimate
// lies below the bisected stable step and within 3x of it, and the stability corners stay bounded.

#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>

#include "app/verify/cases.hpp"
#include "app/verify/critical_step_study.hpp"
#include "app/verify/stability_study.hpp"
#include "app/verify/verify_case.hpp"

using namespace fiberdem::app;

namespace {

// Runs the quick ladder of each case and checks what the case states: its finest rung within its
// tolerance, and for a second-order case the observed order between the two finest rungs in
// [1.8, 2.2].
void check_cases(const std::vector<VerifyCase>& cases) {
    for (const VerifyCase& c : cases) {
        const CaseResult r = run_case(c);
        std::cout << "[measured] " << c.name << ": finest dt = " << r.rungs.back().fraction
                  << " dt_c, error " << r.finest_error() << " (tolerance " << c.tolerance
                  << "), order " << r.finest_order() << "\n";
        INFO(c.name << ": error " << r.finest_error() << ", tolerance " << c.tolerance << ", order "
                    << r.finest_order());
        CHECK(r.finest_error() <= c.tolerance);
        if (c.convergence == Convergence::second_order) {
            CHECK(r.finest_order() >= order_lo);
            CHECK(r.finest_order() <= order_hi);
        }
    }
}

}  // namespace

TEST_CASE("verify: two-sphere and chain cases converge at second order within tolerance",
          "[verify]") {
    std::vector<VerifyCase> cases;
    for (const double D : {0.0, 0.1, 1.0, 2.0}) cases.push_back(axial_pair_case(D, true));
    cases.push_back(shear_pair_case(true));
    cases.push_back(unequal_pair_axial_case(true));
    cases.push_back(axial_chain_case(true));
    check_cases(cases);
}

TEST_CASE("verify: the 3-D helix follows its modal solution and conserves energy to O(dt^2)",
          "[verify]") {
    check_cases({modal_case(false, true), modal_case(true, true), energy_drift_case(true)});
}

TEST_CASE(
    "verify: the cantilever settles to the exact discrete static state and rings at its "
    "discrete first frequency",
    "[verify]") {
    check_cases({cantilever_static_case(CantileverLoad::tip, true),
                 cantilever_static_case(CantileverLoad::gravity, true),
                 cantilever_frequency_case(true), tapered_cantilever_case(true)});
}

TEST_CASE(
    "verify: a sphere on a plane wall rebounds as Hertz theory and the requested "
    "restitution say",
    "[verify][contact]") {
    check_cases({hertz_wall_case(HertzMeasure::contact_time, 1.0, true),
                 hertz_wall_case(HertzMeasure::restitution, 1.0, true),
                 hertz_wall_case(HertzMeasure::restitution, 0.5, true)});
}

TEST_CASE("verify: the shear-mode formula is the linearised modal frequency of the pair",
          "[verify]") {
    // The formula is exact for the linearised model; the modal frequency comes from central
    // differences of the forces (Richardson, O(h^4)), so they agree to about 1e-12.
    const ShearFrequencyCheck c = shear_pair_frequencies();
    std::cout << "[measured] shear pair: formula " << c.omega_formula << " rad/s, modal "
              << c.omega_modal << " rad/s\n";
    CHECK(c.omega_modal == Approx(c.omega_formula).epsilon(1e-9));
}

TEST_CASE("verify: the closed-form cantilever is the linear solve of the chain's own stiffness",
          "[verify]") {
    for (const CantileverLoad load : {CantileverLoad::tip, CantileverLoad::gravity}) {
        for (const int N : {5, 20}) {
            const CantileverStaticCheck c = cantilever_static_check(load, N);
            INFO("N = " << N << ": closed form " << c.closed_form << ", solve " << c.linear_solve);
            // Both are exact for the discrete model; the solve inherits the differences' O(1e-12)
            // error times the condition of K.
            CHECK(c.linear_solve == Approx(c.closed_form).epsilon(1e-9));
        }
    }
}

TEST_CASE("verify: the discrete cantilever converges to Timoshenko at second order in s_0/L",
          "[verify][model error]") {
    const auto rows = cantilever_model_errors({5, 10, 20, 40});
    for (const ModelErrorRow& r : rows) {
        std::cout << "[measured] model error " << r.quantity << " N = " << r.spheres << ": vs EB "
                  << r.error_eb << ", vs Timoshenko " << r.error_timoshenko << "\n";
        INFO(r.quantity << ", N = " << r.spheres);
        if (r.quantity == "tip load") {
            // The chain's tip deflection is Timoshenko's (kappa G A = G* A) plus the trapezoid
            // rule's error on the slope, exactly (s_0/L)^2 / 4 of the Euler–Bernoulli part.
            const double eb_share = r.euler_bernoulli / r.timoshenko;
            CHECK(r.error_timoshenko ==
                  Approx(eb_share / (4.0 * r.spheres * r.spheres)).epsilon(1e-6));
        }
        if (r.quantity == "gravity" && r.spheres >= 20) {
            CHECK(r.order_timoshenko >= 1.8);
            CHECK(r.order_timoshenko <= 2.2);
        }
        if (r.quantity == "first frequency") {
            // Against 1.875^2 sqrt(EI/(rho_l L^4)): the discretisation (order 2) and the
            // rotary inertia and shear of the spheres ((r/L)^2, opposite sign) bound it.
            CHECK(r.error_eb <= 0.015);
            if (r.spheres >= 20) CHECK(r.error_eb <= 1e-3);
        }
    }
}

TEST_CASE(
    "verify: the critical-step estimate is below the bisected stable step and above 0.45 "
    "of it for D = 0 ... 100",
    "[verify][time step]") {
    const auto rows = critical_step_study({0.0, 0.01, 0.1, 1.0, 10.0, 100.0}, 3000);
    REQUIRE(rows.size() == 18);
    for (const CriticalStepRow& r : rows) {
        std::cout << "[measured] " << r.system << ", D = " << r.D << ": estimate " << r.dt_estimate
                  << " s, stable " << r.dt_stable << " s, ratio " << r.ratio() << "\n";
        INFO(r.system << ", D = " << r.D << ": estimate / stable = " << r.ratio());
        CHECK(r.ratio() <= 1.0);
        // Measured: 0.50 at the lowest (chain of 8, D >= 1; docs/accuracy.md); 0.45 keeps a
        // margin for the bisection's 0.1 % and fails if the estimate loses a factor 1.1.
        CHECK(r.ratio() >= 0.45);
    }
}

TEST_CASE("verify: the stability corners stay bounded in energy and finish with dt = auto",
          "[verify][stability]") {
    const StabilityGrid grid = corner_stability_grid();
    const auto cells = stability_study(grid);
    REQUIRE(cells.size() == 32);
    int broken = 0;
    for (const StabilityCell& c : cells) {
        INFO("Y = " << c.Y << ", r = " << c.r << ", D = " << c.D << ", mass ratio " << c.mass_ratio
                    << ", " << spacing_name(c.spacing) << ": energy ratio " << c.energy_ratio
                    << ", steps " << c.steps << " " << c.failure);
        CHECK(c.finished);
        CHECK(c.bounded);
        // Verlet's measured energy swings by at most 1/(1 - (omega dt/2)^2) = 4/3 at dt_safety.
        CHECK(c.energy_ratio <= 4.0 / 3.0);
        CHECK(c.steps == grid.steps);
        broken += c.bonds_broken;
    }
    std::cout << "[measured] stability corners: " << cells.size() << " cells bounded, " << broken
              << " bonds broken in the near-break cells\n";
    // The near-break spacing does break bonds: the study covers breakage, not only intact fibers.
    CHECK(broken > 0);
}

TEST_CASE("verify: at 3x the critical step the stability corners are caught diverging",
          "[verify][stability][divergence]") {
    // The same cells at a forced dt = 3 dt_c: the check that passes them at dt = auto must fail
    // every one of them here, or it would not show anything.
    const StabilityGrid grid = corner_stability_grid();
    int cells = 0, by_simulation = 0;
    for (const double Y : grid.Y)
        for (const double r : grid.r)
            for (const double D : grid.D)
                for (const double mu : grid.mass_ratio)
                    for (const Spacing sp : grid.spacing) {
                        const StabilityCell c = stability_cell(Y, r, D, mu, sp, grid.steps, 3.0);
                        INFO("Y = " << Y << ", r = " << r << ", D = " << D << ", mass ratio " << mu
                                    << ", " << spacing_name(sp) << ": energy ratio "
                                    << c.energy_ratio << ", steps " << c.steps);
                        CHECK_FALSE(c.bounded);
                        CHECK(c.energy_ratio > stability_energy_bound);
                        ++cells;
                        by_simulation += c.failure.empty() ? 0 : 1;
                    }
    // Reported, not asserted: how many of them the Simulation's own divergence check stops.
    std::cout << "[measured] forced dt = 3 dt_c: " << cells << " of " << cells
              << " corner cells unbounded; the Simulation's check stopped " << by_simulation
              << "\n";
}
