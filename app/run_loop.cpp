#include "app/run_loop.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "app/run_limits.hpp"
#include "app/run_report.hpp"

namespace fiberdem::app {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

class Progress {
  public:
    /// first: the step the loop starts from (a resume's checkpoint), for the rate.
    Progress(bool enabled, long total, long first = 0)
        : enabled_(enabled && isatty(2)), total_(total), first_(first) {}
    void update(long step, double time) {
        if (!enabled_) return;
        const double elapsed = seconds_since(t0_);
        if (elapsed - last_ < 0.5 && step != total_) return;
        last_ = elapsed;
        const double frac = static_cast<double>(step) / static_cast<double>(total_);
        const double done = static_cast<double>(step - first_);
        const double eta = done > 0 ? elapsed * static_cast<double>(total_ - step) / done : 0.0;
        std::fprintf(stderr, "\rstep %ld/%ld  t = %.4g s  %5.1f%%  ETA %.0f s   ", step, total_,
                     time, 100.0 * frac, eta);
        if (step == total_) std::fprintf(stderr, "\n");
    }

  private:
    bool enabled_;
    long total_;
    long first_;
    Clock::time_point t0_ = Clock::now();
    double last_ = -1.0;
};

/// The message of a divergence at step s, with a dt that would work.
std::string divergence_message(const RunSetup& run, const Simulation& sim, long s) {
    std::ostringstream m;
    m << "step " << s << " (t = " << fmt(sim.time(), 6) << " s): " << *sim.divergence()
      << ". dt = " << fmt(run.dt) << " s";
    if (run.gov)
        m << "; the fastest term is " << run.gov->term << " (" << run.gov->mode
          << ") with critical step " << fmt(run.gov->dt)
          << " s; a dt that would work: " << fmt(run.scene.simulation.dt_safety * run.gov->dt)
          << " s (or dt = \"auto\")";
    m << ". The output keeps the last good state.";
    return m.str();
}

}  // namespace

LoopResult run_time_loop(const RunOptions& opt, RunSetup& run, RunOutputs& out,
                         std::optional<StopSignals>& stop_signals) {
    Simulation& sim = *run.sim;
    const Model& model = run.model;
    const long steps = run.steps;
    LoopResult r;
    r.setup_seconds = seconds_since(run.started);
    // The first evaluation's breaks; a resume's first evaluation was of the scene's initial
    // state, which the checkpoint replaced: its breaks are in breaks.csv already or never were.
    if (run.resume)
        run.model.bonds.take_breaks();
    else
        out.record_breaks(sim, run.model.bonds);
    if (!run.resume) out.write_state(sim);
    // Outputs every output_every steps: output times are exact multiples of dt.
    const long output_every =
        app::output_every(run.scene.simulation.output_interval, run.dt, steps);
    Progress progress(opt.progress, steps, run.first_step);
    if (opt.profile) sim.enable_profile();
    if (!opt.fixed_threads) sim.choose_team_size();
    const ContactObservers contacts(sim);
    std::size_t intact = model.bonds.count_intact();
    const double output_seconds_before_loop = out.seconds();
    r.rebuild_before_loop =
        contacts.sphere_term() ? contacts.sphere_term()->rebuild_seconds() : 0.0;
    const auto t_loop = Clock::now();
    long last_output_step =
        run.resume ? static_cast<long>(run.resume->checkpoint.state.get_value<std::int64_t>(
                         "run.last_output_step"))
                   : 0;
    // Checkpoints every checkpoint_every steps (counted from step 0, so that a resumed run
    // keeps the schedule), at the end, and on SIGINT/SIGTERM (docs/output.md).
    const double ck_interval = run.scene.simulation.checkpoint_interval;
    const long checkpoint_every = ck_interval > 0 ? std::max(1L, std::lround(ck_interval / run.dt))
                                                  : std::numeric_limits<long>::max();
    stop_signals.emplace();
    for (long s = run.first_step + 1; s <= steps; ++s) {
        r.bond_updates += static_cast<double>(intact);  // the bonds intact when the step begins
        // A stop asked by a signal: the loop ends after this step with a checkpoint.
        const bool stop = StopSignals::requested();
        const bool checkpoint_now = stop || s % checkpoint_every == 0;
        sim.step();
        intact = model.bonds.size() - model.bonds.broken;
        if (opt.profile) {
            r.contact_updates += static_cast<double>(contacts.sphere_contacts());
            r.wall_contact_updates += static_cast<double>(contacts.wall_contacts());
        }
        if (sim.divergence()) {
            r.failure = divergence_message(run, sim, s);
            r.status = RunStatus::diverged;
            break;
        }
        out.record_breaks(sim, run.model.bonds);
        if (s % output_every == 0) {
            out.write_state(sim);
            last_output_step = s;
        }
        if (stop && s < steps) {
            r.status = RunStatus::interrupted;
            break;
        }
        if (checkpoint_now && s < steps) out.write_checkpoint(sim, last_output_step);
        progress.update(s, sim.time());
    }
    // The last state is an output and a checkpoint (a stopped run's too); a diverged run keeps
    // its last good checkpoint.
    const long last_step = static_cast<long>(sim.steps());
    if (r.status != RunStatus::diverged && last_output_step != last_step && last_step > 0) {
        out.write_state(sim);
        last_output_step = last_step;
    }
    out.finish_writing();
    if (r.status != RunStatus::diverged) out.write_checkpoint(sim, last_output_step);
    r.loop_seconds = seconds_since(t_loop);
    r.output_seconds_in_loop = out.seconds() - output_seconds_before_loop;
    return r;
}

}  // namespace fiberdem::app
