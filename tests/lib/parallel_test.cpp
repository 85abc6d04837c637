// The threads of the time loop (lib/parallel.hpp): every thread of a team runs the job once, a
// barrier orders what the threads wrote before it against what they read after it, threads
// that fell asleep between teams wake, and sums do not depend on the thread count.

#include "lib/parallel.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <cstddef>
#include <thread>
#include <vector>

namespace fiberdem {
namespace {

/// Restores the thread count a test found.
struct KeepThreadCount {
    int before = thread_count();
    ~KeepThreadCount() { set_thread_count(before); }
};

constexpr std::size_t many = 1 << 20;  // items enough for a full team (team_size_for)

}  // namespace

TEST_CASE("parallel: every thread of a team runs the job once, with its own index", "[parallel]") {
    KeepThreadCount keep;
    for (const int threads : {1, 2, 3, 4}) {
        set_thread_count(threads);
        std::vector<int> runs(static_cast<std::size_t>(threads), 0);
        std::vector<std::size_t> sizes(static_cast<std::size_t>(threads), 0);
        for (int r = 0; r < 100; ++r)
            run_team(many, [&](const Team& team) {
                ++runs[team.index];
                sizes[team.index] = team.size;
            });
        for (int t = 0; t < threads; ++t) {
            CHECK(runs[static_cast<std::size_t>(t)] == 100);
            CHECK(sizes[static_cast<std::size_t>(t)] == static_cast<std::size_t>(threads));
        }
        // Too few items for a team: the calling thread alone.
        std::size_t size_small = 0;
        run_team(10, [&](const Team& team) { size_small = team.size; });
        CHECK(size_small == 1);
    }
}

TEST_CASE("parallel: a barrier makes every thread's writes before it visible after it",
          "[parallel]") {
    KeepThreadCount keep;
    for (const int threads : {2, 3, 4}) {
        set_thread_count(threads);
        const auto n = static_cast<std::size_t>(threads);
        std::vector<long> slot(n, 0);
        std::vector<long> wrong(n, 0);
        // Each round, every thread writes its slot, meets the others, and reads all slots: the
        // sum is the round's whatever the timing. A second barrier keeps the next round's
        // writes behind every thread's reads. 500 rounds in each of 5 teams.
        for (int team_run = 0; team_run < 5; ++team_run)
            run_team(many, [&](const Team& team) {
                for (long round = 1; round <= 500; ++round) {
                    slot[team.index] = round * static_cast<long>(team.index + 1);
                    team.barrier();
                    long sum = 0;
                    for (const long v : slot) sum += v;
                    if (sum != round * static_cast<long>(n * (n + 1) / 2)) ++wrong[team.index];
                    team.barrier();
                }
            });
        for (const long w : wrong) CHECK(w == 0);
    }
}

TEST_CASE("parallel: threads asleep between teams wake for the next one", "[parallel]") {
    KeepThreadCount keep;
    set_thread_count(2);
    std::vector<int> runs(2, 0);
    for (int r = 0; r < 5; ++r) {
        run_team(many, [&](const Team& team) { ++runs[team.index]; });
        // Longer than a thread spins between teams (lib/parallel.cpp): it sleeps meanwhile.
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    CHECK(runs[0] == 5);
    CHECK(runs[1] == 5);
}

TEST_CASE("parallel: a team started inside a team runs on its thread alone", "[parallel]") {
    KeepThreadCount keep;
    set_thread_count(2);
    std::vector<std::size_t> inner(2, 0);
    run_team(many, [&](const Team& outer) {
        run_team(many, [&](const Team& team) { inner[outer.index] += team.size; });
    });
    CHECK(inner[0] == 1);
    CHECK(inner[1] == 1);
}

TEST_CASE("parallel: a cut moves one block towards the thread with less work", "[parallel]") {
    using Cut = std::vector<std::size_t>;
    // 8 blocks, 4 each: thread 0's surplus of 5 s exceeds 1.1 of its 2.5 s per block.
    CHECK(balanced_cut({0, 4, 8}, {10.0, 5.0}) == Cut{0, 3, 8});
    CHECK(balanced_cut({0, 4, 8}, {5.0, 10.0}) == Cut{0, 5, 8});
    // A surplus of 2 s is less than 1.1 x 2.5 s: moving a block would not help.
    CHECK(balanced_cut({0, 4, 8}, {10.0, 8.0}) == Cut{0, 4, 8});
    // 3 s exceed 2.75 s: the block moves, and leaves 7.5 s against 9.5 s, whose surplus of 2 s
    // is less than 1.1 x 9.5 s / 5 = 2.09 s: it does not move back.
    CHECK(balanced_cut({0, 4, 8}, {10.0, 7.0}) == Cut{0, 3, 8});
    CHECK(balanced_cut({0, 3, 8}, {7.5, 9.5}) == Cut{0, 3, 8});
    // Thread 0 gives its second block, and keeps its last one however much it works.
    CHECK(balanced_cut({0, 2, 8}, {100.0, 1.0}) == Cut{0, 1, 8});
    CHECK(balanced_cut({0, 1, 8}, {100.0, 1.0}) == Cut{0, 1, 8});
    // Three threads: thread 0's 11 s of surplus exceed 1.1 x 7 s; threads 1 (now three
    // blocks) and 2 are even.
    CHECK(balanced_cut({0, 2, 4, 6}, {14.0, 3.0, 3.0}) == Cut{0, 1, 4, 6});
}

TEST_CASE("parallel: a reduction adds the blocks in block order on any thread count",
          "[parallel]") {
    KeepThreadCount keep;
    // Terms of very different sizes: another order of addition gives other bits.
    const std::size_t n = 20 * parallel_block + 77;
    std::vector<double> x(n);
    for (std::size_t k = 0; k < n; ++k)
        x[k] =
            (k % 7 == 0 ? 1e16 : 1.0) * (k % 2 == 0 ? 1.0 : -0.999) + 1e-3 * static_cast<double>(k);
    const auto block_sum = [&](std::size_t begin, std::size_t end) {
        double s = 0.0;
        for (std::size_t k = begin; k < end; ++k) s += x[k];
        return s;
    };
    // Reference: the blocks' sums added in block order, on this thread.
    double reference = 0.0;
    for (std::size_t b = 0; b < block_count(n); ++b)
        reference += block_sum(b * parallel_block, std::min(n, (b + 1) * parallel_block));
    for (const int threads : {1, 2, 3}) {
        set_thread_count(threads);
        CHECK(parallel_reduce<double>(n, block_sum) == reference);
    }
}

}  // namespace fiberdem
