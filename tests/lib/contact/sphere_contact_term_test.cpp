// Sphere–sphere contacts (DESIGN.md §4): normal impacts rebound with the requested restitution
// and last the Hertz time, momentum is conserved to round-off, the Verlet list is the brute-force
// list, the tangential history survives rebuilds, bonded neighbours do not collide and the two
// spheres of a broken bond do.

#include "lib/contact/sphere_contact_term.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/parallel.hpp"
#include "lib/simulation.hpp"
#include "tests/lib/contact/impact_support.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;

namespace {

constexpr double r_a = 1.0e-3, r_b = 1.5e-3;      // [m]
constexpr double rho_a = 2500.0, rho_b = 1200.0;  // [kg/m^3]
ContactMaterial material(double e, double mu = 0.5) { return ContactMaterial{1.0e7, 0.3, e, mu}; }
const double Y_star = 1.0 / (2.0 * (1.0 - 0.3 * 0.3) / 1.0e7);

std::unique_ptr<SphereContactTerm> contacts(const std::vector<ContactMaterial>& m,
                                            const Bonds* bonds = nullptr, double skin = 0.2e-3) {
    return std::make_unique<SphereContactTerm>(m, bonds, skin, 1.0);
}

// Two spheres a, b approaching along the unit vector n (from b to a) at relative speed v.
Particles head_on(const Vec3& n, double v, double gap) {
    Particles p;
    p.add(Vec3(0.001, -0.002, 0.003), r_b, rho_b, 1, 0);
    p.add(p.position[0] + (r_a + r_b + gap) * n, r_a, rho_a, 0, 0);
    // Momentum zero: each moves with v m_other / (m_a + m_b).
    const double m_a = p.mass[1], m_b = p.mass[0];
    p.velocity[1] = -v * m_b / (m_a + m_b) * n;
    p.velocity[0] = v * m_a / (m_a + m_b) * n;
    return p;
}

// A random cluster: 4 x 4 x 4 spheres of radii 0.8..1 mm on a lattice of 2.05 mm, two materials,
// random velocities (0.5 m/s) and spins, so that many collide.
Particles cluster(test::Random& rng) {
    Particles p;
    for (int k = 0; k < 64; ++k) {
        const Vec3 x = 2.05e-3 * Vec3(k % 4, (k / 4) % 4, k / 16) + Vec3(0.01, 0.02, -0.03);
        p.add(x, rng.uniform(0.8e-3, 1.0e-3), k % 3 == 0 ? rho_a : rho_b, k, k % 2);
        p.velocity[k] = rng.vector(0.5);
        p.angular_velocity[k] = rng.vector(300.0);
    }
    return p;
}

/// One impact of the two spheres of p (from head_on) with restitution e, run at t_c / 2000 to
/// its end; t_c is the Hertz time of effective mass m_star. Returns the measured impact and t_c.
std::pair<test::MeasuredImpact, double> impact(Particles& p, const Vec3& n, double v, double e,
                                               double m_star) {
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(contacts({material(e)}));
    const double t_c = test::hertz_contact_time(m_star, r_a * r_b / (r_a + r_b), Y_star, v);
    Simulation sim(p, std::move(terms), t_c / 2000.0, 0.0);
    auto overlap = [&] { return r_a + r_b - (p.position[1] - p.position[0]).norm(); };
    auto approach = [&] { return -(p.velocity[1] - p.velocity[0]).dot(n); };
    return {test::run_impact(sim, overlap, approach, 10.0 * t_c), t_c};
}

double two_body_mass(const Particles& p) { return p.mass[0] * p.mass[1] / (p.mass[0] + p.mass[1]); }

}  // namespace

TEST_CASE("sphere contacts: a normal impact rebounds with e = 0.3, 0.5, 0.9 within 1 %",
          "[contact][restitution]") {
    // Unequal radii and masses; the damping is calibrated so that the exact dynamics rebounds
    // with e to 1e-8; velocity Verlet at t_c / 2000 adds 1e-4. 1 % is the tolerance.
    constexpr double restitution_tol = 0.01;
    const Vec3 n = Vec3(1.0, 2.0, -0.5).normalized();
    const double v = 1.0;  // [m/s]
    for (const double e : {0.3, 0.5, 0.9}) {
        Particles p = head_on(n, v, 1e-6);
        const auto [m, t_c] = impact(p, n, v, e, two_body_mass(p));
        REQUIRE(m.complete);
        std::cout << "[measured] sphere-sphere, e = " << e << ": restitution " << m.restitution
                  << " (error " << (m.restitution / e - 1.0) * 100.0 << " %)\n";
        CHECK(m.restitution == Approx(e).epsilon(restitution_tol));
    }
}

