#pragma once
// Threads for the time loop: a team of threads of its own (lib/parallel.cpp), started once, that
// waits for work spinning and meets at barriers through one counter per thread. Every parallel
// loop runs over blocks of a fixed size that does not depend on the thread count, and every
// reduction adds the blocks' partial results in block order afterwards: a run gives bitwise the
// same trajectory and energies on any number of threads (docs/performance.md).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace fiberdem {

/// Spheres (or bonds, or rows) per block of a parallel loop, and the step by which the threads'
/// cut moves (balanced_cut): 4,000 spheres make 16 blocks, so that the cut can give a thread on
/// a slower core 7 of them (docs/performance.md, "Unequal cores"). Smaller ones gained no more
/// there and made the 50,000-sphere pile 3 % slower (128).
inline constexpr std::size_t parallel_block = 256;

/// Sets the number of threads of the time loop (>= 1). Not from inside a team.
void set_thread_count(int threads);
/// Threads the time loop uses.
int thread_count();
/// Cores the process may run on (the default thread count).
int available_cores();

/// Starting the threads for a loop costs about 0.4 us here and a barrier 0.5 us (OpenMP's took
/// 3.2 and 1.4 us): loops of less than some microseconds of work run on one thread. grain: the
/// fewest items worth it.
inline constexpr std::size_t default_grain = 2 * parallel_block;

/// Blocks of parallel_block items in [0, n).
inline std::size_t block_count(std::size_t n) { return (n + parallel_block - 1) / parallel_block; }

/// The team's division of the loops over `blocks` blocks: thread t takes blocks
/// [first[t], first[t + 1]) (first has team + 1 entries, first[0] = 0, first[team] = blocks).
/// Simulation::step moves it between steps to balance the threads' work; the bits of a run do
/// not depend on it (docs/performance.md). Empty: the even division. Not from inside a team.
void set_team_cut(std::size_t blocks, std::vector<std::size_t> first);
struct TeamCut {
    std::size_t blocks = 0;
    std::vector<std::size_t> first;
    std::uint64_t version = 0;  ///< raised at every change
};
const TeamCut& team_cut();

/// One move of a cut towards balance: cut[t] is thread t's first block (team + 1 entries),
/// work[t] the seconds thread t worked since the last move. Each boundary moves by one block
/// towards the thread with less work when the other's surplus exceeds 1.1 times its own work
/// per block: moving a block of cost c lowers the larger of the two when the surplus d exceeds
/// c, and leaves a surplus 2c - d < 0.9 c the other way, which does not move it back. No
/// thread is left without a block.
std::vector<std::size_t> balanced_cut(std::vector<std::size_t> cut,
                                      const std::vector<double>& work);

/// The blocks [first, last) of `blocks` that thread t of a team of `team` takes: contiguous,
/// by the team's cut when one is set for this many blocks and threads, otherwise the first
/// blocks % team threads one block more. Every loop of the step splits the spheres this way, so
/// that a thread finds the spheres it works on in its own core's cache.
inline std::pair<std::size_t, std::size_t> team_blocks(std::size_t blocks, std::size_t t,
                                                       std::size_t team) {
    if (const TeamCut& cut = team_cut(); cut.blocks == blocks && cut.first.size() == team + 1)
        return {cut.first[t], cut.first[t + 1]};
    const std::size_t q = blocks / team, r = blocks % team;
    const std::size_t first = t * q + (t < r ? t : r);
    return {first, first + q + (t < r ? 1 : 0)};
}

/// The spheres [first, last) of [0, n) that thread t of a team of `team` takes (team_blocks of
/// blocks of parallel_block).
inline std::pair<std::size_t, std::size_t> team_range(std::size_t n, std::size_t t,
                                                      std::size_t team) {
    const auto [first, last] = team_blocks(block_count(n), t, team);
    const auto at = [n](std::size_t block) {
        return block * parallel_block < n ? block * parallel_block : n;
    };
    return {at(first), at(last)};
}

/// Which of a thread's blocks a loop takes: all (no flags), or those whose flag (one per block
/// of parallel_block items) equals `value`. A thread may so take some of its blocks before a
/// barrier and the rest after it (Simulation::step).
struct BlockFilter {
    const std::uint8_t* flags = nullptr;
    std::uint8_t value = 0;
    bool takes(std::size_t block) const { return flags == nullptr || flags[block] == value; }
};

/// The barrier counters of a team's threads, each on its own cache line.
struct alignas(64) BarrierCount {
    std::atomic<std::uint64_t> passed{0};  ///< barriers this thread has reached
};

