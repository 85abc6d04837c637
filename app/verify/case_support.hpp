#pragma once
// Helpers shared by the verification cases: ladders of time steps, a sampled time loop and number
// formatting.

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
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

/// A second-order case on the ladder `fractions` of c.dt_critical (set first): the tolerance is
/// scale (omega dt)^2 at the finest rung, Verlet's phase or energy error of a mode of frequency
/// omega [rad/s] times the case's own factor.
inline void second_order_ladder(VerifyCase& c, std::vector<double> fractions, double omega,
                                double scale) {
    c.fractions = std::move(fractions);
    const double dt_fine = c.fractions.back() * c.dt_critical;
    c.tolerance = scale * (omega * dt_fine) * (omega * dt_fine);
    c.convergence = Convergence::second_order;
}

/// Where every rung samples: at the coarsest rung's step dt_sample, `samples` times to cover
/// `duration` [s].
struct Sampling {
    double dt_sample;
    long samples;
};
inline Sampling sampling_over(const VerifyCase& c, double duration) {
    const double dt_sample = c.fractions.front() * c.dt_critical;
    return {dt_sample, static_cast<long>(std::ceil(duration / dt_sample))};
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