TEST_CASE("sphere contacts: an elastic impact lasts the Hertz contact time within 2 %",
          "[contact][restitution]") {
    constexpr double duration_tol = 0.02;
    const Vec3 n = Vec3(-0.3, 0.2, 1.0).normalized();
    const double v = 0.3;
    Particles p = head_on(n, v, 1e-6);
    const auto [m, t_c] = impact(p, n, v, 1.0, two_body_mass(p));
    REQUIRE(m.complete);
    std::cout << "[measured] sphere-sphere, e = 1: contact time " << m.duration << " s, Hertz "
              << t_c << " s (error " << (m.duration / t_c - 1.0) * 100.0 << " %)\n";
    CHECK(m.duration == Approx(t_c).epsilon(duration_tol));
    CHECK(m.restitution == Approx(1.0).epsilon(1e-4));
}

TEST_CASE("sphere contacts: a sphere hitting a fixed one sees m* = its own mass", "[contact]") {
    // A fixed sphere is infinitely heavy. The dashpot is calibrated with m*, the motion has the
    // moving sphere's mass: the rebound has e only if m* = m_moving (with the two-body m* of the
    // two masses, e came out 0.37 and 0.64, 23 % and 27 % too high).
    const Vec3 n = Vec3(0.2, -1.0, 0.4).normalized();
    const double v = 0.5;
    for (const auto& [fixed, e] : {std::pair{0, 0.3}, std::pair{1, 0.5}}) {
        Particles p = head_on(n, v, 1e-6);
        const int moving = 1 - fixed;
        p.fixed[static_cast<std::size_t>(fixed)] = 1;
        p.velocity[static_cast<std::size_t>(fixed)] = Vec3::Zero();
        p.velocity[static_cast<std::size_t>(moving)] = (fixed == 0 ? -v : v) * n;
        const auto [m, t_c] = impact(p, n, v, e, p.mass[static_cast<std::size_t>(moving)]);
        REQUIRE(m.complete);
        CHECK(m.restitution == Approx(e).epsilon(0.01));
        CHECK(p.position[static_cast<std::size_t>(fixed)] ==
              (fixed == 0 ? Vec3(0.001, -0.002, 0.003)
                          : Vec3(Vec3(0.001, -0.002, 0.003) + (r_a + r_b + 1e-6) * n)));
    }
}

TEST_CASE("sphere contacts: linear and angular momentum are conserved to round-off",
          "[contact][momentum]") {
    // Forces are pairwise opposite and the torques balance r x F exactly (both contact points
    // at the middle of the overlap), so velocity Verlet conserves both momenta exactly; 2000
    // steps add a few eps each.
    constexpr double momentum_tol = 1e-12;
    test::Random rng(5);
    Particles p = cluster(rng);
    const Momentum before = momentum(p);
    double P_scale = 0.0, L_scale = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        P_scale += p.mass[k] * p.velocity[k].norm();
        L_scale += p.position[k].norm() * p.mass[k] * p.velocity[k].norm() +
                   p.inertia[k] * p.angular_velocity[k].norm();
    }
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(contacts({material(0.5, 0.5), material(0.8, 0.3)}));
    auto* term = static_cast<SphereContactTerm*>(terms[0].get());
    Simulation sim(p, std::move(terms), 2e-7, 0.0);
    std::size_t most = 0;
    for (int s = 0; s < 2000; ++s) {
        sim.step();
        most = std::max(most, term->contact_count());
    }
    REQUIRE_FALSE(sim.divergence());
    const Momentum after = momentum(p);
    const double dP = (after.linear - before.linear).norm() / P_scale;
    const double dL = (after.angular - before.angular).norm() / L_scale;
    std::cout << "[measured] sphere contacts, 64 spheres, 2000 steps, up to " << most
              << " contacts, " << term->neighbor_list().builds() << " list builds: |dP|/P = " << dP
              << ", |dL|/L = " << dL << "\n";
    CHECK(most >= 5);
    CHECK(sim.energy().dissipated > 0.0);
    CHECK(dP <= momentum_tol);
    CHECK(dL <= momentum_tol);
}

