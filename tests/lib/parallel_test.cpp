// The threads of the time loop (lib/parallel.hpp): a loop's ranges split the items into whole
// blocks, each range runs once on a thread of its own, what they write is there after the loop,
// threads that fell asleep between loops wake, the split follows the threads' work, and sums do
// not depend on the thread count.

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

TEST_CASE("parallel: the ranges of a loop split the items into whole blocks, each run once",
          "[parallel]") {
    KeepThreadCount keep;
    const std::size_t n = 40 * parallel_block + 17;
    for (const int threads : {1, 2, 3, 4}) {
        set_thread_count(threads);
        const auto count = static_cast<std::size_t>(threads);
        REQUIRE(range_count(n) == count);
        std::vector<int> runs(count, 0);
        std::vector<Range> seen(count);
        std::vector<std::thread::id> ids(count);
        for (int r = 0; r < 100; ++r)
            parallel_ranges(n, [&](const Range& range) {
                ++runs[range.index];
                seen[range.index] = range;
                ids[range.index] = std::this_thread::get_id();
            });
        for (std::size_t t = 0; t < count; ++t) {
            CHECK(runs[t] == 100);
            CHECK(seen[t].count == count);
            CHECK(seen[t].begin == (t == 0 ? 0 : seen[t - 1].end));  // contiguous
            CHECK(seen[t].begin % parallel_block == 0);              // whole blocks
            CHECK(seen[t].end > seen[t].begin);
            // Each range on a thread of its own.
            for (std::size_t u = 0; u < t; ++u) CHECK(ids[u] != ids[t]);
        }
        CHECK(seen[count - 1].end == n);
        // Too few items to be worth threads: one range on the calling thread.
        std::vector<Range> small;
        parallel_ranges(10, [&](const Range& range) { small.push_back(range); });
        REQUIRE(small.size() == 1);
        CHECK((small[0].begin == 0 && small[0].end == 10 && small[0].count == 1));
    }
}

TEST_CASE("parallel: what every range writes in a loop is there after it", "[parallel]") {
    KeepThreadCount keep;
    for (const int threads : {2, 3, 4}) {
        set_thread_count(threads);
        std::vector<long> item(many, 0);
        long wrong = 0;
        // Each round every range writes its items; the calling thread then reads them all.
        for (long round = 1; round <= 200; ++round) {
            parallel_blocks(many, [&](std::size_t begin, std::size_t end) {
                for (std::size_t k = begin; k < end; k += 4096) item[k] = round;
            });
            for (std::size_t k = 0; k < many; k += 4096) wrong += item[k] != round;
        }
        CHECK(wrong == 0);
    }
}

TEST_CASE("parallel: threads asleep between loops wake for the next one", "[parallel]") {
    KeepThreadCount keep;
    set_thread_count(2);
    std::vector<int> runs(2, 0);
    for (int r = 0; r < 5; ++r) {
        parallel_ranges(many, [&](const Range& range) { ++runs[range.index]; });
        // Longer than a thread spins between loops (lib/parallel.cpp): it sleeps meanwhile.
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    CHECK(runs[0] == 5);
    CHECK(runs[1] == 5);
}

TEST_CASE("parallel: a loop started inside a loop runs its ranges on that thread", "[parallel]") {
    KeepThreadCount keep;
    set_thread_count(2);
    std::vector<std::vector<std::thread::id>> inner(2);
    std::vector<std::thread::id> outer_id(2);
    parallel_ranges(many, [&](const Range& outer) {
        outer_id[outer.index] = std::this_thread::get_id();
        parallel_ranges(
            many, [&](const Range&) { inner[outer.index].push_back(std::this_thread::get_id()); });
    });
    for (std::size_t t = 0; t < 2; ++t) {
        REQUIRE(inner[t].size() == 2);  // both ranges, in turn
        for (const auto& id : inner[t]) CHECK(id == outer_id[t]);
    }
}

TEST_CASE("parallel: the split moves towards the thread that works less", "[parallel]") {
    KeepThreadCount keep;
    set_thread_count(2);
    reset_split();
    const std::size_t n = 16 * parallel_block;
    const std::size_t first_end = range_of(n, 0, 2).end;
    REQUIRE(first_end == 8 * parallel_block);
    // Range 0 works for 2 ms in each loop, range 1 not at all.
    balance_threads(n);  // forgets what earlier tests' loops worked
    reset_split();
    for (int r = 0; r < 5; ++r)
        parallel_ranges(n, [&](const Range& range) {
            if (range.index != 0) return;
            const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(2);
            while (std::chrono::steady_clock::now() < until) {
            }
        });
    const std::uint64_t version = split_version();
    CHECK(balance_threads(n));
    CHECK(split_version() != version);
    CHECK(range_of(n, 0, 2).end == first_end - parallel_block);
    CHECK(range_of(n, 1, 2).begin == first_end - parallel_block);
    reset_split();
    CHECK(range_of(n, 0, 2).end == first_end);
    // The waits are counted: thread 1 waited for thread 0 about 10 ms.
    const std::vector<double> waits = thread_wait_seconds();
    REQUIRE(waits.size() >= 2);
    CHECK(waits[1] >= 0.009);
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
