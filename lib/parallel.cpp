#include "lib/parallel.hpp"

#include <sched.h>

#include <atomic>
#include <chrono>
#include <thread>

#ifdef FIBERDEM_OPENMP
#include <omp.h>
#endif

namespace fiberdem {
namespace {

using Clock = std::chrono::steady_clock;

/// One turn of a spin-wait: tells the core that this thread is waiting (less power, and the
/// other thread of a hyperthreaded core runs meanwhile).
inline void pause() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    asm volatile("yield");
#endif
}

/// Waits until ready() and returns true, or returns false once `limit` has passed: spinning for
/// the first `spin` of it, then yielding the core between tries. A barrier's wait is a few
/// microseconds, and the first spin catches most; after it a yield costs a system call (about
/// 1 us) when no other thread wants the core, and hands the core over when one does: more
/// threads than cores (--threads above the cores, a container whose CPU quota is below its
/// cores, tests side by side) then still go on at the pace of the cores, not of the
/// scheduler's time slices.
template <class Ready>
bool wait_for(Ready&& ready, Clock::duration spin, Clock::duration limit) {
    const Clock::time_point start = Clock::now();
    for (;;) {
        for (int k = 0; k < 64; ++k) {  // ~1-2 us between clock reads
            if (ready()) return true;
            pause();
        }
        const Clock::duration waited = Clock::now() - start;
        if (waited > limit) return false;
        if (waited > spin) std::this_thread::yield();
    }
}

constexpr Clock::duration spin_limit = std::chrono::microseconds(20);
/// A thread between runs waits this long before it sleeps: the serial part between two steps'
/// teams takes microseconds, an output milliseconds.
constexpr Clock::duration idle_limit = std::chrono::microseconds(200);

/// True on a thread while it runs a loop's job: a loop started from there runs on it alone.
thread_local bool in_loop = false;

double seconds(Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double>(to - from).count();
}

/// A thread's own counters, each on its own cache line.
struct alignas(64) ThreadSlot {
    std::atomic<std::uint64_t> done{0};  ///< the last run this thread has finished
    double busy = 0.0;                   ///< seconds in jobs since the last balance
    double worked = 0.0;                 ///< seconds in jobs in all
};

/// The threads, started once per thread count: thread 0 is the caller of run(), threads
/// 1 ... size - 1 wait for the runs. A run publishes the job and a new run number; each thread
/// runs the job and records the number as done.
class TeamThreads {
  public:
    explicit TeamThreads(std::size_t size)
        : size_(size), slots_(std::make_unique<ThreadSlot[]>(size)) {
        threads_.reserve(size - 1);
        for (std::size_t t = 1; t < size; ++t) threads_.emplace_back([this, t] { serve(t); });
    }
    ~TeamThreads() {
        stop_.store(true);
        runs_.fetch_add(1);
        runs_.notify_all();
        for (std::thread& t : threads_) t.join();
    }
    TeamThreads(const TeamThreads&) = delete;
    TeamThreads& operator=(const TeamThreads&) = delete;

    std::size_t size() const { return size_; }
    ThreadSlot& slot(std::size_t t) { return slots_[t]; }

    /// job on every thread; returns when all are done. An exception escaping a job ends the
    /// program (std::terminate), as in an OpenMP region.
    void run(void (*job)(void*, std::size_t), void* context) noexcept {
        job_ = job;
        context_ = context;
        const std::uint64_t r = runs_.load(std::memory_order_relaxed) + 1;
        // A release store, not seq_cst: a seq_cst store would stall this thread until the
        // other cores' copies of the line are gone. A thread that falls asleep just as this
        // reads sleeping_ can then miss the wake-up; the wait for the end wakes it again.
        const Clock::time_point start = Clock::now();
        runs_.store(r, std::memory_order_release);
        if (sleeping_.load(std::memory_order_relaxed) > 0) runs_.notify_all();
        in_loop = true;
        job(context, 0);
        in_loop = false;
        const double own = seconds(start, Clock::now());
        slots_[0].busy += own;
        slots_[0].worked += own;
        for (std::size_t t = 1; t < size_; ++t) {
            const auto done = [&] { return slots_[t].done.load(std::memory_order_acquire) >= r; };
            if (wait_for(done, spin_limit, std::chrono::microseconds(100))) continue;
            while (!done()) {
                if (sleeping_.load() > 0) runs_.notify_all();
                std::this_thread::yield();
            }
        }
        wall_ += seconds(start, Clock::now());
    }
    /// Seconds from the start of a run to the end of its last job, in all runs.
    double wall() const { return wall_; }

  private:
    void serve(std::size_t index) {
        std::uint64_t seen = 0;
        ThreadSlot& mine = slots_[index];
        for (;;) {
            std::uint64_t r = seen;
            const auto started = [&] {
                r = runs_.load(std::memory_order_acquire);
                return r != seen;
            };
            if (!wait_for(started, spin_limit, idle_limit)) {
                sleeping_.fetch_add(1);
                for (r = runs_.load(); r == seen; r = runs_.load()) runs_.wait(seen);
                sleeping_.fetch_sub(1);
            }
            if (stop_.load()) return;
            seen = r;
            const Clock::time_point start = Clock::now();
            in_loop = true;
            job_(context_, index);
            in_loop = false;
            const double own = seconds(start, Clock::now());
            mine.busy += own;
            mine.worked += own;
            mine.done.store(r, std::memory_order_release);
        }
    }

