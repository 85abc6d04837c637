// fiberdem_peak: the machine's peak for the roofline of bench/README.md (issue 7).
//
//   fiberdem_peak [--threads T] [--json FILE] [--quick]
//
// Measures on T threads (default 1, each on its own arrays, started together):
//   - double-precision FMA throughput, scalar and AVX2 (GFLOP/s, an FMA = 2 flops);
//   - a STREAM-triad-like a = b + s c over 3 x 64 MiB (memory), 4 MiB and 256 KiB working sets
//     (caches), in GB/s counting the bytes read and written (24 per element; the write-allocate
//     read of a is not counted, as in STREAM).
// Each figure is the median of 5 repetitions (--quick: tiny sizes, one repetition, for CTest).
// Exits non-zero when a figure is not a finite positive number.

#include <immintrin.h>

#include <algorithm>
#include <barrier>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

bool has_avx2_fma() {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

// --- FMA throughput -----------------------------------------------------------------------------
// 12 independent chains a = a b + c: more than FMA latency (4-5 cycles) x FMA units (2) of current
// x86 cores, so the loop is throughput-bound, and few enough to stay in the 16 vector registers.
// b < 1 makes each chain converge to c / (1 - b): no overflow, no denormals.
constexpr int kChains = 12;

// Scalar with FMA instructions. The empty asm makes each accumulator a separate register each
// iteration, so the compiler cannot pack the chains into vectors behind our back.
__attribute__((target("fma"), noinline)) double fma_scalar_fma(long iters, double b, double c) {
    double a0 = 0.0, a1 = 0.1, a2 = 0.2, a3 = 0.3, a4 = 0.4, a5 = 0.5;
    double a6 = 0.6, a7 = 0.7, a8 = 0.8, a9 = 0.9, a10 = 1.0, a11 = 1.1;
    for (long i = 0; i < iters; ++i) {
        a0 = __builtin_fma(a0, b, c);
        a1 = __builtin_fma(a1, b, c);
        a2 = __builtin_fma(a2, b, c);
        a3 = __builtin_fma(a3, b, c);
        a4 = __builtin_fma(a4, b, c);
        a5 = __builtin_fma(a5, b, c);
        a6 = __builtin_fma(a6, b, c);
        a7 = __builtin_fma(a7, b, c);
        a8 = __builtin_fma(a8, b, c);
        a9 = __builtin_fma(a9, b, c);
        a10 = __builtin_fma(a10, b, c);
        a11 = __builtin_fma(a11, b, c);
        __asm__ __volatile__("" : "+x"(a0), "+x"(a1), "+x"(a2), "+x"(a3), "+x"(a4), "+x"(a5));
        __asm__ __volatile__("" : "+x"(a6), "+x"(a7), "+x"(a8), "+x"(a9), "+x"(a10), "+x"(a11));
    }
    return a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9 + a10 + a11;
}

// Scalar fallback for a CPU without FMA: a multiply and an add, counted as one FMA (2 flops).
__attribute__((noinline)) double fma_scalar_plain(long iters, double b, double c) {
    double a0 = 0.0, a1 = 0.1, a2 = 0.2, a3 = 0.3, a4 = 0.4, a5 = 0.5;
    double a6 = 0.6, a7 = 0.7, a8 = 0.8, a9 = 0.9, a10 = 1.0, a11 = 1.1;
    for (long i = 0; i < iters; ++i) {
        a0 = a0 * b + c;
        a1 = a1 * b + c;
        a2 = a2 * b + c;
        a3 = a3 * b + c;
        a4 = a4 * b + c;
        a5 = a5 * b + c;
        a6 = a6 * b + c;
        a7 = a7 * b + c;
        a8 = a8 * b + c;
        a9 = a9 * b + c;
        a10 = a10 * b + c;
        a11 = a11 * b + c;
        __asm__ __volatile__("" : "+x"(a0), "+x"(a1), "+x"(a2), "+x"(a3), "+x"(a4), "+x"(a5));
        __asm__ __volatile__("" : "+x"(a6), "+x"(a7), "+x"(a8), "+x"(a9), "+x"(a10), "+x"(a11));
    }
    return a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9 + a10 + a11;
}

__attribute__((target("avx2,fma"), noinline)) double fma_avx2(long iters, double b, double c) {
    const __m256d vb = _mm256_set1_pd(b), vc = _mm256_set1_pd(c);
    __m256d a0 = _mm256_set1_pd(0.0), a1 = _mm256_set1_pd(0.1), a2 = _mm256_set1_pd(0.2);
    __m256d a3 = _mm256_set1_pd(0.3), a4 = _mm256_set1_pd(0.4), a5 = _mm256_set1_pd(0.5);
    __m256d a6 = _mm256_set1_pd(0.6), a7 = _mm256_set1_pd(0.7), a8 = _mm256_set1_pd(0.8);
    __m256d a9 = _mm256_set1_pd(0.9), a10 = _mm256_set1_pd(1.0), a11 = _mm256_set1_pd(1.1);
    for (long i = 0; i < iters; ++i) {
        a0 = _mm256_fmadd_pd(a0, vb, vc);
        a1 = _mm256_fmadd_pd(a1, vb, vc);
        a2 = _mm256_fmadd_pd(a2, vb, vc);
        a3 = _mm256_fmadd_pd(a3, vb, vc);
        a4 = _mm256_fmadd_pd(a4, vb, vc);
        a5 = _mm256_fmadd_pd(a5, vb, vc);
        a6 = _mm256_fmadd_pd(a6, vb, vc);
        a7 = _mm256_fmadd_pd(a7, vb, vc);
        a8 = _mm256_fmadd_pd(a8, vb, vc);
        a9 = _mm256_fmadd_pd(a9, vb, vc);
        a10 = _mm256_fmadd_pd(a10, vb, vc);
        a11 = _mm256_fmadd_pd(a11, vb, vc);
    }
    const __m256d s =
        _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_add_pd(a0, a1), _mm256_add_pd(a2, a3)),
                                    _mm256_add_pd(_mm256_add_pd(a4, a5), _mm256_add_pd(a6, a7))),
                      _mm256_add_pd(_mm256_add_pd(a8, a9), _mm256_add_pd(a10, a11)));
    double lanes[4];
    _mm256_storeu_pd(lanes, s);
    return lanes[0] + lanes[1] + lanes[2] + lanes[3];
}

