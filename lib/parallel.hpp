#pragma once
// The one place that knows threads. Every parallel loop of the time loop runs over blocks of a
// fixed size, split into one contiguous range of whole blocks per thread; every reduction adds
// the blocks' partial results in block order afterwards. Force terms see ranges and blocks,
// never threads: a run gives bitwise the same trajectory and energies on any number of threads
// and any split (docs/performance.md, "Threads").
//
// The threads are a team of this library's own (lib/parallel.cpp), started once, that waits for
// work spinning: starting one loop costs far less than OpenMP's parallel region did here, which
// matters for loops of a few microseconds (docs/performance.md).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace fiberdem {

/// Spheres (or rows) per block of a parallel loop, and the step by which the split between the
/// threads moves (balance_threads): a few thousand spheres make enough blocks to give a thread
/// on a slower core fewer of them (docs/performance.md, "Unequal cores").
inline constexpr std::size_t parallel_block = 256;

/// Sets the number of threads of the time loop (>= 1). Not from inside a parallel loop.
void set_thread_count(int threads);
/// Threads the time loop uses.
int thread_count();
/// Cores the process may run on (the default thread count).
int available_cores();

/// The fewest items worth a loop on more than one thread: below it a loop is a few
/// microseconds of work, about what starting the threads costs.
inline constexpr std::size_t default_grain = 2 * parallel_block;

/// Blocks of parallel_block items in [0, n).
inline std::size_t block_count(std::size_t n) { return (n + parallel_block - 1) / parallel_block; }

/// One range of a split of [0, n): items [begin, end), whole blocks, the index-th of count.
struct Range {
    std::size_t begin = 0, end = 0;
    std::size_t index = 0, count = 1;
};

/// How many ranges a loop over [0, n) is split into: thread_count(), or 1 below default_grain.
inline std::size_t range_count(std::size_t n) {
    return n < default_grain ? 1 : static_cast<std::size_t>(thread_count());
}

/// Range `index` of the split of [0, n) into `count` ranges as it stands: contiguous, by the
/// balanced split when one is set for this many blocks and ranges (balance_threads), otherwise
/// the first blocks % count ranges one block more.
Range range_of(std::size_t n, std::size_t index, std::size_t count);

/// Raised whenever the split changes: what a term derives from the ranges (the bonds' schedule)
/// is valid while this stays the same.
std::uint64_t split_version();

namespace detail {
/// Runs job(context, index) for index 0 ... count - 1, each on its own thread (the calling
/// thread takes 0), and returns when all are done. Inside a loop, it runs them in turn on the
/// calling thread.
void run_ranges(std::size_t count, void (*job)(void*, std::size_t), void* context);
}  // namespace detail

/// Runs body(range) for every range of the split of [0, n) into range_count(n) ranges, each on
/// its own thread. A body writes what belongs to its range only.
template <class Body>
void parallel_ranges(std::size_t n, Body&& body) {
    const std::size_t count = range_count(n);
    if (count == 1) {
        body(Range{0, n, 0, 1});
        return;
    }
    struct Context {
        std::remove_reference_t<Body>* body;
        std::size_t n, count;
    } context{std::addressof(body), n, count};
    detail::run_ranges(
        count,
        [](void* c, std::size_t index) {
            const Context& ctx = *static_cast<const Context*>(c);
            (*ctx.body)(range_of(ctx.n, index, ctx.count));
        },
        &context);
}

/// Runs body(begin, end) over [0, n) in blocks of parallel_block, each thread the blocks of its
/// range.
template <class Body>
void parallel_blocks(std::size_t n, Body&& body) {
    parallel_ranges(n, [&](const Range& r) {
        for (std::size_t begin = r.begin; begin < r.end; begin += parallel_block)
            body(begin, begin + parallel_block < r.end ? begin + parallel_block : r.end);
    });
}

/// Partial results of type T (T() is zero, T += T adds), one per block of [0, n); their total
/// adds them in block order, so that it does not depend on the threads.
template <class T>
class BlockSums {
  public:
    /// Sizes for [0, n); a block not written afterwards keeps what it held.
    void prepare(std::size_t n) { partial_.resize(block_count(n)); }
    /// Every block zero, for a loop that adds into the blocks.
    void reset(std::size_t n) { partial_.assign(block_count(n), T()); }
    /// The partial of block b (items [b parallel_block, (b + 1) parallel_block)).
    T& operator[](std::size_t b) { return partial_[b]; }
    T total() const {
        if (partial_.empty()) return T();
        T sum = partial_[0];
        for (std::size_t k = 1; k < partial_.size(); ++k) sum += partial_[k];
        return sum;
    }

  private:
    std::vector<T> partial_;
};

/// As parallel_blocks, where body(begin, end) returns a partial result of type T (T() is zero,
/// T += T adds). The partials are added in block order: the sum does not depend on the threads.
template <class T, class Body>
T parallel_reduce(std::size_t n, Body&& body) {
    BlockSums<T> sums;
    sums.prepare(n);
    parallel_blocks(n, [&](std::size_t begin, std::size_t end) {
        sums[begin / parallel_block] = body(begin, end);
    });
    return sums.total();
}

/// Moves the split of [0, n) one block towards balance by the seconds each thread has worked in
/// loops since the last call (balanced_cut); true when it moved. The time loop calls it every
/// some steps: a thread that shares its core with another process gets fewer spheres. The bits
/// do not change. Not from inside a loop.
bool balance_threads(std::size_t n);

/// Forgets the balanced split: loops use the even split again.
void reset_split();

/// Per thread of the team: seconds it has waited, at the end of loops, for the others (the
/// threads' imbalance; empty before a loop ran on more than one thread).
std::vector<double> thread_wait_seconds();

/// One move of a split towards balance: cut[t] is thread t's first block (threads + 1 entries),
/// work[t] the seconds thread t worked since the last move. Each boundary moves by one block
/// towards the thread with less work when the other's surplus exceeds 1.1 times its own work
/// per block: moving a block of cost c lowers the larger of the two when the surplus d exceeds
/// c, and leaves a surplus 2c - d < 0.9 c the other way, which does not move it back. No
/// thread is left without a block.
std::vector<std::size_t> balanced_cut(std::vector<std::size_t> cut,
                                      const std::vector<double>& work);

}  // namespace fiberdem
