#pragma once
// Hot loops are compiled twice, for any x86-64 and for x86-64-v3 (AVX2 + FMA); the dynamic loader
// picks the one this CPU runs, so the default build stays portable and still uses FMA where it
// exists. A FIBERDEM_NATIVE build (-march=native) needs neither.

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(FIBERDEM_NATIVE)
#define FIBERDEM_HOT_LOOP __attribute__((target_clones("default", "arch=x86-64-v3"), flatten))
#else
#define FIBERDEM_HOT_LOOP
#endif
