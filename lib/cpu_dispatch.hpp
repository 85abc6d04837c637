#pragma once
// Hot loops are compiled three times, for any x86-64, for x86-64-v3 (AVX2 + FMA) and for
// x86-64-v4 (AVX-512: the same 4-wide vectors, but 32 registers instead of 16, so that the bond
// kernel spills less); the dynamic loader picks the one this CPU runs, so the default build stays
// portable and still uses FMA where it exists. A FIBERDEM_NATIVE build (-march=native) needs none.

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(FIBERDEM_NATIVE)
#define FIBERDEM_HOT_LOOP \
    __attribute__((target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4"), flatten))
#else
#define FIBERDEM_HOT_LOOP
#endif
