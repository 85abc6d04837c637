#pragma once
// The time loop of `fiberdem run` (DESIGN.md §5): steps, outputs, checkpoints, a stop asked by
// a signal, and divergence; then the last state written.

#include <optional>
#include <string>

#include "app/run.hpp"
#include "app/run_outputs.hpp"
#include "app/run_setup.hpp"
#include "app/stop_signal.hpp"

namespace fiberdem::app {

/// How the loop ended, and what the run's record reports of it.
struct LoopResult {
    RunStatus status = RunStatus::completed;  ///< completed, interrupted or diverged
    std::string failure;                      ///< a divergence: what happened and a dt that works
    double setup_seconds = 0.0;               ///< from the start of the run to the loop's
    double loop_seconds = 0.0;
    double output_seconds_in_loop = 0.0;
    /// Work counters for the performance report: bond and contact evaluations over the run.
    double bond_updates = 0.0, contact_updates = 0.0, wall_contact_updates = 0.0;
    double rebuild_before_loop = 0.0;  ///< neighbour-list time before the loop [s]
};

/// Runs `run` from its first step to its last (or a stop or divergence), writing every output
/// and checkpoint into `out`. SIGINT and SIGTERM ask for a stop from the first step on: the
/// loop installs `stop_signals`, and the caller keeps them until the run's record is written.
LoopResult run_time_loop(const RunOptions& opt, RunSetup& run, RunOutputs& out,
                         std::optional<StopSignals>& stop_signals);

}  // namespace fiberdem::app
