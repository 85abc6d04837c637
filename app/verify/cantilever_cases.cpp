// The cantilever (DESIGN.md §7): static tip deflection under a tip load and under gravity, and the
// first bending frequency. The time error (a run against the exact discrete chain) and the model
// error (the discrete chain against Euler–Bernoulli / Timoshenko with EI = Y* I, as the number of
// spheres per length grows) are reported apart.
//
// The chain: sphere 0 clamped at x = 0, N free equal spheres at x_k = k s_0, L = N s_0, bending in
// the x-z plane. Linearised, bond k (spheres k-1, k, lever l = s_0/2) stores
//   U_k = 1/2 k_t (w_k - w_{k-1} - l (theta_{k-1} + theta_k))^2 + 1/2 k_b (theta_k - theta_{k-1})^2
// (shear of the material contact points, bending). With loads F_k, equilibrium from the free end
// gives the shear force V_k = k_t (...) = sum_{j>=k} F_j and the bending moment at the bond's
// contact point M_k = k_b (theta_k - theta_{k-1}) = M_{k+1} + l (V_k + V_{k+1}) (M_{N+1} = 0), and
// then theta_k, w_k by summation: the exact discrete static solution in closed form.

#include <cmath>
#include <memory>

#include "app/verify/case_support.hpp"
#include "app/verify/cases.hpp"
#include "app/verify/linearised.hpp"
#include "app/verify/small_systems.hpp"
#include "lib/force/gravity.hpp"
#include "lib/force/viscous_damping.hpp"

