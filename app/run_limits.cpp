#include "app/run_limits.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace fiberdem::app {
namespace {

std::string num(double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", x);
    return buffer;
}

}  // namespace

std::optional<std::string> check_time_step(const Scene& scene, double dt,
                                           const std::optional<TimeStepLimit>& governing,
                                           std::optional<long> steps) {
    const std::string file = scene.file.string() + ": ";
    if (!(std::isfinite(dt) && dt > 0.0)) {
        if (scene.simulation.dt)
            return file + "simulation.dt = " + num(dt) + " s: must be a finite number > 0 s";
        std::string why = file + "simulation.dt = \"auto\" gives dt = " + num(dt) + " s";
        if (governing)
            why += " from the critical step " + num(governing->dt) + " s of " + governing->term +
                   " (" + governing->mode + ")";
        else
            why += " from simulation.duration = " + num(scene.simulation.duration) + " s / 1000";
        return why +
               ": the material values (density, fiberStiffnessYM, youngsModulus) or the speeds "
               "are beyond what a double represents; give values of physical size, or a "
               "finite simulation.dt";
    }
    if (steps) return std::nullopt;
    const double n = std::ceil(scene.simulation.duration / dt - 1e-9);
    if (!(n <= max_steps)) {
        return file + "simulation.duration = " + num(scene.simulation.duration) +
               " s at dt = " + num(dt) + " s is " + num(n) +
               " steps: at most 2^53 = " + num(max_steps) +
               " steps are representable; give a shorter duration or a larger dt" +
               (scene.simulation.dt ? "" : " (dt = \"auto\" follows from the materials)");
    }
    return std::nullopt;
}

std::optional<std::string> check_representable(const Scene& scene, const Particles& p,
                                               double run_time) {
    const std::string file = scene.file.string() + ": ";
    double mass = 0.0, v_0 = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!std::isnormal(p.mass[i]) || !std::isnormal(p.inertia[i])) {
            const MaterialSpec& m = scene.materials[static_cast<std::size_t>(p.material[i])];
            return file + "materials." + m.name + ".density = " + num(m.density) +
                   " kg/m^3 with radius " + num(p.radius[i]) + " m gives a sphere of mass " +
                   num(p.mass[i]) + " kg and moment of inertia " + num(p.inertia[i]) +
                   " kg m^2: not representable in double precision (valid: both between 1e-300 "
                   "and 1e300); give values of physical size";
        }
        mass += p.mass[i];
        v_0 = std::max(v_0, p.velocity[i].stableNorm());  // no overflow of the squares
    }
    const double g = scene.simulation.gravity.stableNorm();
    const double v = v_0 + g * run_time;
    const double momentum = mass * v, kinetic = 0.5 * mass * v * v;
    if (std::isfinite(v) && momentum * momentum < 1e300 && kinetic < 1e300) return std::nullopt;
    return file + "the spheres (" + num(mass) + " kg in all) reach up to " + num(v) +
           " m/s (initial speeds up to " + num(v_0) + " m/s, simulation.gravity = " + num(g) +
           " m/s^2 over " + num(run_time) + " s): a kinetic energy of " + num(kinetic) +
           " J and a momentum of " + num(momentum) +
           " kg m/s, whose square the energy balance needs, beyond 1e300: not representable in "
           "double precision; give densities, velocities and gravity of physical size";
}

long output_every(double output_interval, double dt, long steps) {
    const double per_output = output_interval / dt;
    if (!(output_interval > 0.0) || !(per_output < static_cast<double>(steps)))
        return std::numeric_limits<long>::max();
    return std::max(1L, std::lround(per_output));
}

MemoryEstimate estimate_memory(double spheres, double bonds) {
    return {spheres, bonds, spheres * bytes_per_sphere + bonds * bytes_per_bond};
}

std::optional<double> available_memory() {
    std::ifstream in("/proc/meminfo");
    std::string key;
    double value = 0.0;
    std::string unit;
    while (in >> key >> value) {
        std::getline(in, unit);
        if (key == "MemAvailable:") return value * 1024.0;  // kB
    }
    return std::nullopt;
}

std::string format_bytes(double bytes) {
    const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
    int u = 0;
    while (bytes >= 1000.0 && u < 6) {
        bytes /= 1000.0;
        ++u;
    }
    return num(std::round(bytes * 10.0) / 10.0) + " " + units[u];
}

std::optional<std::string> check_memory(const std::string& what, const MemoryEstimate& estimate,
                                        std::optional<double> available) {
    if (!available || estimate.bytes <= *available) return std::nullopt;
    return what + ": about " + num(estimate.spheres) + " spheres and " + num(estimate.bonds) +
           " bonds need about " + format_bytes(estimate.bytes) + " (" + num(estimate.bytes) +
           " bytes); the machine has " + format_bytes(*available) +
           " available (MemAvailable in /proc/meminfo): use a larger spacing or fewer copies";
}

}  // namespace fiberdem::app
