#pragma once
// The `fiberdem resume RUN [--duration T | --steps N]` subcommand (README, "Checkpoint and
// resume").

#include <CLI/CLI.hpp>
#include <string>

namespace fiberdem::app {

/// What the subcommand reads (-1 / 0: not given).
struct ResumeArguments {
    std::string run;
    long steps = -1;
    double duration = -1.0;
    int threads = 0;
    bool quiet = false, fixed_threads = false, sync_output = false;
};

/// Adds the subcommand to `cli`; its options land in `args`.
CLI::App* add_resume_command(CLI::App& cli, ResumeArguments& args);

/// Runs it: continues RUN from its checkpoint. Returns the exit status (RunStatus).
int run_resume(const ResumeArguments& args);

}  // namespace fiberdem::app
