#include <malloc.h>

#include "app/cli.hpp"

int main(int argc, char** argv) {
#ifdef M_TRIM_THRESHOLD
    // Every output step, VTK's writer and zlib allocate and free some hundred kilobytes per
    // array. glibc's default gives the top of the heap back to the kernel after each free and
    // faults it in again at the next allocation, which made an output of 4,000 spheres cost
    // 30-50 ms (mostly page faults). Keeping up to 64 MiB of freed heap makes it 2.5 times
    // faster; the peak resident memory does not grow, the freed memory is reused.
    mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
#ifdef M_ARENA_MAX
    // The time loop allocates rarely (neighbour rebuilds, outputs): one heap for all threads
    // lets a thread reuse what another freed, rather than each keeping an arena of its own.
    mallopt(M_ARENA_MAX, 1);
#endif
    return fiberdem::app::main_cli(argc, argv);
}
