// The advanced models' cases (docs/bond_model.md, docs/contact_model.md): a plastic bond bent past
// M_p and released, a bond pulled to its tensile strength, and a cohesive pair at rest. The two
// bond cases drive the spheres kinematically (a clamp that moves at a constant rate, step dt)
// through the bond term itself; the cohesion case runs a Simulation of the contact term.

#include <cmath>
#include <limits>
#include <memory>

#include "app/verify/case_support.hpp"
#include "app/verify/cases.hpp"
#include "app/verify/small_systems.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/contact/sphere_contact_term.hpp"

namespace fiberdem::app {

namespace {

constexpr double pair_r = 0.5e-3;  // [m]
constexpr double pair_s_0 = 1.0e-3;
constexpr double pair_rho = 1000.0;
const FiberMaterial wire{1.0e7, 0.3, 0.0, 0.0};

/// Two touching spheres along x, bonded straight (keep_original_shape off), of material m.
BondedSystem pair_of(const FiberMaterial& m) {
    BondedSystem s;
    s.materials = {m};
    s.p.add(Vec3::Zero(), pair_r, pair_rho, 0, 0);
    s.p.add(Vec3(pair_s_0, 0.0, 0.0), pair_r, pair_rho, 0, 0);
    if (create_fiber_bonds(s.p, s.materials, {0, 2, false, 1.9e-3, false}, s.bonds))
        throw std::logic_error("the verification pair cannot be bonded");
    return s;
}

}  // namespace

VerifyCase plastic_case(bool quick) {
    FiberMaterial m = wire;
    m.sigma_y = 3.0e4;
    BondedSystem probe = pair_of(m);
    const BondCoefficients& c = probe.bonds.coeff(0);
    const double k_b = probe.bonds.stiffness(0).k_b;
    const double phi_e = 2.0 * std::asin(c.M_p / (2.0 * k_b));  // 2 k_b sin(phi/2) = M_p
    const double total = 3.0 * phi_e;
    const double residual = total - phi_e;
    const double rate = 10.0;  // [rad/s]

    VerifyCase v;
    v.name = "plastic_residual_rotation";
    v.system =
        "two bonded spheres r = 0.5 mm, Y = 1e7 Pa, fiberYieldStress 3e4 Pa; sphere j "
        "turned about the contact point at 10 rad/s to 3x the elastic limit, then released";
    v.reference = "residual rotation total - 2 asin(M_p / (2 k_b)) = total - M_p / k_b + O(phi^3)";
    v.measure =
        "|phi_residual / reference - 1|, phi_residual the angle of the bond's rest rotation";
    v.dt_critical = critical_step(probe.p, bond_terms(probe));
    v.fractions = halving_ladder(0.5, quick ? 2 : 4);
    v.convergence = Convergence::none;
    v.tolerance = 1e-9;
    v.tolerance_note = "round-off: a load in one plane is exact at any step";
    v.note = "M_p = " + fmt_g(c.M_p, 6) + " N m, k_b = " + fmt_g(k_b, 6) + " N m/rad, total " +
             fmt_g(total, 6) + " rad, total - M_p/k_b = " + fmt_g(total - c.M_p / k_b, 6) +
             " rad, exact residual " + fmt_g(residual, 6) + " rad";
    v.run = [=](double dt) {
        BondedSystem s = pair_of(m);
        s.bonds.make_plastic();
        const Vec3 contact(0.5 * pair_s_0, 0.0, 0.0), x_j(pair_s_0, 0.0, 0.0);
        const long steps = std::lround(total / (rate * dt));
        Stopwatch clock;
        clock.start();
        for (long k = 1; k <= steps; ++k) {
            const Quat q(Eigen::AngleAxisd(total * double(k) / double(steps), Vec3::UnitZ()));
            s.p.position[1] = contact + q * (x_j - contact);
            s.p.orientation[1] = q;
            ForceTorque ft;
            ft.reset(2);
            accumulate_bond_forces<true, false, false, true>(s.p, s.bonds, ft);
        }
        clock.stop();
        const Quat& q = s.bonds.q_rel[0];
        const double phi = 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
        return RungOutcome{std::abs(phi / residual - 1.0), steps, clock.seconds()};
    };
    return v;
}

VerifyCase strength_case(bool quick) {
    FiberMaterial m = wire;
    m.sigma_t = 2.0e4;
    BondedSystem probe = pair_of(m);
    const BondCoefficients& c = probe.bonds.coeff(0);
    const double elongation = c.tensile_strength * pair_s_0 / c.Y_star;  // sigma_t s_0 / Y*
    const double speed = 1.0e-3;                                         // [m/s]

    VerifyCase v;
    v.name = "strength_tensile_break";
    v.system =
        "two bonded spheres r = 0.5 mm, Y = 1e7 Pa, fiberTensileStrength 2e4 Pa; one "
        "clamped, the other pulled along the bond at 1 mm/s";
    v.reference = "break at the elongation sigma_t s_0 / Y* (T/A = Y* strain reaches sigma_t)";
    v.measure = "|elongation at the break / (sigma_t s_0 / Y*) - 1|";
    v.dt_critical = critical_step(probe.p, bond_terms(probe));
    v.fractions = halving_ladder(0.5, quick ? 2 : 4);
    v.convergence = Convergence::reported;
    // The break is found on the first step past the strength: up to one step's pull late.
    v.tolerance = speed * v.fractions.back() * v.dt_critical / elongation;
    v.tolerance_note = "one step of the pull, v dt / (sigma_t s_0 / Y*), at the finest rung";
    v.note = "sigma_t s_0 / Y* = " + fmt_g(elongation, 6) + " m";
    v.run = [=](double dt) {
        BondedSystem s = pair_of(m);
        Stopwatch clock;
        clock.start();
        long k = 0;
        double at_break = std::numeric_limits<double>::infinity();
        for (; k < std::lround(2.0 * elongation / (speed * dt)); ++k) {
            const double u = speed * dt * double(k);
            s.p.position[1].x() = pair_s_0 + u;
            ForceTorque ft;
            ft.reset(2);
            accumulate_bond_forces<true, false, true, false>(s.p, s.bonds, ft);
            if (s.bonds.broken > 0) {
                at_break = u;
                break;
            }
        }
        clock.stop();
        return RungOutcome{std::abs(at_break / elongation - 1.0), k, clock.seconds()};
    };
    return v;
}

VerifyCase cohesion_case(bool quick) {
    const double r = 0.5e-3, k_c = 1.0e5;
    const ContactMaterial m{1.0e7, 0.3, 0.1, 0.5, k_c};
    const double Y_star = 1.0 / (2.0 * (1.0 - m.nu * m.nu) / m.E), R_star = 0.5 * r;
    // The root of Hertz 4/3 Y* sqrt(R* delta) delta = k_c pi (r delta - delta^2/4).
    const auto excess = [&](double delta) {
        return 4.0 / 3.0 * Y_star * std::sqrt(R_star * delta) * delta -
               k_c * pi * (r * delta - 0.25 * delta * delta);
    };
    double lo = 1e-12, hi = 1e-4;
    for (int k = 0; k < 200; ++k) (excess(0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
    const double delta_eq = 0.5 * (lo + hi);
    const auto system = [=]() {
        BondedSystem s;
        s.p.add(Vec3::Zero(), r, 1000.0, 0, 0);
        s.p.add(Vec3(2.0 * r - 2.0 * delta_eq, 0.0, 0.0), r, 1000.0, 1, 0);
        return s;
    };
    const auto contact_terms = [=]() {
        std::vector<std::unique_ptr<ForceTerm>> t;
        t.push_back(std::make_unique<SphereContactTerm>(std::vector<ContactMaterial>{m}, nullptr,
                                                        0.1e-3, 1.0));
        return t;
    };

    VerifyCase v;
    v.name = "cohesion_equilibrium_overlap";
    v.system =
        "two free spheres r = 0.5 mm, E = 1e7 Pa, restitution 0.1, cohesionEnergyDensity "
        "1e5 J/m^3, released at rest at twice the equilibrium overlap, no gravity";
    v.reference = "the root of 4/3 Y* sqrt(R* delta) delta = k_c A_c(delta)";
    v.measure = "|delta after settling / root - 1|";
    {
        BondedSystem probe = system();
        v.dt_critical = critical_step(probe.p, contact_terms());
    }
    v.fractions = halving_ladder(0.5, quick ? 2 : 3);
    v.convergence = Convergence::none;
    v.tolerance = 1e-6;
    v.tolerance_note = "the settling's remainder after 0.02 s (damping ratio about 0.6)";
    v.note = "root " + fmt_g(delta_eq, 6) + " m";
    v.run = [=](double dt) {
        BondedSystem s = system();
        Simulation sim(s.p, contact_terms(), dt, 0.0);
        const long steps = std::lround(0.02 / dt);
        Stopwatch clock;
        clock.start();
        for (long k = 0; k < steps; ++k) sim.step();
        clock.stop();
        const double delta = 2.0 * r - (s.p.position[1] - s.p.position[0]).norm();
        const double error = sim.divergence() ? std::numeric_limits<double>::infinity()
                                              : std::abs(delta / delta_eq - 1.0);
        return RungOutcome{error, steps, clock.seconds()};
    };
    return v;
}

}  // namespace fiberdem::app