/// One thread of a team that runs a whole evaluation at once (ForceTerm::team_term,
/// Simulation::step): code that takes a Team runs on every thread of the team, each thread on
/// its own spheres. Team{} is a team of one: the same code on one thread, no other thread.
struct Team {
    std::size_t index = 0;  ///< this thread: 0 ... size - 1
    std::size_t size = 1;
    /// When set: wait() adds the seconds this thread waits in it here (Simulation::step sets it
    /// for the balance of the threads' work and the profile).
    double* waited = nullptr;
    /// The team's counters (size of them), for barrier().
    BarrierCount* counts = nullptr;

    /// This thread's items of [0, n): team_range.
    std::pair<std::size_t, std::size_t> range(std::size_t n) const {
        return team_range(n, index, size);
    }
    /// Runs body(begin, end) over this thread's blocks of parallel_block items of [0, n) (those
    /// the filter takes).
    template <class Body>
    void for_blocks(std::size_t n, Body&& body, BlockFilter filter = {}) const {
        const auto [first, last] = team_blocks(block_count(n), index, size);
        for (std::size_t k = first; k < last; ++k) {
            if (!filter.takes(k)) continue;
            const std::size_t begin = k * parallel_block;
            body(begin, begin + parallel_block < n ? begin + parallel_block : n);
        }
    }
    /// Waits until every thread of the team has come here (nothing for a team of one). Every
    /// thread of a team passes the same number of barriers.
    void barrier() const {
        arrive();
        wait();
    }
    /// A barrier in two halves, with work between them that no other thread waits for: arrive
    /// says this thread has done what the others need from it; wait returns once every other
    /// thread has arrived as often.
    void arrive() const;
    void wait() const;
};

namespace detail {
/// Runs job(context, team) on `size` threads, the calling thread as thread 0, and returns when
/// all are done; an exception of thread 0's job is rethrown then. size: 1 or thread_count().
/// Called from inside a team, it runs job on the calling thread as a team of one.
void run_on_team(std::size_t size, void (*job)(void*, const Team&), void* context);
}  // namespace detail

/// The size of the team run_team(n, ..., grain) runs: thread_count(), or 1 when n < grain.
inline std::size_t team_size_for(std::size_t n, std::size_t grain = default_grain) {
    return n < grain ? 1 : static_cast<std::size_t>(thread_count());
}

/// Runs body(team) on every thread of a team of team_size_for(n, grain) threads, or
/// body(Team{}) on the calling thread when that is one.
template <class Body>
void run_team(std::size_t n, Body&& body, std::size_t grain = default_grain) {
    const std::size_t size = team_size_for(n, grain);
    if (size == 1) {
        body(Team{});
        return;
    }
    using B = std::remove_reference_t<Body>;
    detail::run_on_team(
        size, [](void* b, const Team& team) { (*static_cast<B*>(b))(team); },
        const_cast<void*>(static_cast<const void*>(std::addressof(body))));
}

/// Partial results of type T (T() is zero, T += T adds), one per block of [0, n), that the
/// threads of a team fill; their total adds them in block order, so that it does not depend
/// on the threads.
template <class T>
class BlockSums {
  public:
    /// Before the team runs (one thread).
    void prepare(std::size_t n) { partial_.resize(block_count(n)); }
    /// Before a team that adds into the blocks itself (operator[]): every block zero.
    void reset(std::size_t n) { partial_.assign(block_count(n), T()); }
    /// Block b's partial, for a thread whose range holds block b.
    T& operator[](std::size_t b) { return partial_[b]; }
    /// On every thread of the team: partial of block b = body(begin, end) of its own blocks
    /// (those the filter takes).
    template <class Body>
    void compute(std::size_t n, const Team& team, Body&& body, BlockFilter filter = {}) {
        team.for_blocks(
            n,
            [&](std::size_t begin, std::size_t end) {
                partial_[begin / parallel_block] = body(begin, end);
            },
            filter);
    }
    /// After the team has finished (one thread).
    T total() const {
        if (partial_.empty()) return T();
        T sum = partial_[0];
        for (std::size_t k = 1; k < partial_.size(); ++k) sum += partial_[k];
        return sum;
    }

  private:
    std::vector<T> partial_;
};

/// Runs body(begin, end) over [0, n) in blocks of parallel_block, the blocks split over the
/// threads by team_blocks when n >= grain.
template <class Body>
void parallel_blocks(std::size_t n, Body&& body, std::size_t grain = default_grain) {
    run_team(
        n, [&](const Team& team) { team.for_blocks(n, body); }, grain);
}

/// As parallel_blocks, where body(begin, end) returns a partial result of type T (T() is zero,
/// T += T adds). The partials are added in block order: the sum does not depend on the threads.
template <class T, class Body>
T parallel_reduce(std::size_t n, Body&& body, std::size_t grain = default_grain) {
    BlockSums<T> sums;
    sums.prepare(n);
    run_team(
        n, [&](const Team& team) { sums.compute(n, team, body); }, grain);
    return sums.total();
}

}  // namespace fiberdem
