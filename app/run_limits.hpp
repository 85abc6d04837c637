#pragma once
// What a run can represent and afford, checked before it allocates or steps (issue 19): a finite,
// positive time step, a step count that fits, an output interval in whole steps, and a memory
// estimate from the sphere and bond counts against the machine's available memory.

#include <cstddef>
#include <optional>
#include <string>

#include "app/scene.hpp"
#include "lib/force/force_term.hpp"
#include "lib/state/particles.hpp"

namespace fiberdem::app {

/// The largest step count a run accepts: 2^53, so that every step number and step x dt is exact
/// in a double.
inline constexpr double max_steps = 9007199254740992.0;

/// Nothing, or why the run cannot step: dt [s] not finite and > 0 (naming the scene key, or the
/// governing limit of dt = "auto" and the material values it comes from), or duration / dt
/// steps beyond max_steps (with `steps` given, only dt is checked). The message gives the value
/// and what is valid.
std::optional<std::string> check_time_step(const Scene& scene, double dt,
                                           const std::optional<TimeStepLimit>& governing,
                                           std::optional<long> steps);

/// Nothing, or why the spheres' state cannot be represented over a run of `run_time` [s]: a
/// sphere whose mass or moment of inertia is not a normal double (density x radius^3 under- or
/// overflowing), or a speed bound (the fastest initial speed + |gravity| x run_time) at which the
/// kinetic energy or the squared momentum of the energy balance would exceed 1e300. Names the
/// keys and values.
std::optional<std::string> check_representable(const Scene& scene, const Particles& particles,
                                               double run_time);

/// Steps between outputs: output_interval / dt rounded to a whole number >= 1; the largest long
/// (first and last state only) for an interval of 0 or one beyond the run's `steps`.
long output_every(double output_interval, double dt, long steps);

/// Memory a model needs while it runs [bytes], from its counts.
struct MemoryEstimate {
    double spheres = 0.0;
    double bonds = 0.0;
    double bytes = 0.0;
};

/// Bytes per sphere and per bond of a running model: the state, forces, the time loop's copies,
/// the neighbour list with its contacts and an output step's arrays. Measured: 350-380 B per
/// sphere with its bond (bench/fiber_pile, 50,000 spheres, peak RSS less that of an empty run),
/// 530 with the output thread's copy (runs below 128 MiB of it, docs/performance.md); the rest
/// is room for the contacts of a dense pile, 32 B per listed pair. Not much more: a scene that
/// fits the machine must not be refused.
inline constexpr double bytes_per_sphere = 500.0;
inline constexpr double bytes_per_bond = 100.0;

/// The estimate for `spheres` spheres and `bonds` bonds.
MemoryEstimate estimate_memory(double spheres, double bonds);

/// MemAvailable of /proc/meminfo [bytes], or nothing where it cannot be read.
std::optional<double> available_memory();

/// Nothing, or the message refusing a model of `estimate` on a machine with `available` bytes:
/// "<what>: about N spheres and M bonds need about B bytes; the machine has A bytes available".
std::optional<std::string> check_memory(const std::string& what, const MemoryEstimate& estimate,
                                        std::optional<double> available);

/// "1.2 GB" style size.
std::string format_bytes(double bytes);

}  // namespace fiberdem::app
