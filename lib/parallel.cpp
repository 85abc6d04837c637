#include "lib/parallel.hpp"

#include <omp.h>

#include <chrono>

namespace fiberdem {

void set_thread_count(int threads) {
    omp_set_dynamic(0);  // every team has exactly this many threads (the bonds' schedule)
    omp_set_num_threads(threads < 1 ? 1 : threads);
}

int thread_count() { return omp_get_max_threads(); }

int available_cores() { return omp_get_num_procs(); }

int thread_index() { return omp_get_thread_num(); }

int team_size() { return omp_get_num_threads(); }

void Team::barrier() const {
    if (size == 1) return;
    if (waited == nullptr) {
#pragma omp barrier
        return;
    }
    const auto from = std::chrono::steady_clock::now();
#pragma omp barrier
    *waited += std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count();
}

}  // namespace fiberdem
