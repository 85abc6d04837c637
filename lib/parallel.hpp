#pragma once
// Threads for the time loop (OpenMP). Every parallel loop runs over blocks of a fixed size that
// does not depend on the thread count, and every reduction adds the blocks' partial results in
// block order afterwards: a run gives bitwise the same trajectory and energies on any number of
// threads (docs/performance.md).

#include <cstddef>
#include <utility>
#include <vector>

namespace fiberdem {

/// Spheres (or bonds, or rows) per block of a parallel loop. Large enough that a block's work
/// (~10 us) dwarfs the scheduling, small enough that 4,000 spheres still make 8 blocks.
inline constexpr std::size_t parallel_block = 512;

/// Sets the number of threads of the time loop (>= 1).
void set_thread_count(int threads);
/// Threads the time loop uses.
int thread_count();
/// Cores the process may run on (the default thread count).
int available_cores();

/// Starting the threads for a loop costs about 4 us here (a barrier 1.5 us): loops that take
/// less than some tens of microseconds run on one thread. grain: the fewest items worth it.
inline constexpr std::size_t default_grain = 2 * parallel_block;

/// Index of the calling thread in its team (0 outside a parallel region), and the team's size.
int thread_index();
int team_size();

/// The blocks [first, last) of `blocks` that thread t of a team of `team` takes: contiguous,
/// the first blocks % team threads one block more. Every loop of the step splits the spheres
/// this way, so that a thread finds the spheres it works on in its own core's cache.
inline std::pair<std::size_t, std::size_t> team_blocks(std::size_t blocks, std::size_t t,
                                                       std::size_t team) {
    const std::size_t q = blocks / team, r = blocks % team;
    const std::size_t first = t * q + (t < r ? t : r);
    return {first, first + q + (t < r ? 1 : 0)};
}

/// The spheres [first, last) of [0, n) that thread t of a team of `team` takes (team_blocks of
/// blocks of parallel_block).
inline std::pair<std::size_t, std::size_t> team_range(std::size_t n, std::size_t t,
                                                      std::size_t team) {
    const auto [first, last] = team_blocks((n + parallel_block - 1) / parallel_block, t, team);
    const auto at = [n](std::size_t block) {
        return block * parallel_block < n ? block * parallel_block : n;
    };
    return {at(first), at(last)};
}

/// Runs body(begin, end) over [0, n) in blocks of parallel_block, the blocks split over the
/// threads by team_blocks when n >= grain.
template <class Body>
void parallel_blocks(std::size_t n, Body&& body, std::size_t grain = default_grain) {
    const std::size_t blocks = (n + parallel_block - 1) / parallel_block;
#pragma omp parallel if (n >= grain)
    {
        const auto [first, last] = team_blocks(blocks, static_cast<std::size_t>(thread_index()),
                                               static_cast<std::size_t>(team_size()));
        for (std::size_t k = first; k < last; ++k) {
            const std::size_t begin = k * parallel_block;
            body(begin, begin + parallel_block < n ? begin + parallel_block : n);
        }
    }
}

/// As parallel_blocks, where body(begin, end) returns a partial result of type T (T() is zero,
/// T += T adds). The partials are added in block order: the sum does not depend on the threads.
template <class T, class Body>
T parallel_reduce(std::size_t n, Body&& body, std::size_t grain = default_grain) {
    const std::size_t blocks = (n + parallel_block - 1) / parallel_block;
    if (blocks <= 1) return n == 0 ? T() : body(std::size_t{0}, n);
    std::vector<T> partial(blocks);
    parallel_blocks(
        n,
        [&](std::size_t begin, std::size_t end) {
            partial[begin / parallel_block] = body(begin, end);
        },
        grain);
    T sum = partial[0];
    for (std::size_t k = 1; k < blocks; ++k) sum += partial[k];
    return sum;
}

}  // namespace fiberdem
