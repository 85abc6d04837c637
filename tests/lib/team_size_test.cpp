// The team size chosen by measurement (lib/team_size.hpp), fed step times made by hand: a team
// slower than one thread gives way to one thread, a faster one stays, and the choice is tried
// again later, less often while it holds.

#include "lib/team_size.hpp"

#include <catch2/catch.hpp>
#include <cstddef>

namespace fiberdem {
namespace {

/// Feeds `choice` steps whose time is `on_team` [s] on the full team and `on_one` on one thread,
/// for `seconds` of them (the time that passes); returns the steps run.
std::size_t run_for(TeamSizeChoice& choice, double on_team, double on_one, double seconds) {
    std::size_t steps = 0;
    for (double t = 0.0; t < seconds; ++steps) {
        const double step = choice.size() == 1 ? on_one : on_team;
        choice.record(step);
        t += step;
    }
    return steps;
}

}  // namespace

TEST_CASE("team size: a team slower than one thread gives way to it", "[parallel]") {
    TeamSizeChoice choice(2);
    CHECK(choice.size() == 2);
    // The busy-core case: the team's steps take 1/0.69 of one thread's.
    run_for(choice, 1.45e-3, 1.0e-3, 0.2);
    CHECK(choice.size() == 1);
    CHECK(choice.switches() == 1);
    // It keeps one thread, but tries the team again: over 30 s, the probes' steps on the team
    // are a small share.
    const std::size_t on_one_before = choice.steps_on_one();
    const std::size_t steps = run_for(choice, 1.45e-3, 1.0e-3, 30.0);
    CHECK(choice.switches() == 1);
    CHECK(choice.size() == 1);
    CHECK(static_cast<double>(choice.steps_on_one() - on_one_before) >
          0.97 * static_cast<double>(steps));
    // The other process ends: the team is faster again, and the next probe takes it.
    run_for(choice, 0.55e-3, 1.0e-3, 2 * TeamSizeChoice::longest_hold);
    CHECK(choice.size() == 2);
    CHECK(choice.switches() == 2);
}

TEST_CASE("team size: a faster team stays, noise within the margin switches nothing",
          "[parallel]") {
    TeamSizeChoice choice(2);
    run_for(choice, 0.55e-3, 1.0e-3, 20.0);
    CHECK(choice.size() == 2);
    CHECK(choice.switches() == 0);
    // The probes on one thread: each lasts min_steps and warm_up steps (or min_seconds), and
    // come first_hold, then twice as long, ... apart: few in 20 s.
    CHECK(choice.steps_on_one() > 0);
    CHECK(choice.steps_on_one() < 20 * (TeamSizeChoice::min_steps + TeamSizeChoice::warm_up));
    // Equal within the margin: the size does not change.
    TeamSizeChoice even(2);
    run_for(even, 1.0e-3, 1.02e-3, 20.0);
    CHECK(even.switches() == 0);
    CHECK(even.size() == 2);
}

TEST_CASE("team size: one thread asked for is never changed", "[parallel]") {
    TeamSizeChoice choice(1);
    run_for(choice, 1.0e-3, 1.0e-3, 1.0);
    CHECK(choice.size() == 1);
    CHECK(choice.switches() == 0);
    CHECK(choice.steps_on_one() == 0);
}

}  // namespace fiberdem
