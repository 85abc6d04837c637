#pragma once
// The team size of the time loop, chosen by measurement (issue 18): a machine that another
// process shares can make a team of two slower than one thread, since a step waits for the
// slowest thread and a thread that shares its core runs only part of the time. The bits of a
// run do not depend on the thread count (docs/performance.md), so the loop may change it
// between steps: it times the steps' teams on the full team and on one thread in turn, keeps
// the faster, and tries the other again later, less often while the choice holds.

#include <cstddef>

namespace fiberdem {

class TeamSizeChoice {
  public:
    /// most: the team's threads (--threads); 1 turns the choice off.
    explicit TeamSizeChoice(std::size_t most) : most_(most), size_(most) {}

    /// The team size for the next step: most or 1.
    std::size_t size() const { return size_; }

    /// After a step run on size() threads: the wall time of its team [s].
    void record(double seconds);

    /// Times the size changed, and steps run on one thread while most > 1.
    std::size_t switches() const { return switches_; }
    std::size_t steps_on_one() const { return steps_on_one_; }

    /// A measurement lasts at least this many steps and seconds, after the first warm_up steps
    /// on a new size (its threads start, the spheres move into the other cores' caches). A
    /// probe ends as soon as its first probe_steps are clearly slower (1.5 times): on a busy
    /// core a team's step can take several times one thread's.
    static constexpr std::size_t warm_up = 1;
    static constexpr std::size_t min_steps = 8;
    static constexpr std::size_t probe_steps = 2;
    static constexpr double min_seconds = 0.01;
    /// The other size is taken when its steps are this much faster: noise does not switch.
    static constexpr double margin = 0.05;
    /// The wait before the next comparison [s]: from the first, doubled each time the choice
    /// holds, back to the first when it changes. The comparison's cost, a measurement on the
    /// slower size, so stays a small share of the run.
    static constexpr double first_hold = 0.1;
    static constexpr double longest_hold = 6.4;

  private:
    enum class Phase { measure, probe, hold };
    void start(Phase phase, std::size_t size);

    std::size_t most_;
    std::size_t size_;
    Phase phase_ = Phase::measure;
    std::size_t steps_ = 0;   // in this phase
    double seconds_ = 0.0;    // of the measured steps in this phase
    double kept_mean_ = 0.0;  // mean step time of the kept size, measured before the probe
    double hold_ = first_hold;
    std::size_t switches_ = 0;
    std::size_t steps_on_one_ = 0;
};

}  // namespace fiberdem
