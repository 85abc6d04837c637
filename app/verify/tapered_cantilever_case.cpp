// The tapered cantilever (issue 21): touching spheres whose radius falls linearly from the clamp
// to the tip, settled under a small gravity. The time error (the settled run against the exact
// static solution of the discrete chain, a linear solve of its own stiffness) and the model error
// (that solution against Euler–Bernoulli of a linearly tapered circular section) are reported
// apart: the first is the case's error, the second its note.

#include <Eigen/Dense>
#include <cmath>
#include <memory>

#include "app/verify/case_support.hpp"
#include "app/verify/cases.hpp"
#include "app/verify/linearised.hpp"
#include "app/verify/small_systems.hpp"
#include "geometry/discretise.hpp"
#include "lib/force/gravity.hpp"
#include "lib/force/viscous_damping.hpp"

namespace fiberdem::app {

namespace {

constexpr double taper_L = 0.1;       // curve length [m]
constexpr double taper_r0 = 4.0e-3;   // radius at the clamp [m]
constexpr double taper_r1 = 2.0e-3;   // radius at the curve's end [m]
constexpr double taper_rho = 2500.0;  // [kg/m^3]
constexpr FiberMaterial taper_material{1.0e9, 0.25, 0.0, 0.0};
constexpr double taper_deflection_over_L = 1e-5;  // keeps O((w/L)^2) near 1e-10

double taper_radius(double x) { return taper_r0 + (taper_r1 - taper_r0) * x / taper_L; }

/// Touching spheres along x (geometry::discretise_touching), sphere 0 clamped.
BondedSystem tapered_cantilever() {
    geometry::Centreline curve;
    curve.points = {Vec3::Zero(), Vec3(taper_L, 0.0, 0.0)};
    curve.radii = {taper_r0, taper_r1};
    curve.label = "tapered cantilever";
    const geometry::SphereChain chain = geometry::discretise_touching(curve, 0.0);
    std::vector<SphereSpec> spheres;
    for (std::size_t k = 0; k < chain.centres.size(); ++k) {
        SphereSpec sp{chain.centres[k], chain.radii[k], taper_rho, 0};
        sp.fixed = k == 0;
        spheres.push_back(sp);
    }
    // maxDistanceBond 1.1 x each bond's rest length (maxDistanceBondFactor).
    return bonded_fiber(spheres, {taper_material}, 0.0, true, 1.1);
}

/// Tip deflection [m] of the tapered Euler–Bernoulli beam, EI(x) = Y* pi (r(x)/2)^4 / 4, under
/// the spheres' own weights m_k g (g [m/s^2] along z), clamped at sphere 0's centre: the
/// unit-load integral of M(x) (x_tip - x) / EI(x), by 8-point Gauss–Legendre between centres.
double euler_bernoulli_tip(const Particles& p, double g) {
    static constexpr double node[8] = {
        -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
        0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
    static constexpr double weight[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                         0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                         0.2223810344533745, 0.1012285362903763};
    const FiberMaterial& m = taper_material;
    const double Y_star = m.Y / (2.0 * (1.0 - sqr(m.nu)));
    const std::size_t n = p.size();
    const double x_tip = p.position[n - 1].x();
    double w = 0.0;
    for (std::size_t k = 1; k < n; ++k) {
        const double a = p.position[k - 1].x(), b = p.position[k].x();
        for (int q = 0; q < 8; ++q) {
            const double x = 0.5 * (a + b) + 0.5 * (b - a) * node[q];
            double M = 0.0;
            for (std::size_t j = 1; j < n; ++j)
                if (p.position[j].x() > x) M += p.mass[j] * g * (p.position[j].x() - x);
            const double EI = Y_star * pi * sqr(sqr(0.5 * taper_radius(x))) / 4.0;
            w += 0.5 * (b - a) * weight[q] * M * (x_tip - x) / EI;
        }
    }
    return w;
}

}  // namespace

VerifyCase tapered_cantilever_case(bool quick) {
    BondedSystem probe = tapered_cantilever();
    const std::size_t tip = probe.p.size() - 1;
    auto probe_terms = bond_terms(probe);
    const double s_min = probe.bonds.s_0[probe.bonds.size() - 1];
    const Linearised lin = linearise(probe.p, probe_terms, linearise_step * s_min, linearise_step);
    // The static state under g = 1 m/s^2 (linear), scaled to a tip deflection of 1e-5 L.
    Eigen::VectorXd f = Eigen::VectorXd::Zero(lin.mass.size());
    for (std::size_t a = 0; a < lin.free.size(); ++a)
        f[6 * static_cast<long>(a) + 2] = -probe.p.mass[lin.free[a]];
    const long tip_z = 6 * static_cast<long>(lin.free.size() - 1) + 2;
    const double w_unit = static_solution(lin, f)[tip_z];
    const double g = taper_deflection_over_L * taper_L / std::abs(w_unit);
    const double w_exact = g * w_unit;
    const double w_eb = -euler_bernoulli_tip(probe.p, g);
    const double omega_1 = UndampedModes(lin).omega()[0];
    // As the uniform cantilever: drag 2 omega_1, settled after 25 / omega_1 to 4e-10.
    const double c_drag = 2.0 * omega_1;
    const double duration = 25.0 / omega_1;

    auto make_terms = [=](BondedSystem& s) {
        auto terms = bond_terms(s);
        terms.push_back(std::make_unique<GravityTerm>(Vec3(0.0, 0.0, -g)));
        terms.push_back(std::make_unique<ViscousDampingTerm>(c_drag));
        return terms;
    };

    VerifyCase c;
    c.name = "tapered_cantilever_static";
    c.system = "cantilever of " + std::to_string(tip) +
               " free touching spheres, radius 4 -> 2 mm along 0.1 m (Y = 1e9 Pa), under its "
               "weight for w = 1e-5 L, settled by drag c = 2 omega_1";
    c.reference = "exact static solution of the discrete chain (linear solve of its stiffness)";
    c.measure = "|w_tip(t_end) - w_exact| / |w_exact|, t_end = 25/omega_1";
    c.dt_critical = critical_step(probe.p, make_terms(probe));
    c.fractions = halving_ladder(0.5, quick ? 2 : 3);
    c.tolerance = 1e-7;
    c.tolerance_note =
        "settling residual 4e-10 plus geometric nonlinearity O((w/L)^2) = 1e-10; the static "
        "state does not depend on dt";
    c.convergence = Convergence::none;
    c.note = "model error: w_exact = " + fmt_g(w_exact, 8) +
             " m against Euler-Bernoulli of the tapered section, EI(x) = Y* pi (r(x)/2)^4/4 "
             "(quadrature), " +
             fmt_g(w_eb, 8) + " m: " + fmt_g(w_exact / w_eb - 1.0, 3) +
             " (the chain's shear, its discrete loads)";

    c.run = [=](double dt) {
        BondedSystem s = tapered_cantilever();
        Simulation sim(s.p, make_terms(s), dt, 0.0);
        const long steps = std::lround(duration / dt);
        Stopwatch clock;
        clock.start();
        for (long k = 0; k < steps; ++k) sim.step();
        clock.stop();
        double error = std::abs(s.p.position[tip].z() - w_exact) / std::abs(w_exact);
        if (!std::isfinite(error) || sim.divergence())
            error = std::numeric_limits<double>::infinity();
        return RungOutcome{error, steps, clock.seconds()};
    };
    return c;
}

}  // namespace fiberdem::app
