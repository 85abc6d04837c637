// fiberdem_sphere_update: the integrator's cost per sphere and step against the number of
// spheres, with nothing else in the loop (bench/README.md, "Roofline"). Flat from a set that
// fits L2 to one that streams from memory means the update is bound by its own instructions
// and their dependency chains, not by memory (docs/performance.md, "The sphere update").
//
//   fiberdem_sphere_update [repetitions]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "lib/integrate/velocity_verlet.hpp"
#include "lib/parallel.hpp"

using namespace fiberdem;

namespace {

/// Median ns per sphere-step of half kick + drift + half kick of n moving, turning spheres, over
/// `repetitions` runs.
double ns_per_sphere_step(std::size_t n, int repetitions) {
    Particles p;
    for (std::size_t i = 0; i < n; ++i) {
        p.add(Vec3(1e-3 * static_cast<double>(i), 0.0, 0.0), 0.5e-3, 1000.0, 0, 0);
        p.velocity[i] = Vec3(0.1, 0.2, -0.3);
        p.angular_velocity[i] = Vec3(10.0, 20.0, 30.0);
    }
    ForceTorque ft;
    ft.reset(n);
    VelocityVerlet vv;
    const std::size_t steps = std::max<std::size_t>(200, 4'000'000 / n);
    std::vector<double> ns, moved;
    for (int r = 0; r < repetitions; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        for (std::size_t s = 0; s < steps; ++s) {
            vv.kick_drift(p, ft, 1e-6, moved);
            // A constant force and torque, as a force term would leave them.
            for (std::size_t i = 0; i < n; ++i) {
                ft.force[i] = Vec3(1e-6, 2e-6, -3e-6);
                ft.torque[i] = Vec3(1e-9, 0.0, 2e-9);
            }
            vv.kick(p, ft, 1e-6);
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ns.push_back(1e9 * seconds / static_cast<double>(n * steps));
    }
    std::sort(ns.begin(), ns.end());
    return ns[ns.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
    const int repetitions = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    set_thread_count(1);
    std::printf("| spheres | working set [KiB] | ns per sphere-step |\n");
    std::printf("|---|---|---|\n");
    for (const std::size_t n : {500, 2'000, 8'000, 50'000, 200'000}) {
        // Per sphere: the state (137 bytes), force and torque (48), half-step velocities (48).
        const double kib = static_cast<double>(n) * (137 + 48 + 48) / 1024.0;
        std::printf("| %zu | %.0f | %.2f |\n", n, kib, ns_per_sphere_step(n, repetitions));
    }
    return 0;
}