    std::size_t size_;
    std::unique_ptr<ThreadSlot[]> slots_;
    double wall_ = 0.0;
    // The run, on one cache line: a waiting thread gets the job with the number in one
    // transfer between the cores. job_ and context_ are written before runs_ (release).
    alignas(64) std::atomic<std::uint64_t> runs_{0};  // runs started
    void (*job_)(void*, std::size_t) = nullptr;
    void* context_ = nullptr;
    std::atomic<bool> stop_{false};
    alignas(64) std::atomic<int> sleeping_{0};  // threads asleep in serve
    std::vector<std::thread> threads_;
};

/// The split of the loops between the threads: thread t takes blocks [first[t], first[t + 1])
/// of `blocks` blocks.
struct Split {
    std::size_t blocks = 0;
    std::vector<std::size_t> first;
    std::uint64_t version = 0;  ///< raised at every change
};

/// The process's thread count, its threads (started at the first loop on more than one) and
/// their split of the work.
struct Threads {
    int count = 0;  // 0: not set yet (all cores)
    std::unique_ptr<TeamThreads> team;
    Split split;
    // What the teams before the current one waited, per thread (thread_wait_seconds).
    std::vector<double> waited_before;

    /// Ends the current team (its threads stop), keeping its account of the waits.
    void end_team() {
        if (!team) return;
        if (waited_before.size() < team->size()) waited_before.resize(team->size(), 0.0);
        for (std::size_t k = 0; k < team->size(); ++k)
            waited_before[k] += team->wall() - team->slot(k).worked;
        team.reset();
    }
};

Threads& threads() {
    static Threads t;
    return t;
}

void set_split(std::size_t blocks, std::vector<std::size_t> first) {
    Split& split = threads().split;
    if (first.empty()) blocks = 0;
    if (split.blocks == blocks && split.first == first) return;
    split.blocks = blocks;
    split.first = std::move(first);
    ++split.version;
}

}  // namespace

void set_thread_count(int count) {
    Threads& t = threads();
    count = count < 1 ? 1 : count;
    if (count == t.count) return;
    t.end_team();
    t.count = count;
}

std::vector<std::size_t> balanced_cut(std::vector<std::size_t> cut,
                                      const std::vector<double>& work) {
    const auto blocks_of = [&](std::size_t t) { return static_cast<double>(cut[t + 1] - cut[t]); };
    for (std::size_t t = 0; t + 2 < cut.size() && t + 1 < work.size(); ++t) {
        const double a = work[t], b = work[t + 1];
        if (a - b > 1.1 * a / blocks_of(t) && cut[t + 1] - cut[t] > 1)
            --cut[t + 1];
        else if (b - a > 1.1 * b / blocks_of(t + 1) && cut[t + 2] - cut[t + 1] > 1)
            ++cut[t + 1];
    }
    return cut;
}

int thread_count() {
    Threads& t = threads();
    if (t.count == 0) t.count = available_cores();  // once: it asks the system
    return t.count;
}

int available_cores() {
    cpu_set_t cpus;
    if (sched_getaffinity(0, sizeof(cpus), &cpus) == 0) return CPU_COUNT(&cpus);
    const unsigned n = std::thread::hardware_concurrency();
    return n > 0 ? static_cast<int>(n) : 1;
}

Range range_of(std::size_t n, std::size_t index, std::size_t count) {
    const std::size_t blocks = block_count(n);
    std::size_t first = 0, last = 0;
    if (const Split& split = threads().split;
        split.blocks == blocks && split.first.size() == count + 1) {
        first = split.first[index];
        last = split.first[index + 1];
    } else {
        const std::size_t q = blocks / count, r = blocks % count;
        first = index * q + (index < r ? index : r);
        last = first + q + (index < r ? 1 : 0);
    }
    const auto at = [n](std::size_t block) {
        return block * parallel_block < n ? block * parallel_block : n;
    };
    return Range{at(first), at(last), index, count};
}

std::uint64_t split_version() { return threads().split.version; }

void reset_split() { set_split(0, {}); }

bool balance_threads(std::size_t n) {
    Threads& t = threads();
    const std::size_t count = range_count(n);
    if (count < 2 || !t.team || t.team->size() != count) return false;
    const std::size_t blocks = block_count(n);
    std::vector<std::size_t> cut(count + 1);
    std::vector<double> busy(count);
    for (std::size_t k = 0; k < count; ++k) {
        cut[k] = range_of(n, k, count).begin / parallel_block;
        busy[k] = t.team->slot(k).busy;
        t.team->slot(k).busy = 0.0;
    }
    cut[count] = blocks;
    const std::vector<std::size_t> moved = balanced_cut(cut, busy);
    if (moved == cut) return false;
    set_split(blocks, moved);
    return true;
}

std::vector<double> thread_wait_seconds() {
    Threads& t = threads();
    std::vector<double> w = t.waited_before;
    if (!t.team) return w;
    // Every loop ends when its last thread does: the others wait for it.
    if (w.size() < t.team->size()) w.resize(t.team->size(), 0.0);
    for (std::size_t k = 0; k < t.team->size(); ++k)
        w[k] += t.team->wall() - t.team->slot(k).worked;
    return w;
}

namespace detail {

void run_ranges(std::size_t count, void (*job)(void*, std::size_t), void* context) {
    Threads& t = threads();
    if (count <= 1 || in_loop) {
        for (std::size_t k = 0; k < count; ++k) job(context, k);
        return;
    }
#ifdef FIBERDEM_OPENMP
    // OpenMP's region in place of the team, for the comparison: no busy times (the split stays
    // even), the same bits.
    (void)t;
#pragma omp parallel num_threads(static_cast <int>(count))
    {
        in_loop = true;
        job(context, static_cast<std::size_t>(omp_get_thread_num()));
        in_loop = false;
    }
    return;
#endif
    if (!t.team || t.team->size() != count) {
        t.end_team();
        t.team = std::make_unique<TeamThreads>(count);
    }
    t.team->run(job, context);
}

}  // namespace detail

}  // namespace fiberdem