// 392 pressed-together spheres and 1,608 far apart and at rest, all numbered in random order.
Particles scattered_spheres() {
    test::Random rng(11);
    std::vector<int> order(2000);
    for (int k = 0; k < 2000; ++k) order[k] = k;
    for (int k = 1999; k > 0; --k)
        std::swap(order[k], order[static_cast<int>(rng.uniform(0.0, k + 1.0)) % (k + 1)]);
    Particles p;
    for (const int c : order) {
        if (c < 392) {  // the pressed lattice, overlaps up to 0.05 mm
            p.add(1.95e-3 * Vec3(c % 7, (c / 7) % 7, c / 49), rng.uniform(0.95e-3, 1.0e-3),
                  c % 3 == 0 ? rho_a : rho_b, c, c % 2);
            p.velocity[p.size() - 1] = rng.vector(0.5);
            p.angular_velocity[p.size() - 1] = rng.vector(300.0);
        } else {
            const int k = c - 392;
            p.add(Vec3(0.1, 0.0, 0.0) + 5e-3 * Vec3(k % 12, (k / 12) % 12, k / 144), 1.0e-3, rho_b,
                  c, 0);
        }
    }
    return p;
}

TEST_CASE("sphere contacts: threads change no bit when every range holds partners of every other",
          "[contact][threads]") {
    // scattered_spheres: a sphere's partners lie in every thread's range, so that the terms
    // deferred from all the earlier ranges must be added in the one order (descending row) that one
    // thread makes.
    const int before = thread_count();
    std::vector<Particles> runs;
    std::size_t most = 0;
    for (const int threads : {1, 2, 3}) {
        set_thread_count(threads);
        runs.push_back(scattered_spheres());
        std::vector<std::unique_ptr<ForceTerm>> terms;
        terms.push_back(contacts({material(0.5, 0.5), material(0.8, 0.3)}));
        auto* term = static_cast<SphereContactTerm*>(terms[0].get());
        Simulation sim(runs.back(), std::move(terms), 2e-7, 0.0);
        for (int s = 0; s < 2000; ++s) {
            sim.step();
            most = std::max(most, term->contact_count());
        }
        REQUIRE_FALSE(sim.divergence());
        CHECK(term->neighbor_list().builds() >= 2);
    }
    set_thread_count(before);
    std::cout << "[measured] 2,000 spheres, 2000 steps, up to " << most
              << " contacts: positions and spins bitwise equal on 1, 2 and 3 threads\n";
    CHECK(most >= 50);
    for (std::size_t r = 1; r < runs.size(); ++r) {
        CHECK(runs[r].position == runs[0].position);
        CHECK(runs[r].velocity == runs[0].velocity);
        CHECK(runs[r].angular_velocity == runs[0].angular_velocity);
    }
}

namespace {

/// The contact term without the drift's bounds (StepContext::moved): every evaluation makes the
/// list's own full stale check.
class UnwatchedContacts final : public ForceTerm {
  public:
    explicit UnwatchedContacts(std::unique_ptr<SphereContactTerm> t) : t_(std::move(t)) {}
    std::string name() const override { return t_->name(); }
    std::string describe() const override { return t_->describe(); }
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override {
        StepContext unwatched = ctx;
        unwatched.moved = nullptr;
        return t_->compute(p, ft, unwatched);
    }
    std::vector<TimeStepLimit> time_step_limits(const Particles& p) const override {
        return t_->time_step_limits(p);
    }
    const SphereContactTerm& inner() const { return *t_; }

  private:
    std::unique_ptr<SphereContactTerm> t_;
};

}  // namespace

