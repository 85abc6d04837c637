#pragma once
// `fiberdem resume RUN`: what a run folder says about where its run stands — its record
// (run.json), the scene it ran and its last checkpoint — for run_scene to continue it in place
// (docs/output.md).

#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/checkpoint.hpp"
#include "app/output/run_folder.hpp"

namespace fiberdem::app {

struct ResumePoint {
    std::filesystem::path dir;         ///< the run folder (RUN, or RUN.partial when only it is)
    std::filesystem::path scene_file;  ///< the scene the run recorded
    nlohmann::json info;               ///< its run.json
    Checkpoint checkpoint;
    std::filesystem::path checkpoint_path;
    std::optional<FolderLock> lock;  ///< the folder's, as a live run holds it
};

/// Opens and locks a run folder for a resume: RUN, or RUN.partial when RUN does not exist (a
/// run that was stopped or killed). Throws CheckpointError naming the file when the folder is
/// locked by a live run, or it, its run.json or its checkpoint is missing or unusable
/// (read_checkpoint).
ResumePoint open_run(const std::filesystem::path& run);

/// The folder a resumed run ends in: RUN for RUN.partial, else the folder itself.
std::filesystem::path resumed_final_dir(const std::filesystem::path& dir);

/// The step the run was to end at (steps_planned of run.json).
long planned_steps(const ResumePoint& r);

}  // namespace fiberdem::app
