# fiberdem_peak: the machine's FMA throughput and triad bandwidth for the roofline of
# bench/README.md. Standard library only; -O2 (after the build type's flags, so it wins) keeps the
# kernels as written, and the AVX2/FMA kernels get their ISA per function (the default build runs
# on any x86-64; the program checks the CPU at run time).
find_package(Threads REQUIRED)
add_executable(fiberdem_peak peak/peak.cpp)
target_compile_options(fiberdem_peak PRIVATE -O2)
target_link_libraries(fiberdem_peak PRIVATE Threads::Threads fiberdem_warnings)

# fiberdem_sphere_update: the integrator alone, ns per sphere-step against N (bench/README.md).
add_executable(fiberdem_sphere_update kernels/sphere_update.cpp)
target_link_libraries(fiberdem_sphere_update PRIVATE fiberdem_lib fiberdem_warnings)