TEST_CASE("sphere contacts: the stale check after the drift rebuilds when the full check does",
          "[contact][neighbor]") {
    // The bounds from the drift's block-by-block steps (on two threads) against the full pass
    // over the spheres before every evaluation, with a thin skin that makes the list go stale every
    // few steps.
    const int before = thread_count();
    set_thread_count(2);
    const double skin = 0.02e-3;
    std::vector<std::size_t> builds_watched, builds_full;
    Particles watched = scattered_spheres(), full = scattered_spheres();
    {
        std::vector<std::unique_ptr<ForceTerm>> terms;
        terms.push_back(contacts({material(0.5, 0.5), material(0.8, 0.3)}, nullptr, skin));
        const auto* term = static_cast<SphereContactTerm*>(terms[0].get());
        Simulation sim(watched, std::move(terms), 2e-7, 0.0);
        for (int s = 0; s < 1000; ++s) {
            sim.step();
            builds_watched.push_back(term->neighbor_list().builds());
        }
    }
    {
        std::vector<std::unique_ptr<ForceTerm>> terms;
        terms.push_back(std::make_unique<UnwatchedContacts>(
            contacts({material(0.5, 0.5), material(0.8, 0.3)}, nullptr, skin)));
        const auto* term = static_cast<UnwatchedContacts*>(terms[0].get());
        Simulation sim(full, std::move(terms), 2e-7, 0.0);
        for (int s = 0; s < 1000; ++s) {
            sim.step();
            builds_full.push_back(term->inner().neighbor_list().builds());
        }
    }
    set_thread_count(before);
    std::cout << "[measured] 2,000 spheres, 1000 steps: " << builds_full.back()
              << " list builds, at the same steps with the check after the drift\n";
    CHECK(builds_full.back() >= 10);
    CHECK(builds_watched == builds_full);
    CHECK(watched.position == full.position);
    CHECK(watched.angular_velocity == full.angular_velocity);
}

TEST_CASE("neighbour list: the cell-list build finds exactly the brute-force pairs",
          "[contact][neighbor]") {
    test::Random rng(3);
    Particles p;
    // 500 spheres of mixed radii in a slab, some fixed.
    for (int k = 0; k < 500; ++k) {
        p.add(Vec3(rng.uniform(0, 0.02), rng.uniform(0, 0.02), rng.uniform(0, 0.004)),
              rng.uniform(0.3e-3, 1.0e-3), 1000.0, k, 0);
        p.fixed[k] = k % 7 == 0;
    }
    // Exclude a few pairs as if bonded.
    Bonds bonds;
    for (int k = 0; k + 1 < 500; k += 3) {
        bonds.i.push_back(k);
        bonds.j.push_back(k + 1);
        bonds.intact.push_back(1);
    }
    bonds.shape_of.assign(bonds.i.size(), 0);
    bonds.s_0.assign(bonds.i.size(), 1e-3);
    bonds.shapes.resize(1);
    bonds.kind.assign(bonds.i.size(), 0);
    bonds.kinds.resize(1);
    const double skin = 0.4e-3;
    NeighborList list(skin);
    list.build(p, bonded_exclusions(&bonds, p.size()));
    std::vector<std::pair<int, int>> expected, found;
    for (int i = 0; i < 500; ++i)
        for (int j = i + 1; j < 500; ++j) {
            if (p.fixed[i] && p.fixed[j]) continue;
            if (j == i + 1 && i % 3 == 0) continue;
            if ((p.position[i] - p.position[j]).norm() < p.radius[i] + p.radius[j] + skin)
                expected.emplace_back(i, j);
        }
    for (int i = 0; i < 500; ++i)
        for (int k = list.row_start()[i]; k < list.row_start()[i + 1]; ++k)
            found.emplace_back(i, list.partner()[k]);
    CHECK(found.size() == expected.size());
    CHECK(found == expected);  // rows ascending in i, partners ascending in j
    REQUIRE(expected.size() > 500);

    // Stale only once some sphere moved more than half the skin.
    CHECK_FALSE(list.stale(p));
    p.position[17].x() += 0.49 * skin;
    CHECK_FALSE(list.stale(p));
    p.position[17].x() += 0.02 * skin;
    CHECK(list.stale(p));

    // Values follow their pairs through a rebuild; new pairs start fresh.
    std::vector<int> old_values(list.pair_count()), new_values;
    for (std::size_t k = 0; k < old_values.size(); ++k)
        old_values[k] = 1000 * (found[k].first + 1) + found[k].second;
    p.position[40] += Vec3(2e-3, 0.0, 0.0);
    list.build(p, bonded_exclusions(&bonds, p.size()));
    list.carry_over(old_values, new_values, -1);
    int carried = 0, fresh = 0;
    for (int i = 0; i < 500; ++i)
        for (int k = list.row_start()[i]; k < list.row_start()[i + 1]; ++k) {
            const int j = list.partner()[k];
            const bool was = std::binary_search(expected.begin(), expected.end(), std::pair{i, j});
            if (was) {
                CHECK(new_values[k] == 1000 * (i + 1) + j);
                ++carried;
            } else {
                CHECK(new_values[k] == -1);
                ++fresh;
            }
        }
    CHECK(carried > 500);
    CHECK(fresh > 0);
}

