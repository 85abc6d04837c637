#include "app/cli.hpp"

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <string>

#include "app/resume_command.hpp"
#include "app/run.hpp"
#include "app/verify/verify.hpp"
#include "lib/parallel.hpp"

namespace fiberdem::app {

namespace {

// Option checks whose messages say what is valid (CLI11's PositiveNumber accepts nan and prints
// the range of a double).
const CLI::Validator whole_number_at_least_one(
    [](std::string& text) {
        std::size_t end = 0;
        long long n = 0;
        try {
            n = std::stoll(text, &end);
        } catch (const std::exception&) {
            end = 0;
        }
        if (end == 0 || end != text.size() || n < 1)
            return "must be a whole number >= 1, not " + text;
        return std::string();
    },
    "INT>=1");

const CLI::Validator finite_positive(
    [](std::string& text) {
        std::size_t end = 0;
        double x = 0.0;
        try {
            x = std::stod(text, &end);
        } catch (const std::exception&) {
            end = 0;
        }
        if (end == 0 || end != text.size() || !std::isfinite(x) || !(x > 0.0))
            return "must be a finite number > 0, not " + text;
        return std::string();
    },
    "NUMBER>0");

}  // namespace

int main_cli(int argc, char** argv) {
    CLI::App cli{"fiberdem: flexible fibers in the discrete element method"};
    cli.set_version_flag("--version", std::string("fiberdem ") + FIBERDEM_VERSION);
    cli.require_subcommand(1);

    RunOptions run;
    std::string out;
    long steps = -1;
    double duration = -1.0;
    bool quiet = false;
    CLI::App* run_cmd = cli.add_subcommand("run", "run a scene file and write its VTU/PVD series");
    run_cmd->add_option("scene", run.scene, "scene file (TOML)")
        ->required()
        ->check(CLI::ExistingFile);
    run_cmd->add_option("--out,-o", out, "output directory (default: out/<scene folder name>)");
    run_cmd->add_flag("--dry-run", run.dry_run, "print the pipeline and time step, write nothing");
    run_cmd->add_flag("--overwrite", run.overwrite,
                      "replace the earlier run in --out once this run completes");
    CLI::Option* steps_opt =
        run_cmd->add_option("--steps", steps, "number of steps (overrides simulation.duration)")
            ->check(whole_number_at_least_one);
    run_cmd
        ->add_option("--duration", duration, "simulated time [s] (overrides simulation.duration)")
        ->check(finite_positive)
        ->excludes(steps_opt);
    run_cmd->add_flag("--quiet,-q", quiet, "no progress line");
    int threads = 0;
    run_cmd->add_option("--threads,-j", threads, "threads of the time loop (default: all cores)")
        ->check(whole_number_at_least_one);
    run_cmd->add_flag("--fixed-threads", run.fixed_threads,
                      "run on --threads threads throughout (by default the run takes one thread "
                      "while that is faster, e.g. on a core another process keeps busy)");
    run_cmd->add_flag("--sync-output", run.sync_output,
                      "write each output state before the time loop goes on (no output thread)");
    run_cmd->add_flag("--profile", run.profile,
                      "time each part of the step (bonds, contacts, walls, neighbour search, "
                      "integration, output) and print the shares");

    ResumeArguments resume;
    CLI::App* resume_cmd = add_resume_command(cli, resume);

    VerifyOptions verify;
    std::string verify_out;
    CLI::App* verify_cmd = cli.add_subcommand(
        "verify",
        "error against run time of the verification cases, the critical time step "
        "against the largest stable one, and the stability map (DESIGN.md 5, 7)");
    verify_cmd->add_flag("--quick", verify.quick, "short ladders (under a minute)");
    verify_cmd->add_option("--out,-o", verify_out, "output directory (default: out/verify)");
    verify_cmd->add_option("--case", verify.only,
                           "run only the studies whose name contains this text");
    verify_cmd->add_flag("--stability", verify.stability,
                         "the stability study over Y, radius, damping, mass ratio and spacing "
                         "(with --quick: its corners)");

    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version end with 0; every parse error with 2, as a bad scene does.
        return cli.exit(e) == 0 ? 0 : static_cast<int>(RunStatus::bad_input);
    }

    if (*run_cmd) {
        run.out = out.empty() ? std::filesystem::path("out") /
                                    std::filesystem::absolute(run.scene).parent_path().filename()
                              : std::filesystem::path(out);
        if (steps > 0) run.steps = steps;
        if (duration > 0) run.duration = duration;
        run.progress = !quiet;
        if (threads > 0) run.threads = threads;
        if (threads > available_cores())
            std::cerr << "warning: --threads " << threads << " is more than the "
                      << available_cores()
                      << " cores available: the threads share cores and wait for each other "
                         "at every step, which makes the run much slower\n";
        try {
            return static_cast<int>(run_scene(run));
        } catch (const std::exception& e) {
            std::cerr << "error: " << e.what() << "\n";
            return static_cast<int>(RunStatus::failed);
        }
    }
    if (*resume_cmd) return run_resume(resume);
    if (*verify_cmd) {
        if (!verify_out.empty()) verify.out = verify_out;
        try {
            return run_verify(verify);
        } catch (const std::exception& e) {
            std::cerr << "error: " << e.what() << "\n";
            return static_cast<int>(RunStatus::failed);
        }
    }
    return 1;
}

}  // namespace fiberdem::app
