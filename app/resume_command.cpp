#include "app/resume_command.hpp"

#include <iostream>

#include "app/run.hpp"

namespace fiberdem::app {

CLI::App* add_resume_command(CLI::App& cli, ResumeArguments& args) {
    CLI::App* cmd = cli.add_subcommand(
        "resume",
        "continue a run folder from its last checkpoint, appending to its series (bit for bit "
        "where one run to the same end would be)");
    cmd->add_option("run", args.run, "the run folder (RUN or RUN.partial)")->required();
    auto* s =
        cmd->add_option("--steps", args.steps, "this many more steps")->check(CLI::PositiveNumber);
    auto* d = cmd->add_option("--duration", args.duration,
                              "continue to this total simulated time [s] (default: the run's)")
                  ->check(CLI::PositiveNumber);
    s->excludes(d);
    cmd->add_option("--threads,-j", args.threads, "threads of the time loop (default: all cores)")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--fixed-threads", args.fixed_threads,
                  "run on --threads threads throughout (as for run)");
    cmd->add_flag("--sync-output", args.sync_output,
                  "write each output state before the time loop goes on (as for run)");
    cmd->add_flag("--quiet,-q", args.quiet, "no progress line");
    return cmd;
}

int run_resume(const ResumeArguments& args) {
    RunOptions opt;
    opt.resume = args.run;
    if (args.steps > 0) opt.steps = args.steps;
    if (args.duration > 0) opt.duration = args.duration;
    if (args.threads > 0) opt.threads = args.threads;
    opt.progress = !args.quiet;
    opt.fixed_threads = args.fixed_threads;
    opt.sync_output = args.sync_output;
    try {
        return static_cast<int>(run_scene(opt));
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return static_cast<int>(RunStatus::failed);
    }
}

}  // namespace fiberdem::app
