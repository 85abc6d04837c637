#pragma once
// SIGINT and SIGTERM during a run's time loop: the first asks the loop to stop after the step it
// is in (it then writes a checkpoint and closes its outputs, docs/output.md); a
// second ends the process at once, with status 128 + the signal. Signals are process-wide, so the
// flag is the one piece of global state of the program.

namespace fiberdem::app {

/// Installs the handlers for its lifetime and restores the previous ones after.
class StopSignals {
  public:
    StopSignals();
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

    /// Whether a stop was asked since the handlers were installed.
    static bool requested();
    /// The signal that asked it (SIGINT or SIGTERM), 0 before.
    static int signal();
};

}  // namespace fiberdem::app
