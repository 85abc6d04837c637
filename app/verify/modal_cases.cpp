// A small 3-D system against the modal solution of its linearised equations, and the energy drift
// of an undamped one (DESIGN.md §7).

#include <cmath>
#include <memory>
#include <random>

#include "app/verify/case_support.hpp"
#include "app/verify/cases.hpp"
#include "app/verify/linearised.hpp"
#include "app/verify/small_systems.hpp"

namespace fiberdem::app {

namespace {

constexpr std::size_t helix_spheres = 6;
constexpr double helix_R = 2.0e-3;     // helix radius [m]
constexpr double helix_turn = 0.5;     // turn per sphere [rad]
constexpr double helix_rise = 0.4e-3;  // rise per sphere [m]

double helix_chord() {
    return std::sqrt(sqr(2.0 * helix_R * std::sin(0.5 * helix_turn)) + sqr(helix_rise));
}

// A helix of alternating spheres (r 0.5/0.7 mm, densities 1000/1500 kg/m^3, two materials),
// random orientations, bonded in its own shape (keep_original_shape on). Clamped: sphere 0 fixed.
BondedSystem helix_fiber(bool clamped, double D) {
    std::mt19937_64 gen(20240611);
    std::normal_distribution<double> g;
    std::vector<SphereSpec> spheres;
    for (std::size_t k = 0; k < helix_spheres; ++k) {
        const double phi = helix_turn * static_cast<double>(k);
        const bool odd = k % 2 == 1;
        SphereSpec sp{Vec3(helix_R * std::cos(phi), helix_R * std::sin(phi),
                           helix_rise * static_cast<double>(k)),
                      odd ? 0.7e-3 : 0.5e-3, odd ? 1500.0 : 1000.0, odd ? 1 : 0};
        sp.fixed = clamped && k == 0;
        sp.orientation = Quat(g(gen), g(gen), g(gen), g(gen)).normalized();
        spheres.push_back(sp);
    }
    const FiberMaterial a{1.0e7, 0.3, D, D};
    const FiberMaterial b{3.0e7, 0.4, D, D};
    return bonded_fiber(spheres, {a, b}, 1.3 * helix_chord(), true);
}

// Mass-weighted norm sqrt(q^T M q).
double m_norm(const Eigen::VectorXd& q, const Eigen::VectorXd& mass) {
    return std::sqrt(q.cwiseProduct(q).dot(mass));
}

}  // namespace

VerifyCase modal_case(bool damped, bool quick) {
    const double D = damped ? 0.1 : 0.0;
    BondedSystem probe = helix_fiber(true, D);
    auto probe_terms = bond_terms(probe);
    const double s_0 = helix_chord();
    auto lin = std::make_shared<Linearised>(
        linearise(probe.p, probe_terms, linearise_step * s_0, linearise_step));

    // A random small displacement of every coordinate, at rest: every mode is excited. Amplitude
    // 1e-7 (of s_0, in rad) balances the model's nonlinearity, O(1e-7) relative, against the
    // round-off of displacements that small (1e-16 x / u per step, a random walk): the error
    // floor is near 5e-7, below every rung.
    std::mt19937_64 gen(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::VectorXd q0(lin->mass.size());
    for (long k = 0; k < q0.size(); ++k) q0[k] = 1e-7 * u(gen) * ((k % 6) < 3 ? s_0 : 1.0);
    const Eigen::VectorXd v0 = Eigen::VectorXd::Zero(q0.size());

    const auto modes = std::make_shared<const UndampedModes>(*lin);
    const double omega_max = modes->omega().maxCoeff();

    VerifyCase c;
    c.name = damped ? "modal_helix_damped" : "modal_helix";
    c.system = std::string(
                   "clamped 3-D helix of 6 alternating spheres (two materials, random "
                   "orientations, bending on") +
               (damped ? ", D = 0.1" : ", undamped") + "), random small displacement";
    c.reference = damped ? "exp(A t) z_0 of the linearised first-order system, A = [0 I; "
                           "-M^-1 K, -M^-1 C] (matrix exponential), K and C from the model"
                         : "modal solution of K phi = omega^2 M phi (generalized eigenproblem), "
                           "K from the model by central differences";
    c.measure = "max_t |M^1/2 (q - q_exact)| / |M^1/2 q_0| over 20 periods of the fastest mode";
    c.dt_critical = critical_step(probe.p, probe_terms);
    // Damping takes the fastest modes' phase error away: the damped case starts coarser.
    second_order_ladder(c,
                        damped ? halving_ladder(1.0 / 8.0, quick ? 3 : 4)
                               : halving_ladder(1.0 / 16.0, quick ? 3 : 5),
                        omega_max, 6.0);
    c.tolerance_note =
        "6 (omega_max dt)^2: the fastest mode's phase error over 20 periods is "
        "5.2 (omega_max dt)^2";
    c.note = "omega_max = " + fmt_g(omega_max, 6) +
             " rad/s, estimate 2/dt_c = " + fmt_g(2.0 / c.dt_critical, 6) +
             " rad/s, slowest mode " + fmt_g(modes->omega().minCoeff(), 6) + " rad/s";

    const auto [dt_sample, samples] = sampling_over(c, 20.0 * 2.0 * pi / omega_max);
    std::shared_ptr<const DampedResponse> response;
    if (damped) response = std::make_shared<DampedResponse>(*lin, q0, v0, dt_sample, samples);
    const double norm_0 = m_norm(q0, lin->mass);
    c.run = [=](double dt) {
        BondedSystem s = helix_fiber(true, D);
        const Particles rest = s.p;
        set_coordinates(s.p, rest, lin->free, q0, v0);
        Simulation sim(s.p, bond_terms(s), dt, 0.0);
        return sampled_run(sim, dt, dt_sample, samples, [&](double t) {
            const Eigen::VectorXd q = coordinates(rest, s.p, lin->free);
            const Eigen::VectorXd q_exact = damped ? response->q(t) : modes->response(t, q0, v0);
            return m_norm(q - q_exact, lin->mass) / norm_0;
        });
    };
    return c;
}

VerifyCase energy_drift_case(bool quick) {
    BondedSystem probe = helix_fiber(false, 0.0);
    VerifyCase c;
    c.name = "energy_drift_helix";
    c.system = "free 3-D helix of 6 alternating spheres, undamped, random kick of every sphere";
    c.reference = "energy conservation: kinetic + elastic = E_0";
    c.measure = "max_t |E(t) - E_0| / E_0 over 50 periods of the estimated fastest mode";
    c.dt_critical = critical_step(probe.p, bond_terms(probe));
    const double omega_est = 2.0 / c.dt_critical;
    second_order_ladder(c, halving_ladder(0.5, quick ? 4 : 7), omega_est, 0.25);
    c.tolerance_note =
        "(omega dt)^2/4 with omega = 2/dt_c >= omega_max: the amplitude of Verlet's "
        "energy error of a harmonic mode";

    // Speeds that strain the bonds by about 1e-4: far from breaking, nearly linear.
    std::mt19937_64 gen(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Vec3> v, w;
    const double speed = 1e-4 * helix_chord() * omega_est;
    for (std::size_t k = 0; k < probe.p.size(); ++k) {
        v.emplace_back(speed * Vec3(u(gen), u(gen), u(gen)));
        w.emplace_back(speed / probe.p.radius[k] * Vec3(u(gen), u(gen), u(gen)));
    }
    const auto [dt_sample, samples] = sampling_over(c, 50.0 * 2.0 * pi / omega_est);
    c.run = [=](double dt) {
        BondedSystem s = helix_fiber(false, 0.0);
        s.p.velocity = v;
        s.p.angular_velocity = w;
        Simulation sim(s.p, bond_terms(s), dt, 0.0);
        const double E_0 = sim.energy().kinetic + sim.energy().elastic;
        // Sample every step: the largest deviation can fall between the coarse samples.
        return sampled_run(sim, dt, dt, samples * std::lround(dt_sample / dt), [&](double) {
            return std::abs(sim.energy().kinetic + sim.energy().elastic - E_0) / E_0;
        });
    };
    return c;
}

}  // namespace fiberdem::app
