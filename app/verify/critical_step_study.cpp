#include "app/verify/critical_step_study.hpp"

#include <cmath>
#include <random>

#include "lib/bond/bond_term.hpp"
#include "lib/simulation.hpp"

namespace fiberdem::app {

bool stays_bounded(const std::function<BondedSystem()>& make, double dt, long steps) {
    BondedSystem s = make();
    const double s_0 = s.bonds.s_0[0];
    const double omega = 2.0 / critical_step(s.p, bond_terms(s));
    std::mt19937_64 gen(31);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto random = [&](double scale) {
        return Vec3(scale * u(gen), scale * u(gen), scale * u(gen));
    };
    constexpr double eps = 1e-8;
    for (std::size_t i = 0; i < s.p.size(); ++i) {
        s.p.position[i] += random(eps * s_0);
        s.p.orientation[i] =
            (quat_from_rotation_vector(random(eps)) * s.p.orientation[i]).normalized();
        s.p.velocity[i] = random(eps * s_0 * omega);
        s.p.angular_velocity[i] = random(eps * omega);
    }
    Simulation sim(s.p, bond_terms(s), dt, 0.0);
    const double E_0 = sim.energy().kinetic + sim.energy().elastic;
    for (long n = 0; n < steps; ++n) {
        sim.step();
        const double E = sim.energy().kinetic + sim.energy().elastic;
        if (!std::isfinite(E) || E > 1e6 * E_0) return false;
    }
    return true;
}

double largest_stable_dt(const std::function<BondedSystem()>& make, double dt_guess, long steps,
                         double rel_tol) {
    double lo = 0.5 * dt_guess, hi = 4.0 * dt_guess;
    while (!stays_bounded(make, lo, steps)) {
        hi = lo;
        lo *= 0.5;
    }
    while (stays_bounded(make, hi, steps)) {
        lo = hi;
        hi *= 2.0;
    }
    while (hi / lo > 1.0 + rel_tol) {
        const double mid = std::sqrt(lo * hi);
        (stays_bounded(make, mid, steps) ? lo : hi) = mid;
    }
    return lo;
}

std::vector<CriticalStepRow> critical_step_study(const std::vector<double>& damping_ratios,
                                                 long steps) {
    // Touching spheres r = 0.5 mm, rho = 1000 kg/m^3, Y = 1e7 Pa, nu = 0.3, bending on.
    constexpr double r = 0.5e-3, rho = 1000.0, s_0 = 1.0e-3;
    struct StudiedSystem {
        std::string name;
        std::function<BondedSystem(double D)> make;
    };
    const std::vector<StudiedSystem> systems = {
        {"pair",
         [=](double D) {
             return straight_chain(2, r, rho, s_0, FiberMaterial{1.0e7, 0.3, D, D}, true);
         }},
        {"chain N=8",
         [=](double D) {
             return straight_chain(8, r, rho, s_0, FiberMaterial{1.0e7, 0.3, D, D}, true);
         }},
        {"chain N=8, mass ratio 100",
         [=](double D) {
             // Alternating spheres: radius ratio 100^(1/4) and density ratio 100^(1/4).
             const double f = std::pow(100.0, 0.25);
             const double s = r * (1.0 + f);
             std::vector<SphereSpec> spheres;
             for (int k = 0; k < 8; ++k) {
                 const bool heavy = k % 2 == 0;
                 spheres.push_back(
                     {Vec3(s * k, 0.0, 0.0), heavy ? f * r : r, heavy ? f * rho : rho, 0});
             }
             return bonded_fiber(spheres, {FiberMaterial{1.0e7, 0.3, D, D}}, 1.5 * s, true);
         }},
    };
    std::vector<CriticalStepRow> rows;
    for (const StudiedSystem& sys : systems) {
        for (const double D : damping_ratios) {
            auto make = [&sys, D] { return sys.make(D); };
            BondedSystem probe = make();
            const auto limits = bond_time_step_limits(probe.p, probe.bonds, probe.bending);
            CriticalStepRow row;
            row.system = sys.name;
            row.D = D;
            row.dt_estimate = limits.at(0).dt;
            row.mode = limits.at(0).mode;
            row.dt_stable = largest_stable_dt(make, row.dt_estimate, steps, 1e-3);
            rows.push_back(row);
        }
    }
    return rows;
}

}  // namespace fiberdem::app
