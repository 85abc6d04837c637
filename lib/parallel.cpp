#include "lib/parallel.hpp"

#include <sched.h>

#include <chrono>
#include <thread>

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

template <class Ready>
void wait_until(Ready&& ready) {
    wait_for(ready, spin_limit, Clock::duration::max());
}

/// True on a thread while it runs a team's job: a team started from there runs as a team of one.
thread_local bool in_team = false;

/// The threads of the teams, started once per thread count: thread 0 is the caller of run(),
/// threads 1 ... size - 1 wait for the runs. A run publishes the job and a new run number; each
/// thread runs the job and records the number as done.
class TeamThreads {
  public:
    explicit TeamThreads(std::size_t size)
        : size_(size),
          counts_(std::make_unique<BarrierCount[]>(size)),
          done_(std::make_unique<BarrierCount[]>(size)) {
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

    /// job on every thread; returns when all are done. An exception escaping a job ends the
    /// program (std::terminate), as in an OpenMP region: the other threads may be waiting for
    /// this one at a barrier.
    void run(void (*job)(void*, const Team&), void* context) noexcept {
        job_ = job;
        context_ = context;
        const std::uint64_t r = runs_.load(std::memory_order_relaxed) + 1;
        // A release store, not seq_cst: a seq_cst store would stall this thread until the
        // other cores' copies of the line are gone. A thread that falls asleep just as this
        // reads sleeping_ can then miss the wake-up; the wait for the end wakes it again.
        runs_.store(r, std::memory_order_release);
        if (sleeping_.load(std::memory_order_relaxed) > 0) runs_.notify_all();
        in_team = true;
        job(context, Team{0, size_, nullptr, counts_.get()});
        in_team = false;
        for (std::size_t t = 1; t < size_; ++t) {
            const auto done = [&] { return done_[t].passed.load(std::memory_order_acquire) >= r; };
            if (wait_for(done, spin_limit, std::chrono::microseconds(100))) continue;
            while (!done()) {
                if (sleeping_.load() > 0) runs_.notify_all();
                std::this_thread::yield();
            }
        }
    }

  private:
    void serve(std::size_t index) {
        std::uint64_t seen = 0;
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
            in_team = true;
            job_(context_, Team{index, size_, nullptr, counts_.get()});
            in_team = false;
            done_[index].passed.store(r, std::memory_order_release);
        }
    }

    std::size_t size_;
    std::unique_ptr<BarrierCount[]> counts_;  // barriers passed, per thread (Team::barrier)
    std::unique_ptr<BarrierCount[]> done_;    // the last run done, per thread
    // The run, on one cache line: a waiting thread gets the job with the number in one
    // transfer between the cores. job_ and context_ are written before runs_ (release).
    alignas(64) std::atomic<std::uint64_t> runs_{0};  // runs started
    void (*job_)(void*, const Team&) = nullptr;
    void* context_ = nullptr;
    std::atomic<bool> stop_{false};
    alignas(64) std::atomic<int> sleeping_{0};  // threads asleep in serve
    std::vector<std::thread> threads_;
};

/// The process's thread count, its threads (started at the first team) and their division
/// of the work.
struct Threads {
    int count = 0;  // 0: not set yet (all cores)
    std::unique_ptr<TeamThreads> team;
    TeamCut cut;
};

Threads& threads() {
    static Threads t;
    return t;
}

}  // namespace

void set_thread_count(int count) {
    Threads& t = threads();
    count = count < 1 ? 1 : count;
    if (count == t.count) return;
    t.team.reset();
    t.count = count;
}

void set_team_cut(std::size_t blocks, std::vector<std::size_t> first) {
    TeamCut& cut = threads().cut;
    if (first.empty()) blocks = 0;
    if (cut.blocks == blocks && cut.first == first) return;
    cut.blocks = blocks;
    cut.first = std::move(first);
    ++cut.version;
}

const TeamCut& team_cut() { return threads().cut; }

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

void Team::arrive() const {
    if (size == 1) return;
    std::atomic<std::uint64_t>& mine = counts[index].passed;
    mine.store(mine.load(std::memory_order_relaxed) + 1, std::memory_order_release);
}

void Team::wait() const {
    if (size == 1) return;
    const auto from = waited != nullptr ? Clock::now() : Clock::time_point{};
    const std::uint64_t k = counts[index].passed.load(std::memory_order_relaxed);
    for (std::size_t t = 0; t < size; ++t) {
        if (t == index) continue;
        wait_until([&] { return counts[t].passed.load(std::memory_order_acquire) >= k; });
    }
    if (waited != nullptr) *waited += std::chrono::duration<double>(Clock::now() - from).count();
}

namespace detail {

void run_on_team(std::size_t size, void (*job)(void*, const Team&), void* context) {
    Threads& t = threads();
    if (size <= 1 || in_team) {
        job(context, Team{});
        return;
    }
    if (!t.team || t.team->size() != size) {
        t.team.reset();
        t.team = std::make_unique<TeamThreads>(size);
    }
    t.team->run(job, context);
}

}  // namespace detail

}  // namespace fiberdem
