#pragma once
// Hot loops are compiled three times, for any x86-64, for x86-64-v3 (AVX2 + FMA) and for
// x86-64-v4 (AVX-512: the same 4-wide vectors, but 32 registers instead of 16, so that the bond
// kernel spills less); the dynamic loader picks the one this CPU runs, so the default build stays
// portable and still uses FMA where it exists. A FIBERDEM_NATIVE build (-march=native) needs none.
//
// A loop whose best form differs by CPU (the bond, contact and wall loops: eight lanes with
// AVX-512, four elsewhere) runs through in_fastest_lanes (lib/simd/lanes.hpp), which compiles
// its AVX-512 form with FIBERDEM_AVX512_LOOP and picks it when cpu_runs_avx512().

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(FIBERDEM_NATIVE)
#define FIBERDEM_DISPATCH 1
#define FIBERDEM_HOT_LOOP \
    __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4"), flatten))
#define FIBERDEM_AVX512_LOOP __attribute__((target("arch=x86-64-v4"), flatten))

namespace fiberdem {
/// Whether this CPU runs x86-64-v4 code (AVX-512 F, BW, CD, DQ, VL); asked once.
inline bool cpu_runs_avx512() {
    static const bool yes =
        __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl");
    return yes;
}
}  // namespace fiberdem
#else
#define FIBERDEM_DISPATCH 0
#define FIBERDEM_HOT_LOOP
#endif
