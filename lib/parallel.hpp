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

/// The spheres [first, last) of thread t of a team of `team`: whole blocks of parallel_block,
/// contiguous, shared out as the static schedule of parallel_blocks does (the first n_blocks %
/// team threads take one block more), so that a loop using it finds its spheres in its core's
/// cache.
inline std::pair<std::size_t, std::size_t> team_range(std::size_t n, std::size_t t,
                                                      std::size_t team) {
    const std::size_t blocks = (n + parallel_block - 1) / parallel_block;
    const std::size_t q = blocks / team, r = blocks % team;
    const std::size_t first = t * q + (t < r ? t : r);
    const std::size_t count = q + (t < r ? 1 : 0);
    const auto at = [n](std::size_t block) {
        return block * parallel_block < n ? block * parallel_block : n;
    };
    return {at(first), at(first + count)};
}

/// Runs body(begin, end) over [0, n) in blocks of parallel_block, blocks spread over the threads
/// when n >= grain.
template <class Body>
void parallel_blocks(std::size_t n, Body&& body, std::size_t grain = default_grain) {
    const std::ptrdiff_t blocks =
        static_cast<std::ptrdiff_t>((n + parallel_block - 1) / parallel_block);
#pragma omp parallel for schedule(static) if (n >= grain)
    for (std::ptrdiff_t k = 0; k < blocks; ++k) {
        const std::size_t begin = static_cast<std::size_t>(k) * parallel_block;
        const std::size_t end = begin + parallel_block < n ? begin + parallel_block : n;
        body(begin, end);
    }
}

/// As parallel_blocks, where body(begin, end) returns a partial result of type T (T() is zero,
/// T += T adds). The partials are added in block order: the sum does not depend on the threads.
template <class T, class Body>
T parallel_reduce(std::size_t n, Body&& body, std::size_t grain = default_grain) {
    const std::size_t blocks = (n + parallel_block - 1) / parallel_block;
    if (blocks <= 1) return n == 0 ? T() : body(std::size_t{0}, n);
    std::vector<T> partial(blocks);
#pragma omp parallel for schedule(static) if (n >= grain)
    for (std::ptrdiff_t k = 0; k < static_cast<std::ptrdiff_t>(blocks); ++k) {
        const std::size_t begin = static_cast<std::size_t>(k) * parallel_block;
        const std::size_t end = begin + parallel_block < n ? begin + parallel_block : n;
        partial[static_cast<std::size_t>(k)] = body(begin, end);
    }
    T sum = partial[0];
    for (std::size_t k = 1; k < blocks; ++k) sum += partial[k];
    return sum;
}

}  // namespace fiberdem
