// `fiberdem run` and `fiberdem resume` in their phases: prepare (run_setup.cpp), open the outputs
// (run_outputs.cpp), the time loop (run_loop.cpp), and here the record of the end and where
// the run folder goes.

#include "app/run.hpp"

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/output/run_folder.hpp"
#include "app/run_loop.hpp"
#include "app/run_outputs.hpp"
#include "app/run_report.hpp"
#include "app/run_setup.hpp"
#include "app/stop_signal.hpp"
#include "lib/parallel.hpp"

namespace fiberdem::app {
namespace {

namespace fs = std::filesystem;

const char* status_name(RunStatus status) {
    return status == RunStatus::completed     ? "completed"
           : status == RunStatus::interrupted ? "interrupted"
                                              : "diverged";
}

/// run.json at the end: status, counts, timings, the segment this run or resume added and the
/// performance block.
void record_end(const RunOptions& opt, const RunSetup& run, RunOutputs& out, const LoopResult& r) {
    const Simulation& sim = *run.sim;
    nlohmann::json& info = out.info();
    info["status"] = status_name(r.status);
    if (!r.failure.empty())
        info["error"] = r.failure;
    else
        info.erase("error");
    info["steps"] = sim.steps();
    info["time_s"] = sim.time();
    info["outputs"] = out.outputs();
    info["intact_bonds"] = run.model.bonds.count_intact();
    info["timings_s"] = {
        {"setup", r.setup_seconds},
        {"loop", r.loop_seconds},
        {"output", out.seconds()},
        {"sphere_steps_per_s",
         r.loop_seconds > 0 ? static_cast<double>(run.model.particles.size()) *
                                  static_cast<double>(sim.steps() - run.first_step) / r.loop_seconds
                            : 0.0}};
    // Each run and resume of the folder is a segment of its series.
    info["segments"].push_back({{"start_step", run.first_step},
                                {"end_step", sim.steps()},
                                {"start_time_s", static_cast<double>(run.first_step) * run.dt},
                                {"end_time_s", sim.time()},
                                {"threads", opt.threads.value_or(available_cores())},
                                {"status", status_name(r.status)},
                                {"timings_s", info["timings_s"]}});
    info["performance"] = performance_json(
        sim, run.model, opt, r.loop_seconds, r.output_seconds_in_loop, r.bond_updates,
        r.contact_updates, r.wall_contact_updates, ContactObservers(sim), r.rebuild_before_loop);
    write_json(out.dir() / "run.json", info);
    if (opt.profile) print_profile(std::cerr, info["performance"]);
}

/// Where the folder goes at the end, and the last message.
RunStatus place_folder(const OutFolder& plan, const RunSetup& run, const RunOutputs& out,
                       const LoopResult& r) {
    const Simulation& sim = *run.sim;
    const fs::path& dir = out.dir();
    if (r.status == RunStatus::interrupted) {
        // Not complete: the folder keeps its .partial name (a resume finishes it).
        std::cerr << "stopped   by signal " << StopSignals::signal() << " after step "
                  << sim.steps() << " (t = " << fmt(sim.time(), 6)
                  << " s); checkpoint written. Continue with: fiberdem resume " << dir.string()
                  << "\n";
        return r.status;
    }
    if (run.resume) {
        // A resumed .partial folder that is now complete takes its final name, unless a folder
        // of that name exists (which stays untouched).
        const fs::path final_dir = resumed_final_dir(run.resume->dir);
        std::error_code ec;
        if (r.status == RunStatus::completed && dir != final_dir && !fs::exists(final_dir))
            fs::rename(dir, final_dir, ec);
        const fs::path result_dir = fs::exists(dir) ? dir : final_dir;
        if (r.status == RunStatus::diverged) {
            std::cerr << "error: " << r.failure << "\n";
            return r.status;
        }
        std::cerr << "done      " << sim.steps() << " steps in " << fmt(r.loop_seconds) << " s, "
                  << out.outputs() << " outputs in " << result_dir.string() << "\n";
        return r.status;
    }
    if (r.status == RunStatus::diverged) {
        const RunPlacement placed = place_diverged(plan);
        std::cerr << "error: " << r.failure << "\n";
        if (!placed.message.empty()) std::cerr << "error: " << placed.message << "\n";
        return r.status;
    }
    const RunPlacement placed = commit_completed(plan);
    if (!placed.message.empty()) std::cerr << "note: " << placed.message << "\n";
    std::cerr << "done      " << sim.steps() << " steps in " << fmt(r.loop_seconds) << " s, "
              << out.outputs() << " outputs in " << placed.folder.string() << "\n";
    return r.status;
}

/// run_scene once the output folder is planned; `lock` is set once it writes into the folder.
RunStatus run_planned(const RunOptions& opt, const OutFolder& plan,
                      std::optional<FolderLock>& lock) {
    RunSetup run;
    if (const auto end = prepare_run(opt, run)) return *end;
    if (opt.dry_run) {
        print_pipeline(std::cout, run.scene, run.model, *run.sim, run.limits, run.dt, run.steps);
        return RunStatus::completed;
    }
    print_pipeline(std::cerr, run.scene, run.model, *run.sim, run.limits, run.dt, run.steps);

    // Output goes to OUT.partial, locked against a second run, and is renamed to OUT when the
    // run ends, so that a directory named OUT is always complete (app/output/run_folder.hpp).
    // A resume writes into the run's folder, continuing its series (docs/output.md), under
    // the same lock as a live run's (open_run).
    try {
        if (!run.resume) lock.emplace(open_partial(plan));
    } catch (const OutFolderError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::bad_input;
    } catch (const OutputError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::failed;
    }
    std::optional<RunOutputs> out;
    try {
        out.emplace(opt, run, run.resume ? run.resume->dir : plan.partial);
    } catch (const CheckpointError& e) {
        std::cerr << "error: " << e.what() << "\n";
        return RunStatus::bad_input;
    }
    std::optional<StopSignals> stop_signals;
    const LoopResult result = run_time_loop(opt, run, *out, stop_signals);
    record_end(opt, run, *out, result);
    return place_folder(plan, run, *out, result);
}

}  // namespace

RunStatus run_scene(const RunOptions& opt) {
    // A resume writes into its run's folder (run_planned locks it); an error while writing
    // ends it with the message, the checkpoint it started from intact.
    if (opt.resume) {
        std::optional<FolderLock> lock;
        return run_planned(opt, OutFolder{}, lock);
    }
    // The output folder is checked before anything is read or written.
    OutFolder plan;
    if (!opt.dry_run) {
        try {
            plan = plan_out_folder(opt.out, opt.scene, opt.overwrite);
        } catch (const OutFolderError& e) {
            std::cerr << "error: " << e.what() << "\n";
            return RunStatus::bad_input;
        }
    }
    std::optional<FolderLock> lock;
    try {
        return run_planned(opt, plan, lock);
    } catch (const std::exception& e) {
        if (!lock) throw;
        // A write failed (a full disk, a folder removed under the run) or memory ran out: the
        // run stops; what it wrote stays in DIR.partial, an earlier run in DIR is untouched.
        try {
            std::ifstream in(plan.partial / "run.json");
            nlohmann::json info = nlohmann::json::parse(in);
            info["status"] = "failed";
            info["error"] = e.what();
            write_json(plan.partial / "run.json", info);
        } catch (const std::exception&) {
            // The record cannot be updated either; the message says what happened.
        }
        std::cerr << "error: " << e.what() << "\n"
                  << "error: the run stopped; " << place_failed(plan).message << "\n";
        return RunStatus::failed;
    }
}

}  // namespace fiberdem::app
