#pragma once
// A verification case of `fiberdem verify` (DESIGN.md §7): a small system with an exact
// reference, run at a ladder of time steps that are fractions of the estimated critical step.
// For each rung: the error against the reference, the wall time, the steps and the observed
// order of convergence against the previous rung.

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace fiberdem::app {

/// What one run of a case at one time step gives.
struct RungOutcome {
    double error = 0.0;   ///< against the exact reference, relative [-]
    long steps = 0;       ///< time steps taken
    double wall_s = 0.0;  ///< wall time of the time loop [s], setup and error evaluation excluded
};

/// How the error of a case depends on dt.
enum class Convergence {
    second_order,  ///< smooth: order 2 expected (the order test applies)
    reported,      ///< order measured and reported, not asserted (non-smooth, e.g. Hertz onset)
    none,          ///< static or dt-independent: a smaller dt buys nothing
};

struct VerifyCase {
    std::string name;        ///< e.g. "axial_pair_D0.1"
    std::string system;      ///< what is simulated
    std::string reference;   ///< the exact reference
    std::string measure;     ///< how the error is measured
    double tolerance = 0.0;  ///< bound on the finest rung's error, and where it comes from:
    std::string tolerance_note;
    Convergence convergence = Convergence::second_order;
    double dt_critical = 0.0;                   ///< the estimated critical step of the system [s]
    std::vector<double> fractions;              ///< the ladder dt / dt_critical, coarse to fine
    std::function<RungOutcome(double dt)> run;  ///< one run at step dt [s]
    std::string note;                           ///< extra measured facts, for the report
};

struct RungResult {
    double fraction = 0.0;  ///< dt / dt_critical
    double dt = 0.0;        ///< [s]
    RungOutcome outcome;
    double order = 0.0;  ///< log(e_prev/e)/log(dt_prev/dt); NaN on the first rung
};

struct CaseResult {
    VerifyCase spec;  ///< without its run function's state mattering any more
    std::vector<RungResult> rungs;
    bool within_tolerance = false;  ///< finest rung's error <= tolerance
    bool order_ok = true;           ///< second-order cases: finest order in [1.8, 2.2]
    bool passed() const { return within_tolerance && order_ok; }
    double finest_error() const { return rungs.back().outcome.error; }
    double finest_order() const { return rungs.back().order; }
};

/// The observed order of a second-order case must lie in [order_lo, order_hi].
inline constexpr double order_lo = 1.8;
inline constexpr double order_hi = 2.2;

/// Runs every rung of the case, coarse to fine.
CaseResult run_case(const VerifyCase& c);

/// Seconds elapsed on a steady clock, for the time loops of the cases.
class Stopwatch {
  public:
    void start() { t0_ = Clock::now(); }
    void stop() { total_ += std::chrono::duration<double>(Clock::now() - t0_).count(); }
    double seconds() const { return total_; }

  private:
    using Clock = std::chrono::steady_clock;
    Clock::time_point t0_{};
    double total_ = 0.0;
};

}  // namespace fiberdem::app
