#pragma once
// Helpers shared by the verification cases: ladders of time steps, a sampled time loop and number
// formatting.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "app/verify/verify_case.hpp"
#include "lib/simulation.hpp"

namespace fiberdem::app {

/// `rungs` fractions of the critical step, halving from `first`: first, first/2, first/4, ...
inline std::vector<double> halving_ladder(double first, int rungs) {
    std::vector<double> f;
    for (int k = 0; k < rungs; ++k) f.push_back(std::ldexp(first, -k));
    return f;
}

/// Runs `samples` blocks of dt_sample / dt steps and returns the largest value of
/// measure(time) at the ends of the blocks. Every rung of a halving ladder samples at the same
/// times when dt_sample is the coarsest rung's step. A non-finite measure, or a run that the
/// Simulation finds diverging, gives an infinite error.
template <class Measure>
RungOutcome sampled_run(Simulation& sim, double dt, double dt_sample, long samples,
                        Measure&& measure) {
    const long every = std::max(1L, std::lround(dt_sample / dt));
    Stopwatch clock;
    double error = 0.0;
    for (long s = 0; s < samples; ++s) {
        clock.start();
        for (long k = 0; k < every; ++k) sim.step();
        clock.stop();
        const double e = measure(sim.time());
        if (!std::isfinite(e) || sim.divergence()) {
            error = std::numeric_limits<double>::infinity();
            break;
        }
        error = std::max(error, e);
    }
    return {error, static_cast<long>(sim.steps()), clock.seconds()};
}

/// x with `precision` significant digits.
inline std::string fmt_g(double x, int precision = 3) {
    std::ostringstream s;
    s.precision(precision);
    s << x;
    return s.str();
}

}  // namespace fiberdem::app
