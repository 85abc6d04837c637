#include "lib/team_size.hpp"

#include <algorithm>

namespace fiberdem {

void TeamSizeChoice::start(Phase phase, std::size_t size) {
    phase_ = phase;
    size_ = size;
    steps_ = 0;
    seconds_ = 0.0;
}

void TeamSizeChoice::record(double seconds) {
    if (most_ < 2) return;
    if (size_ == 1) ++steps_on_one_;
    ++steps_;
    if (phase_ == Phase::hold) {
        seconds_ += seconds;
        if (seconds_ >= hold_) start(Phase::measure, size_);
        return;
    }
    if (steps_ <= warm_up) return;
    seconds_ += seconds;
    const std::size_t measured = steps_ - warm_up;
    const double mean = seconds_ / static_cast<double>(measured);
    if (phase_ == Phase::measure) {
        if (measured < min_steps || seconds_ < min_seconds) return;
        kept_mean_ = mean;
        start(Phase::probe, size_ == 1 ? most_ : 1);
        return;
    }
    // The probe of the other size: done when measured as long as the kept size was, or as soon
    // as it is clearly slower (its steps then cost the most).
    const bool clearly_slower = measured >= probe_steps && mean > 1.5 * kept_mean_;
    if (!clearly_slower && (measured < min_steps || seconds_ < min_seconds)) return;
    const std::size_t probed = size_;
    if (mean < (1.0 - margin) * kept_mean_) {
        ++switches_;
        hold_ = first_hold;
        start(Phase::hold, probed);
    } else {
        hold_ = std::min(2.0 * hold_, longest_hold);
        start(Phase::hold, probed == 1 ? most_ : 1);
    }
}

}  // namespace fiberdem
