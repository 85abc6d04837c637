#pragma once
// The critical time step against the largest stable one (DESIGN.md §5): for two bonded spheres and
// chains, the largest stable dt found by bisection, against the estimate that dt = "auto" scales
// (lib/bond/bond_time_step.cpp), for damping ratios from 0 to 100.

#include <functional>
#include <string>
#include <vector>

#include "app/verify/small_systems.hpp"

namespace fiberdem::app {

struct CriticalStepRow {
    std::string system;        ///< e.g. "pair", "chain N=8"
    double D = 0.0;            ///< D_n = D_t
    double dt_estimate = 0.0;  ///< the estimated critical step [s]
    std::string mode;          ///< which mode the estimate says governs
    double dt_stable = 0.0;    ///< largest stable dt by bisection [s]
    double ratio() const { return dt_estimate / dt_stable; }
};

/// Whether the system built by `make` stays bounded at step dt [s] for `steps` steps from a random
/// perturbation of size 1e-8 (of s_0, in rad, and the matching rates) of every coordinate:
/// unstable when kinetic + elastic energy exceeds 1e6 times its initial value or turns non-finite.
/// (A stable Verlet run near the limit inflates the measured energy by 1/(1 - (omega dt/2)^2),
/// far below 1e6 except within 1e-6 of the limit.)
bool stays_bounded(const std::function<BondedSystem()>& make, double dt, long steps);

/// Largest dt [s] at which stays_bounded holds, by bisection in log dt from a bracket around
/// dt_guess, to relative precision rel_tol.
double largest_stable_dt(const std::function<BondedSystem()>& make, double dt_guess, long steps,
                         double rel_tol);

/// The systems (pair, chain of 8, chain of 8 with mass ratio 100) for each damping ratio.
std::vector<CriticalStepRow> critical_step_study(const std::vector<double>& damping_ratios,
                                                 long steps);

}  // namespace fiberdem::app
