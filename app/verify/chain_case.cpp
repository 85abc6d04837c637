// Free-free axial chain against its exact eigenfrequencies (DESIGN.md §7).

#include <cmath>

#include "app/verify/case_support.hpp"
#include "app/verify/cases.hpp"
#include "app/verify/small_systems.hpp"

namespace fiberdem::app {

VerifyCase axial_chain_case(bool quick) {
    constexpr std::size_t N = 8;
    constexpr double r = 0.5e-3, rho = 1000.0, s_0 = 1.0e-3;  // touching [m, kg/m^3, m]
    const FiberMaterial material{1.0e7, 0.3, 0.0, 0.0};
    auto make = [=] { return straight_chain(N, r, rho, s_0, material, true); };
    BondedSystem probe = make();
    const double k_n = probe.bonds.stiffness(0).k_n;
    const double m = probe.p.mass[0];
    // Mode k of the free-free chain: u_n = cos(k pi (n + 1/2) / N), n = 0 .. N-1.
    auto omega = [&](std::size_t k) {
        return 2.0 * std::sqrt(k_n / m) * std::sin(static_cast<double>(k) * pi / (2.0 * N));
    };
    auto shape = [](std::size_t k, std::size_t n) {
        return std::cos(static_cast<double>(k) * pi * (static_cast<double>(n) + 0.5) / N);
    };
    const double omega_1 = omega(1), omega_last = omega(N - 1);
    const double a = 1e-3 * s_0;  // axial motion of a straight chain is exactly linear

    VerifyCase c;
    c.name = "axial_chain_N8";
    c.system = "free-free straight chain of 8 equal spheres, modes 1 and 7 excited axially";
    c.reference =
        "omega_k = 2 sqrt(k_n/m) sin(k pi/(2N)), u_n = sum_k a cos(k pi (n+1/2)/N) "
        "cos(omega_k t)";
    c.measure = "max over spheres and samples |u_n - u_exact| / (2a), over one period of mode 1";
    c.dt_critical = critical_step(probe.p, bond_terms(probe));
    second_order_ladder(c, halving_ladder(0.5, quick ? 4 : 7), omega_last, 1.0);
    c.tolerance_note =
        "(omega_7 dt)^2: mode 7's phase error over 5.1 of its periods is "
        "0.67 (omega_7 dt)^2 of the normalised amplitude";
    c.note =
        "omega_1 = " + fmt_g(omega_1, 6) + " rad/s, omega_7 = " + fmt_g(omega_last, 6) + " rad/s";

    const auto [dt_sample, samples] = sampling_over(c, 2.0 * pi / omega_1);
    c.run = [=](double dt) {
        BondedSystem s = make();
        for (std::size_t n = 0; n < N; ++n)
            s.p.position[n].x() += a * (shape(1, n) + shape(N - 1, n));
        Simulation sim(s.p, bond_terms(s), dt, 0.0);
        return sampled_run(sim, dt, dt_sample, samples, [&](double t) {
            double e = 0.0;
            for (std::size_t n = 0; n < N; ++n) {
                const double u = s.p.position[n].x() - s_0 * static_cast<double>(n);
                const double u_exact = a * (shape(1, n) * std::cos(omega_1 * t) +
                                            shape(N - 1, n) * std::cos(omega_last * t));
                e = std::max(e, std::abs(u - u_exact) / (2.0 * a));
            }
            return e;
        });
    };
    return c;
}

}  // namespace fiberdem::app
