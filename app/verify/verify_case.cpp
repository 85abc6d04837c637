#include "app/verify/verify_case.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fiberdem::app {

namespace {
constexpr double min_timed_s = 0.02;  // repeat a rung until this much time was measured
constexpr int max_repeats = 20;
}  // namespace

CaseResult run_case(const VerifyCase& c) {
    CaseResult result;
    result.spec = c;
    for (const double f : c.fractions) {
        RungResult r;
        r.fraction = f;
        r.dt = f * c.dt_critical;
        r.outcome = c.run(r.dt);
        // Short runs are timed again and the fastest kept: a millisecond is mostly noise.
        double timed = r.outcome.wall_s;
        for (int repeat = 1; timed < min_timed_s && repeat < max_repeats; ++repeat) {
            const RungOutcome again = c.run(r.dt);
            timed += again.wall_s;
            r.outcome.wall_s = std::min(r.outcome.wall_s, again.wall_s);
        }
        r.order = std::numeric_limits<double>::quiet_NaN();
        if (!result.rungs.empty()) {
            const RungResult& prev = result.rungs.back();
            r.order = std::log(prev.outcome.error / r.outcome.error) / std::log(prev.dt / r.dt);
        }
        result.rungs.push_back(r);
    }
    result.within_tolerance = !result.rungs.empty() && std::isfinite(result.finest_error()) &&
                              result.finest_error() <= c.tolerance;
    if (c.convergence == Convergence::second_order) {
        const double p = result.rungs.size() >= 2 ? result.finest_order() : 0.0;
        result.order_ok = p >= order_lo && p <= order_hi;
    }
    return result;
}

}  // namespace fiberdem::app
