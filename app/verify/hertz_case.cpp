// Normal impact of a sphere on a plane wall (DESIGN.md §7), through the public PlaneWallTerm, so
// that improvements of the contact model show here without a change. References: Hertz theory
// for e = 1 (restitution 1, contact time t_c = 2 (2/5) B(2/5, 1/2) delta_max / v), the requested
// coefficient of restitution for e < 1.

#include <cmath>
#include <limits>
#include <memory>

#include "app/verify/case_support.hpp"
#include "app/verify/cases.hpp"
#include "app/verify/small_systems.hpp"
#include "lib/wall/plane_wall.hpp"

namespace fiberdem::app {

namespace {

constexpr double sphere_r = 1.0e-3;    // [m]
constexpr double sphere_rho = 2500.0;  // [kg/m^3]
constexpr double impact_v = 0.1;       // [m/s]

struct Impact {
    Particles p;
    std::vector<std::unique_ptr<ForceTerm>> terms;
};

ContactMaterial contact_material(double e) { return ContactMaterial{1.0e8, 0.3, e, 0.5}; }

// The sphere starts gap_0 above the wall (z = 0, normal +z), moving down at impact_v.
Impact impact(double e, double gap_0) {
    Impact s;
    s.p.add(Vec3(0.0, 0.0, sphere_r + gap_0), sphere_r, sphere_rho, 0, 0);
    s.p.velocity[0] = Vec3(0.0, 0.0, -impact_v);
    const ContactMaterial m = contact_material(e);
    s.terms.push_back(std::make_unique<PlaneWallTerm>(
        std::vector<PlaneWall>{PlaneWall{Vec3::Zero(), Vec3::UnitZ(), m}},
        std::vector<ContactMaterial>{m}, impact_v));
    return s;
}

struct HertzTheory {
    double delta_max;  ///< [m]
    double t_c;        ///< contact time [s]
};

HertzTheory hertz_theory(double m) {
    const ContactMaterial c = contact_material(1.0);
    // Sphere and wall of the same material; the wall is rigid in geometry (R* = r, m* = m).
    const double Y_star = 1.0 / (2.0 * (1.0 - sqr(c.nu)) / c.E);
    const double delta_max =
        std::pow(15.0 * m * sqr(impact_v) / (16.0 * Y_star * std::sqrt(sphere_r)), 0.4);
    // Time to the largest overlap: (delta_max / v) int_0^1 dx / sqrt(1 - x^(5/2)).
    const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    return {delta_max, 2.0 * integral * delta_max / impact_v};
}

}  // namespace

VerifyCase hertz_wall_case(HertzMeasure measure, double e, bool quick) {
    Impact probe = impact(e, 0.0);
    const HertzTheory theory = hertz_theory(probe.p.mass[0]);
    const double gap_0 = 0.5 * theory.delta_max;
    const bool time = measure == HertzMeasure::contact_time;

    VerifyCase c;
    c.name = std::string("hertz_wall_e") + fmt_g(e) + (time ? "_contact_time" : "_restitution");
    c.system =
        "sphere r = 1 mm, E = 1e8 Pa, hitting a plane wall (PlaneWallTerm) at 0.1 m/s, "
        "coefficientRestitution " +
        fmt_g(e) + ", no gravity";
    c.reference = time ? "Hertz contact time t_c = 2.9432 delta_max / v"
                       : (e == 1.0 ? "elastic Hertz impact: rebound speed = impact speed"
                                   : "the requested coefficient of restitution");
    c.measure = time ? "|t_contact / t_c - 1|, entry and exit times from the free flights"
                     : "|v_out / v_in / e - 1|";
    c.dt_critical = critical_step(probe.p, probe.terms);
    c.fractions = halving_ladder(0.5, quick ? 3 : 5);
    c.convergence = Convergence::reported;
    if (time || e == 1.0) {
        c.tolerance = 1e-3;
        c.tolerance_note = "1e-3 of Hertz theory: dt resolves the contact by >= 80 steps";
    } else {
        c.tolerance = 0.01;
        c.tolerance_note = "1%: the contact model's target for the achieved restitution";
    }
    c.note =
        "t_c = " + fmt_g(theory.t_c, 6) + " s, delta_max = " + fmt_g(theory.delta_max, 4) + " m";

    c.run = [=](double dt) {
        Impact s = impact(e, gap_0);
        Simulation sim(s.p, std::move(s.terms), dt, 0.0);
        // Free flight before and after: entry at gap_0 / v exactly; exit extrapolated back from
        // the first free state, where the sphere moves uniformly.
        const double t_in = gap_0 / impact_v;
        const long max_steps = std::lround(10.0 * (t_in + theory.t_c) / dt);
        bool touched = false;
        Stopwatch clock;
        clock.start();
        long steps = 0;
        for (; steps < max_steps; ++steps) {
            sim.step();
            const double gap = s.p.position[0].z() - sphere_r;
            if (gap < 0.0) touched = true;
            if (touched && gap >= 0.0) break;
        }
        clock.stop();
        double error = std::numeric_limits<double>::infinity();
        const double v_out = s.p.velocity[0].z();
        if (touched && steps < max_steps && v_out > 0.0) {
            const double t_out = sim.time() - (s.p.position[0].z() - sphere_r) / v_out;
            error = time ? std::abs((t_out - t_in) / theory.t_c - 1.0)
                         : std::abs(v_out / impact_v / e - 1.0);
        }
        return RungOutcome{error, static_cast<long>(sim.steps()), clock.seconds()};
    };
    return c;
}

}  // namespace fiberdem::app