TEST_CASE("sphere contacts: the tangential history survives neighbour-list rebuilds",
          "[contact][history]") {
    // The pairs are evaluated in the same order whatever the list holds beyond them, so a skin
    // that rebuilds every few steps and one that never rebuilds give the same forces bit for bit
    // only if every history is carried over; a lost history would change the friction forces.
    test::Random rng_a(9), rng_b(9);
    Particles p = cluster(rng_a), q = cluster(rng_b);
    std::vector<std::unique_ptr<ForceTerm>> terms_p, terms_q;
    terms_p.push_back(contacts({material(0.5, 0.5), material(0.8, 0.3)}, nullptr, 2e-6));
    terms_q.push_back(contacts({material(0.5, 0.5), material(0.8, 0.3)}, nullptr, 5e-3));
    auto* often = static_cast<SphereContactTerm*>(terms_p[0].get());
    auto* never = static_cast<SphereContactTerm*>(terms_q[0].get());
    Simulation sim_p(p, std::move(terms_p), 2e-7, 0.0), sim_q(q, std::move(terms_q), 2e-7, 0.0);
    double max_diff = 0.0, max_force = 0.0;
    for (int s = 0; s < 1500; ++s) {
        sim_p.step();
        sim_q.step();
        for (std::size_t k = 0; k < p.size(); ++k) {
            max_diff =
                std::max(max_diff, (sim_p.forces().force[k] - sim_q.forces().force[k]).norm());
            max_force = std::max(max_force, sim_q.forces().force[k].norm());
        }
    }
    std::cout << "[measured] history across rebuilds: " << often->neighbor_list().builds() << " vs "
              << never->neighbor_list().builds() << " builds, max force difference " << max_diff
              << " N of " << max_force << " N\n";
    CHECK(often->neighbor_list().builds() > 50);
    CHECK(never->neighbor_list().builds() == 1);
    CHECK(max_force > 0.0);
    CHECK(max_diff == 0.0);
}

TEST_CASE("sphere contacts: between rebuilds only the current list and its histories are held",
          "[contact][memory]") {
    // A rebuild needs the previous list and histories for the carry-over, and must give their
    // memory back after it: 28 bytes per listed pair, a tenth of a fiber pile's memory. Assigning
    // `= {}` to a vector keeps its capacity, which this catches.
    Particles p = scattered_spheres();
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(contacts({material(0.5, 0.5), material(0.8, 0.3)}, nullptr, 4e-6));
    auto* term = static_cast<SphereContactTerm*>(terms[0].get());
    Simulation sim(p, std::move(terms), 2e-7, 0.0);
    const NeighborList& list = term->neighbor_list();
    const std::size_t n = p.size();
    std::size_t most_pairs = 0, most_held = 0, wrong = 0;
    for (int s = 0; s < 300; ++s) {
        sim.step();
        // Row starts, partners and the positions at the build (float), one history and one row
        // index per pair.
        const std::size_t pairs = list.pair_count();
        const std::size_t expected = 4 * (n + 1) + 4 * pairs + 12 * n + 24 * pairs + 4 * pairs;
        wrong += term->held_bytes() != expected ? 1 : 0;
        most_pairs = std::max(most_pairs, pairs);
        most_held = std::max(most_held, term->held_bytes());
    }
    std::cout << "[measured] " << list.builds() << " builds, up to " << most_pairs << " pairs and "
              << most_held << " bytes held, " << wrong
              << " steps holding more than the current list\n";
    CHECK(list.builds() > 10);
    CHECK(most_pairs > 500);
    CHECK(wrong == 0);
}