// --- triad
// ----------------------------------------------------------------------------------------

__attribute__((noinline)) void triad_plain(double* __restrict a, const double* __restrict b,
                                           const double* __restrict c, double s, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
}

// n is a multiple of 4 and the arrays 64-byte aligned (see Arrays).
__attribute__((target("avx2,fma"), noinline)) void triad_avx2(double* __restrict a,
                                                              const double* __restrict b,
                                                              const double* __restrict c, double s,
                                                              std::size_t n) {
    const __m256d vs = _mm256_set1_pd(s);
    for (std::size_t i = 0; i < n; i += 4)
        _mm256_store_pd(a + i, _mm256_fmadd_pd(vs, _mm256_load_pd(c + i), _mm256_load_pd(b + i)));
}

struct FreeDeleter {
    void operator()(double* p) const { std::free(p); }
};

// The three arrays of one thread, allocated and first touched by that thread (its own pages).
struct Arrays {
    std::size_t n;
    std::unique_ptr<double[], FreeDeleter> a, b, c;
    explicit Arrays(std::size_t n_) : n(n_), a(alloc(n_)), b(alloc(n_)), c(alloc(n_)) {
        for (std::size_t i = 0; i < n; ++i) {
            a[i] = 0.0;
            b[i] = 1.0 + 1e-9 * static_cast<double>(i % 1000);
            c[i] = 2.0;
        }
    }
    static double* alloc(std::size_t n) {
        auto* p = static_cast<double*>(std::aligned_alloc(64, n * sizeof(double)));
        if (p == nullptr) {
            std::fprintf(stderr, "fiberdem_peak: cannot allocate %zu bytes\n", n * sizeof(double));
            std::exit(2);
        }
        return p;
    }
};

// --- harness
// --------------------------------------------------------------------------------------

