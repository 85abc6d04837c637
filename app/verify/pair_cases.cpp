// Two bonded spheres: the axial damped oscillator and the shear mode with free rotation
// (DESIGN.md §7).

#include <cmath>
#include <memory>

#include "app/verify/case_support.hpp"
#include "app/verify/cases.hpp"
#include "app/verify/linearised.hpp"
#include "app/verify/small_systems.hpp"

namespace fiberdem::app {

namespace {

// Equal spheres of the axial case.
constexpr double r_eq = 0.5e-3;    // [m]
constexpr double rho_eq = 1000.0;  // [kg/m^3]
constexpr double s_0_eq = 1.0e-3;  // touching [m]

// Unequal spheres of the shear case, touching: levers l_i = 0.5 mm, l_j = 0.7 mm.
constexpr double r_i = 0.5e-3, r_j = 0.7e-3;      // [m]
constexpr double rho_i = 1000.0, rho_j = 1500.0;  // [kg/m^3]
constexpr FiberMaterial shear_a{1.0e7, 0.3, 0.0, 0.0};
constexpr FiberMaterial shear_b{3.0e7, 0.4, 0.0, 0.0};

BondedSystem shear_pair() {
    const double s_0 = r_i + r_j;
    return bonded_fiber({{Vec3::Zero(), r_i, rho_i, 0}, {Vec3(s_0, 0.0, 0.0), r_j, rho_j, 1}},
                        {shear_a, shear_b}, 1.5 * s_0, false);
}

double shear_omega(const BondedSystem& s) {
    const BondStiffness c = s.bonds.stiffness(0);
    const BondRest rest = s.bonds.rest(0);
    const Particles& p = s.p;
    return std::sqrt(c.k_t * (1.0 / p.mass[0] + 1.0 / p.mass[1] + sqr(rest.l_i) / p.inertia[0] +
                              sqr(rest.l_j) / p.inertia[1]));
}

// The shear displacement s_t = P(n)(A_j - A_i) of bond 0, as the model computes it.
Vec3 shear_displacement(const BondedSystem& s) {
    const BondRest rest = s.bonds.rest(0);
    const Particles& p = s.p;
    const Vec3 d = p.position[1] - p.position[0];
    const Vec3 n = d.normalized();
    const Vec3 w =
        rest.l_j * (p.orientation[1] * rest.a_j) - rest.l_i * (p.orientation[0] * rest.a_i);
    return w - n.dot(w) * n;
}

/// u(t) of the damped oscillator u'' + 2 D omega_0 u' + omega_0^2 u = 0 from u(0) = u_0 at rest.
auto damped_oscillator(double u_0, double omega_0, double D) {
    return [=](double t) {
        const double decay = std::exp(-D * omega_0 * t);
        if (D < 1.0) {
            const double omega_d = omega_0 * std::sqrt(1.0 - D * D);
            return u_0 * decay *
                   (std::cos(omega_d * t) + D * omega_0 / omega_d * std::sin(omega_d * t));
        }
        if (D == 1.0) return u_0 * decay * (1.0 + omega_0 * t);
        const double omega_h = omega_0 * std::sqrt(D * D - 1.0);
        return u_0 * decay *
               (std::cosh(omega_h * t) + D * omega_0 / omega_h * std::sinh(omega_h * t));
    };
}

/// The run of an axial pair case: make() stretched along x by u_0 from its rest length s_0 and
/// released; the error against the damped oscillator of omega_0 and D, sampled over 3 periods.
template <class Make>
void run_axial_pair(VerifyCase& c, Make make, double u_0, double s_0, double omega_0, double D) {
    const auto exact = damped_oscillator(u_0, omega_0, D);
    const auto [dt_sample, samples] = sampling_over(c, 3.0 * 2.0 * pi / omega_0);
    c.run = [=](double dt) {
        BondedSystem s = make();
        s.p.position[1].x() += u_0;
        Simulation sim(s.p, bond_terms(s), dt, 0.0);
        return sampled_run(sim, dt, dt_sample, samples, [&](double t) {
            const double u = (s.p.position[1] - s.p.position[0]).norm() - s_0;
            return std::abs(u - exact(t)) / u_0;
        });
    };
}

}  // namespace

VerifyCase axial_pair_case(double D, bool quick) {
    const FiberMaterial m{1.0e7, 0.3, D, D};
    auto make = [m] { return straight_chain(2, r_eq, rho_eq, s_0_eq, m, true); };
    BondedSystem probe = make();
    const double omega_0 = std::sqrt(probe.bonds.stiffness(0).k_n / probe.bonds.coeff(0).m_star);
    const double u_0 = 0.01 * s_0_eq;

    VerifyCase c;
    c.name = "axial_pair_D" + fmt_g(D);
    c.system = "two bonded equal spheres, stretched by 1% and released, D_n = D_t = " + fmt_g(D);
    c.reference = "damped oscillator m* u'' = -k_n u - d_n u', omega_0 = sqrt(k_n/m*), ratio D";
    c.measure = "max |u - u_exact| / u_0 over 3 periods";
    c.dt_critical = critical_step(probe.p, bond_terms(probe));
    second_order_ladder(c, halving_ladder(0.5, quick ? 4 : 7), omega_0, 1.0);
    c.tolerance_note =
        "(omega_0 dt)^2: Verlet's phase error (omega dt)^2/24 per radian over 3 periods is "
        "0.79 (omega_0 dt)^2";

    run_axial_pair(c, make, u_0, s_0_eq, omega_0, D);
    return c;
}

ShearFrequencyCheck shear_pair_frequencies() {
    BondedSystem s = shear_pair();
    auto terms = bond_terms(s);
    const Linearised lin = linearise(s.p, terms, linearise_step * s.bonds.s_0[0], linearise_step);
    const UndampedModes modes(lin);
    ShearFrequencyCheck check;
    check.omega_formula = shear_omega(s);
    double best = std::numeric_limits<double>::infinity();
    for (long k = 0; k < modes.omega().size(); ++k) {
        const double d = std::abs(modes.omega()[k] - check.omega_formula);
        if (d < best) {
            best = d;
            check.omega_modal = modes.omega()[k];
        }
    }
    return check;
}

VerifyCase shear_pair_case(bool quick) {
    BondedSystem probe = shear_pair();
    const double omega = shear_omega(probe);
    const double T = 2.0 * pi / omega;
    const double s_0 = probe.bonds.s_0[0];
    // Small enough that the geometric nonlinearity, O((y_0/s_0)^2), stays below 1e-9.
    const double y_0 = 1e-5 * s_0;

    VerifyCase c;
    c.name = "shear_pair";
    c.system =
        "two bonded unequal spheres (r 0.5/0.7 mm, two materials), bending off, one moved "
        "across the bond and released";
    c.reference =
        "shear mode omega^2 = k_t (1/m_i + 1/m_j + l_i^2/I_i + l_j^2/I_j), s_t(t) = "
        "y_0 cos(omega t)";
    c.measure = "max |s_t - y_0 cos(omega t)| / y_0 over 3 periods";
    c.dt_critical = critical_step(probe.p, bond_terms(probe));
    second_order_ladder(c, halving_ladder(0.5, quick ? 4 : 7), omega, 1.0);
    c.tolerance_note = "(omega dt)^2, as the axial pair";
    const ShearFrequencyCheck check = shear_pair_frequencies();
    c.note = "linearised modal analysis of the pair: omega = " + fmt_g(check.omega_modal, 10) +
             " rad/s, formula " + fmt_g(check.omega_formula, 10) + " rad/s (relative difference " +
             fmt_g(std::abs(check.omega_modal / check.omega_formula - 1.0), 2) + ")";

    const auto [dt_sample, samples] = sampling_over(c, 3.0 * T);
    c.run = [=](double dt) {
        BondedSystem s = shear_pair();
        s.p.position[1].y() += y_0;
        Simulation sim(s.p, bond_terms(s), dt, 0.0);
        return sampled_run(sim, dt, dt_sample, samples, [&](double t) {
            return std::abs(shear_displacement(s).y() - y_0 * std::cos(omega * t)) / y_0;
        });
    };
    return c;
}

VerifyCase unequal_pair_axial_case(bool quick) {
    // The spheres and materials of the shear case, D = 0.1 in both, bending on.
    constexpr double D = 0.1;
    const FiberMaterial a{shear_a.Y, shear_a.nu, D, D}, b{shear_b.Y, shear_b.nu, D, D};
    const double s_0 = r_i + r_j;
    auto make = [=] {
        return bonded_fiber({{Vec3::Zero(), r_i, rho_i, 0}, {Vec3(s_0, 0.0, 0.0), r_j, rho_j, 1}},
                            {a, b}, 1.5 * s_0, true);
    };
    // DESIGN.md §3.1 by hand, not from the model's coefficients: k_n = Y* pi r*^2 / s_0, m*.
    const double Y_star = 1.0 / ((1.0 - sqr(a.nu)) / a.Y + (1.0 - sqr(b.nu)) / b.Y);
    const double r_star = r_i * r_j / (r_i + r_j);
    const double k_n = Y_star * pi * sqr(r_star) / s_0;
    const double m_i = rho_i * 4.0 / 3.0 * pi * r_i * r_i * r_i;
    const double m_j = rho_j * 4.0 / 3.0 * pi * r_j * r_j * r_j;
    const double omega_0 = std::sqrt(k_n * (m_i + m_j) / (m_i * m_j));
    const double u_0 = 0.01 * s_0;
    BondedSystem probe = make();

    VerifyCase c;
    c.name = "unequal_pair_axial";
    c.system =
        "two bonded unequal spheres (r 0.5/0.7 mm, two materials, D_n = 0.1), stretched by 1% "
        "and released";
    c.reference =
        "damped oscillator with the seed's pair formulas: omega_0^2 = Y* pi r*^2 / (s_0 m*), "
        "r* = r_i r_j / (r_i + r_j), ratio D";
    c.measure = "max |u - u_exact| / u_0 over 3 periods";
    c.dt_critical = critical_step(probe.p, bond_terms(probe));
    second_order_ladder(c, halving_ladder(0.5, quick ? 4 : 7), omega_0, 1.0);
    c.tolerance_note = "(omega_0 dt)^2, as the equal pair";
    run_axial_pair(c, make, u_0, s_0, omega_0, D);
    return c;
}

}  // namespace fiberdem::app