namespace fiberdem::app {

namespace {

constexpr double beam_L = 0.1;       // [m]
constexpr double beam_r = 2.5e-3;    // sphere radius [m]
constexpr double beam_rho = 2500.0;  // [kg/m^3]
constexpr FiberMaterial beam_material{1.0e9, 0.25, 0.0, 0.0};
constexpr int time_case_spheres = 10;  // free spheres of the time-error runs
// Deflections of 1e-5 L keep the geometric nonlinearity, O((w/L)^2), near 1e-10.
constexpr double deflection_over_L = 1e-5;
// First clamped-free root of cos(b) cosh(b) = -1.
constexpr double beta_1 = 1.8751040687119611;

BondedSystem cantilever(int N) {
    const double s_0 = beam_L / N;
    std::vector<SphereSpec> spheres;
    for (int k = 0; k <= N; ++k) {
        SphereSpec sp{Vec3(s_0 * k, 0.0, 0.0), beam_r, beam_rho, 0};
        sp.fixed = k == 0;
        spheres.push_back(sp);
    }
    return bonded_fiber(spheres, {beam_material}, 1.5 * s_0, true);
}

struct Beam {
    double s_0, m, EI, GA, rho_l, k_t, k_b;
};

Beam beam_of(const BondedSystem& s) {
    const BondStiffness c = s.bonds.stiffness(0);
    const double s_0 = s.bonds.s_0[0];
    // k_b = Y* I / s_0 and k_t = G* A / s_0: the chain's EI = Y* I and shear rigidity G* A.
    return Beam{s_0, s.p.mass[1], c.k_b * s_0, c.k_t * s_0, s.p.mass[1] / s_0, c.k_t, c.k_b};
}

// Exact static tip deflection of the discrete chain under loads F[k] (z, on sphere k = 1..N).
double discrete_tip_deflection(const Beam& b, const std::vector<double>& F) {
    const int N = static_cast<int>(F.size()) - 1;
    const double l = 0.5 * b.s_0;
    std::vector<double> V(N + 2, 0.0), M(N + 2, 0.0);
    for (int k = N; k >= 1; --k) V[k] = V[k + 1] + F[k];
    for (int k = N; k >= 1; --k) M[k] = M[k + 1] + l * (V[k] + V[k + 1]);
    double theta = 0.0, w = 0.0;
    for (int k = 1; k <= N; ++k) {
        const double theta_next = theta + M[k] / b.k_b;
        w += l * (theta + theta_next) + V[k] / b.k_t;
        theta = theta_next;
    }
    return w;
}

// Loads of the two cases, z components on spheres 0..N (sphere 0 is clamped: its load is held).
std::vector<double> loads(CantileverLoad load, int N, double magnitude) {
    std::vector<double> F(N + 1, 0.0);
    if (load == CantileverLoad::tip)
        F[N] = -magnitude;
    else
        for (int k = 1; k <= N; ++k) F[k] = -magnitude;
    return F;
}

// Continuum references, deflection at the tip sphere's centre x = N s_0. The tip load acts there
// and the beam is L = N s_0. A sphere's weight is spread over its own length s_0, so gravity is
// q = m g / s_0 on a beam L = (N + 1/2) s_0 (its first s_0/2, held by the clamped sphere, changes
// the tip by O((s_0/L)^3)), and w(x) = q x^2 (6 L^2 - 4 L x + x^2) / (24 EI).
double euler_bernoulli_tip(CantileverLoad load, const Beam& b, int N, double magnitude) {
    const double x = N * b.s_0;
    if (load == CantileverLoad::tip) return -magnitude * std::pow(x, 3) / (3.0 * b.EI);
    const double q = magnitude / b.s_0;
    const double L = (N + 0.5) * b.s_0;
    return -q * sqr(x) * (6.0 * sqr(L) - 4.0 * L * x + sqr(x)) / (24.0 * b.EI);
}

double timoshenko_tip(CantileverLoad load, const Beam& b, int N, double magnitude) {
    // Shear rigidity kappa G A = G* A: the chain's own (k_t = G* A / s_0).
    const double x = N * b.s_0;
    if (load == CantileverLoad::tip)
        return euler_bernoulli_tip(load, b, N, magnitude) - magnitude * x / b.GA;
    const double q = magnitude / b.s_0;
    const double L = (N + 0.5) * b.s_0;
    return euler_bernoulli_tip(load, b, N, magnitude) - q * (L * x - 0.5 * sqr(x)) / b.GA;
}

// Load magnitude (force per sphere or tip force [N]) for a tip deflection of 1e-5 L.
double small_load(CantileverLoad load, const Beam& b, int N) {
    return deflection_over_L * beam_L / std::abs(euler_bernoulli_tip(load, b, N, 1.0));
}

double discrete_first_omega(BondedSystem& s) {
    auto terms = bond_terms(s);
    const UndampedModes modes(
        linearise(s.p, terms, linearise_step * s.bonds.s_0[0], linearise_step));
    return modes.omega()[0];
}

std::string load_name(CantileverLoad load) {
    return load == CantileverLoad::tip ? "tip load" : "gravity";
}

}  // namespace

CantileverStaticCheck cantilever_static_check(CantileverLoad load, int spheres) {
    BondedSystem s = cantilever(spheres);
    const Beam b = beam_of(s);
    const double magnitude = small_load(load, b, spheres);
    const std::vector<double> F = loads(load, spheres, magnitude);
    auto terms = bond_terms(s);
    const Linearised lin = linearise(s.p, terms, linearise_step * b.s_0, linearise_step);
    Eigen::VectorXd f = Eigen::VectorXd::Zero(lin.mass.size());
    for (std::size_t a = 0; a < lin.free.size(); ++a)
        f[6 * static_cast<long>(a) + 2] = F[lin.free[a]];
    const Eigen::VectorXd q = static_solution(lin, f);
    return {discrete_tip_deflection(b, F), q[6 * static_cast<long>(lin.free.size() - 1) + 2]};
}

VerifyCase cantilever_static_case(CantileverLoad load, bool quick) {
    const int N = time_case_spheres;
    BondedSystem probe = cantilever(N);
    const Beam b = beam_of(probe);
    const double magnitude = small_load(load, b, N);
    const double w_exact = discrete_tip_deflection(b, loads(load, N, magnitude));
    const double omega_1 = discrete_first_omega(probe);
    // Mass-proportional drag at twice omega_1: mode 1 critically damped, every other mode decays
    // at rate c/2 = omega_1. After 25/omega_1 the transient is (1 + 25) e^-25 = 4e-10 of w.
    const double c_drag = 2.0 * omega_1;
    const double duration = 25.0 / omega_1;
    const Vec3 g(0.0, 0.0, -magnitude / b.m);

    auto make_terms = [=](BondedSystem& s) {
        auto terms = bond_terms(s);
        if (load == CantileverLoad::tip)
            terms.push_back(std::make_unique<PointLoadTerm>(N, Vec3(0.0, 0.0, -magnitude)));
        else
            terms.push_back(std::make_unique<GravityTerm>(g));
        terms.push_back(std::make_unique<ViscousDampingTerm>(c_drag));
        return terms;
    };

    VerifyCase c;
    c.name = load == CantileverLoad::tip ? "cantilever_tip_static" : "cantilever_gravity_static";
    c.system = "cantilever of 10 free spheres (L = 0.1 m, r = 2.5 mm, Y = 1e9 Pa), " +
               load_name(load) + " for w = 1e-5 L, settled by drag c = 2 omega_1";
    c.reference = "exact static solution of the discrete chain (closed form)";
    c.measure = "|w_tip(t_end) - w_exact| / |w_exact|, t_end = 25/omega_1";
    c.dt_critical = critical_step(probe.p, make_terms(probe));
    c.fractions = halving_ladder(0.5, quick ? 2 : 3);
    c.tolerance = 1e-7;
    c.tolerance_note =
        "settling residual 4e-10 plus geometric nonlinearity O((w/L)^2) = 1e-10; the static "
        "state does not depend on dt";
    c.convergence = Convergence::none;
    c.note = "w_exact = " + fmt_g(w_exact, 8) + " m, omega_1 = " + fmt_g(omega_1, 6) + " rad/s";

    c.run = [=](double dt) {
        BondedSystem s = cantilever(N);
        Simulation sim(s.p, make_terms(s), dt, 0.0);
        const long steps = std::lround(duration / dt);
        Stopwatch clock;
        clock.start();
        for (long k = 0; k < steps; ++k) sim.step();
        clock.stop();
        const double w = s.p.position[N].z();
        double error = std::abs(w - w_exact) / std::abs(w_exact);
        if (!std::isfinite(error) || sim.divergence())
            error = std::numeric_limits<double>::infinity();
        return RungOutcome{error, steps, clock.seconds()};
    };
    return c;
}

VerifyCase cantilever_frequency_case(bool quick) {
    const int N = time_case_spheres;
    BondedSystem probe = cantilever(N);
    auto probe_terms = bond_terms(probe);
    const Beam b = beam_of(probe);
    auto lin = std::make_shared<Linearised>(
        linearise(probe.p, probe_terms, linearise_step * b.s_0, linearise_step));
    const UndampedModes modes(*lin);
    const double omega_1 = modes.omega()[0];
    // Start in the discrete first mode.
    // The eigenvector's sign is the solver's choice (round-off decides it): fix it by the tip, so
    // that the modal coordinate always starts positive and the same crossings are timed.
    const long tip_z = 6 * static_cast<long>(lin->free.size() - 1) + 2;
    const Eigen::VectorXd phi = modes.phi().col(0) / modes.phi().col(0)[tip_z];
    // Tip 1e-6 L: at 1e-5 L the amplitude's own frequency shift, ~(w/L)^2, was the floor of
    // the finest rung.
    const Eigen::VectorXd q0 = phi * (0.1 * deflection_over_L * beam_L);
    const Eigen::VectorXd weight = lin->mass.cwiseProduct(phi);  // modal coordinate = weight . q
    constexpr int periods = 4;

    VerifyCase c;
    c.name = "cantilever_frequency";
    c.system =
        "undamped cantilever of 10 free spheres (as the static cases), released from its "
        "first mode shape, w_tip = 1e-6 L";
    c.reference = "first eigenfrequency of the discrete chain (generalized eigenproblem of K, M)";
    c.measure =
        "|omega_measured / omega_1 - 1|, omega from 4 periods of up-crossings of the "
        "modal coordinate";
    c.dt_critical = critical_step(probe.p, probe_terms);
    second_order_ladder(c, halving_ladder(0.5, quick ? 3 : 4), omega_1, 1.0 / 12.0);
    c.tolerance_note = "(omega_1 dt)^2/12: twice Verlet's frequency error (omega dt)^2/24";
    c.note = "omega_1 = " + fmt_g(omega_1, 8) +
             " rad/s, omega_max/omega_1 = " + fmt_g(modes.omega().maxCoeff() / omega_1, 4);

    c.run = [=](double dt) {
        BondedSystem s = cantilever(N);
        const Particles rest = s.p;
        set_coordinates(s.p, rest, lin->free, q0, Eigen::VectorXd::Zero(q0.size()));
        Simulation sim(s.p, bond_terms(s), dt, 0.0);
        // Up-crossings of eta = phi^T M q, located by linear interpolation between steps (the
        // crossing is where eta is linear in t, so the interpolation error is O(dt^3)).
        std::vector<double> crossings;
        double eta_prev = weight.dot(coordinates(rest, s.p, lin->free));
        const long max_steps = std::lround((periods + 1.5) * 2.0 * pi / omega_1 / dt);
        Stopwatch clock;
        long steps = 0;
        while (steps < max_steps && static_cast<int>(crossings.size()) <= periods) {
            clock.start();
            sim.step();
            clock.stop();
            ++steps;
            const double eta = weight.dot(coordinates(rest, s.p, lin->free));
            if (eta_prev < 0.0 && eta >= 0.0)
                crossings.push_back(sim.time() - dt * eta / (eta - eta_prev));
            eta_prev = eta;
        }
        double error = std::numeric_limits<double>::infinity();
        if (static_cast<int>(crossings.size()) > periods && !sim.divergence()) {
            const double T = (crossings[periods] - crossings[0]) / periods;
            error = std::abs(2.0 * pi / T / omega_1 - 1.0);
        }
        return RungOutcome{error, steps, clock.seconds()};
    };
    return c;
}

std::vector<ModelErrorRow> cantilever_model_errors(const std::vector<int>& spheres) {
    std::vector<ModelErrorRow> rows;
    for (const CantileverLoad load : {CantileverLoad::tip, CantileverLoad::gravity}) {
        for (const int N : spheres) {
            BondedSystem s = cantilever(N);
            const Beam b = beam_of(s);
            ModelErrorRow r;
            r.quantity = load_name(load);
            r.spheres = N;
            r.s_0_over_L = 1.0 / N;
            r.discrete = discrete_tip_deflection(b, loads(load, N, 1.0));
            r.euler_bernoulli = euler_bernoulli_tip(load, b, N, 1.0);
            r.timoshenko = timoshenko_tip(load, b, N, 1.0);
            rows.push_back(r);
        }
    }
    for (const int N : spheres) {
        BondedSystem s = cantilever(N);
        const Beam b = beam_of(s);
        ModelErrorRow r;
        r.quantity = "first frequency";
        r.spheres = N;
        r.s_0_over_L = 1.0 / N;
        r.discrete = discrete_first_omega(s);
        r.euler_bernoulli =
            sqr(beta_1) * std::sqrt(b.EI / (b.rho_l * std::pow((N + 0.5) * b.s_0, 4)));
        r.timoshenko = std::numeric_limits<double>::quiet_NaN();
        rows.push_back(r);
    }
    for (std::size_t k = 0; k < rows.size(); ++k) {
        ModelErrorRow& r = rows[k];
        r.error_eb = std::abs(r.discrete / r.euler_bernoulli - 1.0);
        r.error_timoshenko = std::isnan(r.timoshenko) ? std::numeric_limits<double>::quiet_NaN()
                                                      : std::abs(r.discrete / r.timoshenko - 1.0);
        r.order_eb = r.order_timoshenko = std::numeric_limits<double>::quiet_NaN();
        if (k > 0 && rows[k - 1].quantity == r.quantity) {
            const double refine = std::log(rows[k - 1].s_0_over_L / r.s_0_over_L);
            r.order_eb = std::log(rows[k - 1].error_eb / r.error_eb) / refine;
            r.order_timoshenko =
                std::log(rows[k - 1].error_timoshenko / r.error_timoshenko) / refine;
        }
    }
    return rows;
}

}  // namespace fiberdem::app