// Runs body(thread) on `threads` threads `reps + 1` times in lock step (a barrier before each);
// the first round warms up (page faults, caches, clock ramp) and is dropped. Returns each round's
// wall time from the first thread's start to the last thread's end.
template <class Prepare, class Body>
std::vector<double> lockstep(int threads, int reps, Prepare prepare, Body body) {
    const int rounds = reps + 1;
    std::vector<Clock::time_point> t0(static_cast<std::size_t>(rounds * threads));
    std::vector<Clock::time_point> t1(t0.size());
    std::barrier sync(threads);
    auto worker = [&](int t) {
        auto state = prepare(t);
        for (int r = 0; r < rounds; ++r) {
            sync.arrive_and_wait();
            const auto idx = static_cast<std::size_t>(r * threads + t);
            t0[idx] = Clock::now();
            body(state);
            t1[idx] = Clock::now();
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
    worker(0);
    for (auto& th : pool) th.join();
    std::vector<double> out;
    for (int r = 1; r < rounds; ++r) {
        Clock::time_point start = Clock::time_point::max(), end = Clock::time_point::min();
        for (int t = 0; t < threads; ++t) {
            const auto idx = static_cast<std::size_t>(r * threads + t);
            start = std::min(start, t0[idx]);
            end = std::max(end, t1[idx]);
        }
        out.push_back(std::chrono::duration<double>(end - start).count());
    }
    return out;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

volatile double g_sink;  // keeps every kernel's result alive

struct Figure {
    std::string key, label, unit, detail;
    double value;
    // The kernel's result and its closed form (FMA chains only): equal, the kernel ran the flops
    // it is credited with.
    double result = 0.0, expected = 0.0;
};

Figure fma_figure(bool avx2, bool have_fma, int threads, int reps, long iters) {
    const double b = 0.999999, c = 1e-6;
    auto prepare = [](int) { return 0; };
    auto body = [&](int) {
        if (avx2)
            g_sink = fma_avx2(iters, b, c);
        else
            g_sink = have_fma ? fma_scalar_fma(iters, b, c) : fma_scalar_plain(iters, b, c);
    };
    const double secs = median(lockstep(threads, reps, prepare, body));
    const double flops = 2.0 * kChains * (avx2 ? 4 : 1) * static_cast<double>(iters) * threads;
    std::string detail = std::to_string(kChains) + " chains";
    if (!avx2) detail += have_fma ? ", vfmadd..sd" : ", mulsd + addsd (no FMA on this CPU)";
    // Chain k starts at 0.1 k: after n steps a = F + (0.1 k - F) b^n with F = c / (1 - b).
    const double F = c / (1.0 - b), bn = std::pow(b, static_cast<double>(iters));
    double expected = 0.0;
    for (int k = 0; k < kChains; ++k) expected += F + (0.1 * k - F) * bn;
    expected *= avx2 ? 4 : 1;
    return {avx2 ? "fma_avx2_gflops" : "fma_scalar_gflops",
            avx2 ? "FMA, AVX2" : "FMA, scalar",
            "GFLOP/s",
            detail,
            flops / secs * 1e-9,
            g_sink,
            expected};
}

Figure triad_figure(const std::string& key, const std::string& label, std::size_t bytes_total,
                    double traffic_per_thread, bool avx2, int threads, int reps) {
    // Three arrays of n doubles each, n a multiple of 8 (whole 64-byte lines, the AVX2 step).
    const std::size_t n = std::max<std::size_t>(8, bytes_total / (3 * sizeof(double)) / 8 * 8);
    const double pass_bytes = 3.0 * sizeof(double) * static_cast<double>(n);
    const long passes = std::max(1L, std::lround(traffic_per_thread / pass_bytes));
    auto prepare = [n](int) { return std::make_unique<Arrays>(n); };
    auto body = [&](std::unique_ptr<Arrays>& arr) {
        for (long p = 0; p < passes; ++p) {
            if (avx2)
                triad_avx2(arr->a.get(), arr->b.get(), arr->c.get(), 0.5, n);
            else
                triad_plain(arr->a.get(), arr->b.get(), arr->c.get(), 0.5, n);
            __asm__ __volatile__("" : : : "memory");  // each pass really stores
        }
        g_sink = arr->a[n / 2];
    };
    const double secs = median(lockstep(threads, reps, prepare, body));
    const double array_kib = static_cast<double>(n) * sizeof(double) / 1024.0;
    char detail[160];
    std::snprintf(detail, sizeof detail, "3 x %.4g %s per thread, %ld passes, %s",
                  array_kib >= 1024.0 ? array_kib / 1024.0 : array_kib,
                  array_kib >= 1024.0 ? "MiB" : "KiB", passes, avx2 ? "AVX2" : "plain C++");
    return {key, label, "GB/s", detail,
            pass_bytes * static_cast<double>(passes) * threads / secs * 1e-9};
}

std::string json_escape(const std::string& s) {
    std::string out;
    for (char ch : s) {
        if (ch == '"' || ch == '\\') out += '\\';
        out += ch;
    }
    return out;
}

int usage(const char* msg) {
    std::fprintf(stderr,
                 "fiberdem_peak: %s\nusage: fiberdem_peak [--threads T] [--json FILE] [--quick]\n",
                 msg);
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    int threads = 1;
    bool quick = false;
    std::string json;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--quick") {
            quick = true;
        } else if (arg == "--threads" && i + 1 < argc) {
            char* end = nullptr;
            const long t = std::strtol(argv[++i], &end, 10);
            if (*end != '\0' || t < 1 || t > 256) return usage("--threads: expected 1..256");
            threads = static_cast<int>(t);
        } else if (arg == "--json" && i + 1 < argc) {
            json = argv[++i];
        } else if (arg == "-h" || arg == "--help") {
            std::printf("usage: fiberdem_peak [--threads T] [--json FILE] [--quick]\n");
            return 0;
        } else {
            return usage(("unknown or incomplete argument " + arg).c_str());
        }
    }

    const bool avx2 = has_avx2_fma();
    const int reps = quick ? 1 : 5;
    const long iters = quick ? 2000000 : 50000000;
    constexpr std::size_t KiB = 1024, MiB = 1024 * KiB;
    // Memory: 3 x 64 MiB, far above any last-level cache; cache traffic per repetition sized for
    // ~0.05 s at ~100 GB/s, memory ~10 passes.
    const std::size_t mem_bytes = quick ? 3 * 2 * MiB : 3 * 64 * MiB;
    const double mem_traffic = quick ? 2.0 * mem_bytes : 10.0 * mem_bytes;
    const double cache_traffic = quick ? 64.0 * MiB : 4096.0 * MiB;

    std::vector<Figure> figs;
    figs.push_back(fma_figure(false, avx2 || __builtin_cpu_supports("fma"), threads, reps, iters));
    if (avx2) figs.push_back(fma_figure(true, true, threads, reps, iters));
    figs.push_back(triad_figure("triad_memory_gbs", "triad, memory", mem_bytes, mem_traffic, avx2,
                                threads, reps));
    figs.push_back(triad_figure("triad_4mib_gbs", "triad, 4 MiB", 4 * MiB, cache_traffic, avx2,
                                threads, reps));
    figs.push_back(triad_figure("triad_256kib_gbs", "triad, 256 KiB", 256 * KiB, cache_traffic,
                                avx2, threads, reps));

    std::printf("fiberdem_peak: %d thread%s, AVX2+FMA %s, median of %d%s\n", threads,
                threads == 1 ? "" : "s", avx2 ? "yes" : "no", reps, quick ? " (quick)" : "");
    std::printf("%-16s %10s  %-8s %s\n", "measure", "value", "unit", "detail");
    bool ok = true;
    for (const auto& f : figs) {
        std::printf("%-16s %10.2f  %-8s %s\n", f.label.c_str(), f.value, f.unit.c_str(),
                    f.detail.c_str());
        ok = ok && std::isfinite(f.value) && f.value > 0.0;
    }

    if (!json.empty()) {
        std::FILE* out = std::fopen(json.c_str(), "w");
        if (out == nullptr) {
            std::fprintf(stderr, "fiberdem_peak: cannot write %s: %s\n", json.c_str(),
                         std::strerror(errno));
            return 1;
        }
        std::fprintf(out,
                     "{\n  \"threads\": %d,\n  \"avx2_fma\": %s,\n  \"repetitions\": %d,\n"
                     "  \"quick\": %s",
                     threads, avx2 ? "true" : "false", reps, quick ? "true" : "false");
        for (const auto& f : figs) std::fprintf(out, ",\n  \"%s\": %.6g", f.key.c_str(), f.value);
        std::fprintf(out, ",\n  \"detail\": {");
        for (std::size_t i = 0; i < figs.size(); ++i)
            std::fprintf(out, "%s\n    \"%s\": \"%s\"", i ? "," : "", figs[i].key.c_str(),
                         json_escape(figs[i].detail).c_str());
        std::fprintf(out, "\n  },\n  \"fma_check\": {");
        bool first = true;
        for (const auto& f : figs)
            if (f.expected != 0.0) {
                std::fprintf(out, "%s\n    \"%s\": [%.17g, %.17g]", first ? "" : ",", f.key.c_str(),
                             f.result, f.expected);
                first = false;
            }
        std::fprintf(out, "\n  }\n}\n");
        if (std::fclose(out) != 0) {
            std::fprintf(stderr, "fiberdem_peak: error writing %s\n", json.c_str());
            return 1;
        }
    }
    if (!ok) {
        std::fprintf(stderr, "fiberdem_peak: a figure is not a finite positive number\n");
        return 1;
    }
    return 0;
}