TEST_CASE("sphere contacts: bonded neighbours exert no contact force; a broken bond's pair does",
          "[contact][bond]") {
    // Two spheres bonded at s_0 = 1.5 r: they overlap by 0.5 r, but the bond models them.
    const double r = 1e-3, s_0 = 1.5e-3;
    Particles p;
    p.add(Vec3::Zero(), r, 1000.0, 0, 0);
    p.add(Vec3(s_0, 0.0, 0.0), r, 1000.0, 0, 0);
    Bonds bonds;
    const std::vector<FiberMaterial> fm{FiberMaterial{1e7, 0.3, 0.0, 0.0}};
    REQUIRE_FALSE(create_fiber_bonds(p, fm, {0, 2, false, 1.6e-3, true}, bonds));
    REQUIRE(bonds.size() == 1);
    auto term = contacts({material(0.5)}, &bonds);
    ForceTorque ft;
    ft.reset(2);
    term->compute(p, ft, StepContext{0.0, 0.0});
    CHECK(ft.force[0] == Vec3::Zero());
    CHECK(ft.force[1] == Vec3::Zero());
    CHECK(term->neighbor_list().pair_count() == 0);

    // The bond breaks: the same overlap now pushes them apart with the Hertz force
    // 4/3 Y* sqrt(R*) delta^(3/2), R* = r/2.
    bonds.mark_broken(0);
    ft.reset(2);
    term->compute(p, ft, StepContext{0.0, 0.0});
    const double F = 4.0 / 3.0 * Y_star * std::sqrt(0.5 * r) * std::pow(2.0 * r - s_0, 1.5);
    CHECK(term->neighbor_list().pair_count() == 1);
    CHECK((ft.force[1] - F * Vec3::UnitX()).norm() <= 1e-12 * F);
    CHECK((ft.force[0] + F * Vec3::UnitX()).norm() <= 1e-12 * F);
}

TEST_CASE("sphere contacts: the two spheres of a bond broken in flight collide and rebound",
          "[contact][bond][restitution]") {
    // The bond term breaks the bond (s > s_max) at the first evaluation; the contact term then
    // lists the pair, and the spheres, approaching, collide with restitution e (1 %).
    constexpr double restitution_tol = 0.01;
    const double r = 1e-3, s_0 = 2.2e-3, e = 0.5, v = 0.5;
    Particles p;
    p.add(Vec3::Zero(), r, 1000.0, 0, 0);
    p.add(Vec3(s_0, 0.0, 0.0), r, 1000.0, 0, 0);
    Bonds bonds;
    const std::vector<FiberMaterial> fm{FiberMaterial{1e7, 0.3, 0.0, 0.0}};
    REQUIRE_FALSE(create_fiber_bonds(p, fm, {0, 2, false, 2.3e-3, true}, bonds));
    p.position[1].x() = 2.4e-3;  // beyond s_max
    p.velocity[0] = Vec3(0.5 * v, 0.0, 0.0);
    p.velocity[1] = Vec3(-0.5 * v, 0.0, 0.0);
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(make_bond_term(bonds, true, false));
    terms.push_back(contacts({material(e)}, &bonds));
    const double t_c = test::hertz_contact_time(0.5 * p.mass[0], 0.5 * r, Y_star, v);
    Simulation sim(p, std::move(terms), t_c / 2000.0, 0.0);
    CHECK(bonds.intact[0] == 0);
    auto overlap = [&] { return 2.0 * r - (p.position[1] - p.position[0]).norm(); };
    auto approach = [&] { return p.velocity[0].x() - p.velocity[1].x(); };
    const auto m = test::run_impact(sim, overlap, approach, 0.01);
    REQUIRE(m.complete);
    std::cout << "[measured] broken bond's pair: restitution " << m.restitution << "\n";
    CHECK(m.restitution == Approx(e).epsilon(restitution_tol));
}
