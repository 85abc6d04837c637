#pragma once
// `fiberdem run`: scene -> model -> pipeline -> time loop -> output (DESIGN.md §1, §6).

#include <filesystem>
#include <optional>

namespace fiberdem::app {

struct RunOptions {
    std::filesystem::path scene;
    std::filesystem::path out;       ///< output directory
    bool dry_run = false;            ///< print the pipeline and dt, write nothing
    std::optional<long> steps;       ///< overrides simulation.duration
    std::optional<double> duration;  ///< overrides simulation.duration [s]
    bool progress = true;            ///< progress line on stderr when it is a terminal
    std::optional<int> threads;      ///< threads of the time loop (default: all cores)
    bool overwrite = false;          ///< replace an earlier run in `out` once this one completes
    bool profile = false;            ///< time each part of the step and report the shares
    bool sync_output = false;        ///< write each output state before the loop goes on
    bool fixed_threads = false;      ///< keep `threads` all run (else one while that is faster)
    /// fiberdem resume: continue this run folder from its checkpoint (the scene is the one it
    /// recorded; steps counts steps beyond the checkpoint, duration is the total time).
    std::optional<std::filesystem::path> resume;
};

/// Exit status of a run.
/// interrupted: stopped by SIGINT or SIGTERM after a complete step and a checkpoint.
enum class RunStatus : int {
    completed = 0,
    bad_input = 2,
    diverged = 3,
    failed = 4,
    interrupted = 5
};

/// Runs a scene. Messages go to stderr; the output directory is complete or absent.
RunStatus run_scene(const RunOptions& options);

}  // namespace fiberdem::app
