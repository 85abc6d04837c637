#include "app/resume.hpp"

#include <fstream>

namespace fiberdem::app {

ResumePoint open_run(const std::filesystem::path& run) {
    namespace fs = std::filesystem;
    ResumePoint r;
    // "runs/r1/" names runs/r1: drop the trailing separator before adding ".partial".
    fs::path dir = run.has_filename() ? run : run.parent_path();
    if (!fs::exists(dir) && fs::is_directory(dir.string() + ".partial"))
        dir = dir.string() + ".partial";
    if (!fs::is_directory(dir))
        throw CheckpointError(run.string() + ": no run folder (nor " + dir.string() +
                              ".partial) to resume");
    r.dir = dir;
    // The lock first: a live run's folder changes under a reader.
    auto held = FolderLock::try_lock(dir);
    if (!held)
        throw CheckpointError(dir.string() +
                              ": a live run is writing this folder (it holds its lock)");
    r.lock.emplace(std::move(*held));
    const fs::path record = dir / "run.json";
    std::ifstream in(record);
    if (!in) throw CheckpointError(record.string() + ": missing: not a fiberdem run folder");
    try {
        r.info = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw CheckpointError(record.string() + ": does not parse: " + e.what());
    }
    if (!r.info.contains("scene_file") || !r.info["scene_file"].is_string())
        throw CheckpointError(record.string() +
                              ": records no scene_file (a run of an older fiberdem, which wrote "
                              "no checkpoint)");
    r.scene_file = r.info["scene_file"].get<std::string>();
    r.checkpoint_path = dir / checkpoint_file_name;
    r.checkpoint = read_checkpoint(r.checkpoint_path);
    return r;
}

std::filesystem::path resumed_final_dir(const std::filesystem::path& dir) {
    const std::string s = dir.string();
    const std::string suffix = ".partial";
    if (s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0)
        return s.substr(0, s.size() - suffix.size());
    return dir;
}

long planned_steps(const ResumePoint& r) {
    return r.info.value("steps_planned", static_cast<long>(r.checkpoint.header.step));
}

}  // namespace fiberdem::app
