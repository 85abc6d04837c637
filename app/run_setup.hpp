#pragma once
// The first phase of `fiberdem run` (run.cpp): the scene (or a resumed run's) read and checked,
// the model and its simulation built, the time step and the step count chosen (DESIGN.md §1,
// §5). Nothing is written yet.

#include <chrono>
#include <optional>
#include <vector>

#include "app/build_model.hpp"
#include "app/checkpoint.hpp"
#include "app/clamp_ends.hpp"
#include "app/output/wall_mesh.hpp"
#include "app/resume.hpp"
#include "app/run.hpp"
#include "app/scene.hpp"
#include "lib/simulation.hpp"

namespace fiberdem::app {

/// Everything a run needs before it opens its outputs. The simulation's terms refer to the
/// model's arrays, so a RunSetup stays where it was made.
struct RunSetup {
    std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
    std::optional<ResumePoint> resume;  ///< fiberdem resume: the run folder and its checkpoint
    Scene scene;
    Model model;
    std::vector<TimeStepLimit> limits;  ///< of every term
    std::optional<TimeStepLimit> gov;   ///< the smallest, when a term limits the step
    double dt = 0.0;                    ///< [s]
    long steps = 0;                     ///< the step the run ends at
    long first_step = 0;                ///< a resume's checkpoint step, else 0
    CheckpointHeader run_header;        ///< what every checkpoint of this run records
    WallMesh walls;                     ///< the wall surfaces at t = 0
    std::vector<ClampEnd> clamp_ends;   ///< the fibers' clamped ends, for energy.csv
    std::optional<Simulation> sim;

    RunSetup() = default;
    RunSetup(const RunSetup&) = delete;
    RunSetup& operator=(const RunSetup&) = delete;
};

/// Fills `run` for `opt`. Returns nothing when the run can go on, else the status it ends with
/// (bad input: the message is on stderr).
std::optional<RunStatus> prepare_run(const RunOptions& opt, RunSetup& run);

}  // namespace fiberdem::app
