#pragma once
// The files of a run while it runs (docs/output.md): the particles, bonds and walls series,
// energy.csv, run.json and the checkpoint. A state's files are written on a thread of their own
// from a copy while the loop goes on; an error there comes back at the next output or at the
// end.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/output/breaks_csv.hpp"
#include "app/output/energy_csv.hpp"
#include "app/output/output_thread.hpp"
#include "app/output/series_writer.hpp"
#include "app/run.hpp"
#include "app/run_report.hpp"
#include "app/run_setup.hpp"

namespace fiberdem::app {

class RunOutputs {
  public:
    /// Opens the outputs in `dir`: the series (a resume's continued from its checkpoint), the
    /// walls file of fixed walls, energy.csv, and run.json with status "running". Throws
    /// CheckpointError when a resumed series lists fewer outputs than its checkpoint counts.
    RunOutputs(const RunOptions& opt, const RunSetup& run, std::filesystem::path dir);
    RunOutputs(const RunOutputs&) = delete;
    RunOutputs& operator=(const RunOutputs&) = delete;

    /// The current state: its particles, bonds and moving walls, and a row of energy.csv.
    void write_state(const Simulation& sim);
    /// The bonds that broke since the last call, to breaks.csv (the first evaluation's at step
    /// 0, then after every step that did not diverge).
    void record_breaks(const Simulation& sim, Bonds& bonds);
    /// A checkpoint of the current state, once the outputs it counts are on disk.
    void write_checkpoint(const Simulation& sim, long last_output_step);
    /// Waits for the output thread (its time counts as output time).
    void finish_writing();

    const std::filesystem::path& dir() const { return dir_; }
    std::size_t outputs() const { return output_index_; }
    /// Time spent writing outputs, and waiting for them [s].
    double seconds() const { return output_seconds_; }
    /// The record written to run.json; the caller completes it at the end.
    nlohmann::json& info() { return info_; }

  private:
    const RunSetup& run_;
    std::filesystem::path dir_;
    SeriesWriter writer_;
    EnergyCsv csv_;
    bool strengths_, plastic_;  ///< energy.csv counts breaks by cause, books plastic work
    std::optional<BreaksCsv> breaks_csv_;  ///< when there are bonds
    ContactObservers contacts_;
    nlohmann::json info_;
    bool sync_output_;
    std::size_t output_index_ = 0;
    double output_seconds_ = 0.0;
    OutputThread output_thread_;  ///< last: it ends (joins) before what its tasks use
};

}  // namespace fiberdem::app
