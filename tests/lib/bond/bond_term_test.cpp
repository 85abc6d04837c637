// The bond loop (lib/bond/bond_term.hpp): it equals a plain loop over evaluate, does not depend
// on the storage order, marks broken bonds, and a whole stressed fiber is objective
// (STYLE.md §7.4, §7.6; DESIGN.md §3.2 property 3).

#include "lib/bond/bond_term.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <iostream>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/parallel.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

// Round-off of sums of a few bond forces of similar size.
constexpr double round_off = 1e-13;

const std::vector<FiberMaterial> materials{material_a, material_b};

/// Moves every sphere by up to dx [m], turns it by up to `turn` [rad] about each axis, and sets
/// it moving at up to v [m/s] and spinning at up to w [rad/s], at random.
void jostle(Particles& p, Random& rng, double dx, double turn, double v, double w) {
    for (std::size_t k = 0; k < p.size(); ++k) {
        p.position[k] += rng.vector(dx);
        p.orientation[k] = turned(rng.vector(turn), p.orientation[k]);
        p.velocity[k] = rng.vector(v);
        p.angular_velocity[k] = rng.vector(w);
    }
}

/// A helix of 10 spheres bonded with keep_original_shape on, then deformed and set moving at
/// random: a stressed, moving fiber.
struct StressedFiber {
    Particles p;
    Bonds bonds;
};

StressedFiber stressed_fiber(Random& rng) {
    StressedFiber f;
    f.p = chain(helix(10, 2.0e-3, 0.5, 0.4e-3, Vec3(0.3e-3, -0.2e-3, 0.1e-3)), 0.5e-3, 1000.0);
    for (std::size_t k = 0; k < f.p.size(); ++k) {
        f.p.orientation[k] = rng.rotation();
        f.p.material[k] = static_cast<std::int32_t>(k % 2);
    }
    REQUIRE_FALSE(
        create_fiber_bonds(f.p, materials, {0, f.p.size(), false, 1.5e-3, true}, f.bonds));
    jostle(f.p, rng, 0.03e-3, 0.2, 0.05, 100.0);
    return f;
}

double max_norm(const std::vector<Vec3>& v) {
    double m = 0.0;
    for (const Vec3& x : v) m = std::max(m, x.norm());
    return m;
}

}  // namespace

TEST_CASE("bond term: accumulate_bond_forces equals a plain loop over evaluate", "[bond][term]") {
    Random rng(91);
    StressedFiber f = stressed_fiber(rng);
    ForceTorque ft;
    ft.reset(f.p.size());
    const TermEnergy e = accumulate_bond_forces<true, true>(f.p, f.bonds, ft);

    std::vector<Vec3> force(f.p.size(), Vec3::Zero()), torque(f.p.size(), Vec3::Zero());
    double energy = 0.0, dissipation = 0.0;
    for (std::size_t b = 0; b < f.bonds.size(); ++b) {
        const std::size_t i = f.bonds.i[b], j = f.bonds.j[b];
        const BondEnds ends{f.p.position[i],    f.p.position[j],         f.p.velocity[i],
                            f.p.velocity[j],    f.p.angular_velocity[i], f.p.angular_velocity[j],
                            f.p.orientation[i], f.p.orientation[j]};
        const BondResult r = evaluate<true, true>(f.bonds.coeff(b), f.bonds.rest(b), ends);
        force[i] -= r.force_on_j;
        force[j] += r.force_on_j;
        torque[i] += r.torque_on_i;
        torque[j] += r.torque_on_j;
        energy += r.energy;
        dissipation += r.dissipation;
    }
    const double F = max_norm(force), T = max_norm(torque);
    for (std::size_t k = 0; k < f.p.size(); ++k) {
        CHECK((ft.force[k] - force[k]).norm() <= round_off * F);
        CHECK((ft.torque[k] - torque[k]).norm() <= round_off * T);
    }
    CHECK(e.potential == Approx(energy).epsilon(round_off));
    CHECK(e.dissipation == Approx(dissipation).epsilon(round_off));
    CHECK(e.external == 0.0);

    // The term object runs the same loop.
    auto term = make_bond_term(f.bonds, true, true);
    ForceTorque ft_term;
    ft_term.reset(f.p.size());
    const TermEnergy e_term = term->compute(f.p, ft_term, StepContext{0.0, 1e-6});
    CHECK(e_term.potential == e.potential);
    CHECK(ft_term.force == ft.force);
    CHECK(ft_term.torque == ft.torque);
}

TEST_CASE("bond term: the storage order of the bonds changes nothing", "[bond][term]") {
    Random rng(92);
    StressedFiber f = stressed_fiber(rng);
    ForceTorque ft;
    ft.reset(f.p.size());
    const TermEnergy e = accumulate_bond_forces<true, true>(f.p, f.bonds, ft);

    Bonds reversed = f.bonds;
    std::reverse(reversed.i.begin(), reversed.i.end());
    std::reverse(reversed.j.begin(), reversed.j.end());
    std::reverse(reversed.s_0.begin(), reversed.s_0.end());
    std::reverse(reversed.shape_of.begin(), reversed.shape_of.end());
    std::reverse(reversed.kind.begin(), reversed.kind.end());
    ForceTorque ft_r;
    ft_r.reset(f.p.size());
    const TermEnergy e_r = accumulate_bond_forces<true, true>(f.p, reversed, ft_r);

    const double F = max_norm(ft.force), T = max_norm(ft.torque);
    for (std::size_t k = 0; k < f.p.size(); ++k) {
        CHECK((ft_r.force[k] - ft.force[k]).norm() <= round_off * F);
        CHECK((ft_r.torque[k] - ft.torque[k]).norm() <= round_off * T);
    }
    CHECK(e_r.potential == Approx(e.potential).epsilon(round_off));
    CHECK(e_r.dissipation == Approx(e.dissipation).epsilon(round_off));
}

TEST_CASE("bond term: a rigid motion of a stressed fiber rotates every force and torque",
          "[bond][term][objectivity]") {
    Random rng(93);
    for (int trial = 0; trial < 10; ++trial) {
        StressedFiber f = stressed_fiber(rng);
        ForceTorque ft;
        ft.reset(f.p.size());
        const TermEnergy e = accumulate_bond_forces<true, true>(f.p, f.bonds, ft);

        // x -> Q x + c, q -> Q q, v -> Q v, omega -> Q omega; the rest state is body-fixed.
        const Quat Q = rng.rotation();
        const Vec3 c = rng.vector(1e-3);
        Particles moved = f.p;
        for (std::size_t k = 0; k < moved.size(); ++k) {
            moved.position[k] = Q * f.p.position[k] + c;
            moved.orientation[k] = (Q * f.p.orientation[k]).normalized();
            moved.velocity[k] = Q * f.p.velocity[k];
            moved.angular_velocity[k] = Q * f.p.angular_velocity[k];
        }
        ForceTorque ft_q;
        ft_q.reset(moved.size());
        const TermEnergy e_q = accumulate_bond_forces<true, true>(moved, f.bonds, ft_q);

        // Round-off relative to the largest force and torque of the fiber.
        const double F = max_norm(ft.force), T = max_norm(ft.torque);
        INFO("trial " << trial);
        for (std::size_t k = 0; k < f.p.size(); ++k) {
            CHECK((ft_q.force[k] - Q * ft.force[k]).norm() <= 1e-12 * F);
            CHECK((ft_q.torque[k] - Q * ft.torque[k]).norm() <= 1e-12 * T);
        }
        CHECK(e_q.potential == Approx(e.potential).epsilon(1e-12));
        CHECK(e_q.dissipation == Approx(e.dissipation).epsilon(1e-12));
        CHECK(f.bonds.count_intact() == f.bonds.size());
    }
}

TEST_CASE("bond term: a bond pulled beyond s_max breaks for good and exerts nothing",
          "[bond][term][breakage]") {
    Particles p = chain({Vec3::Zero(), Vec3(1.0e-3, 0.0, 0.0)}, 0.5e-3, 1000.0);
    Bonds bonds;
    REQUIRE_FALSE(create_fiber_bonds(p, materials, {0, 2, false, 1.2e-3, true}, bonds));
    ForceTorque ft;

    // Inside s_max: intact, pulling the spheres together.
    p.position[1] = Vec3(1.19e-3, 0.0, 0.0);
    ft.reset(p.size());
    accumulate_bond_forces<true, true>(p, bonds, ft);
    CHECK(bonds.intact[0] == 1);
    CHECK(ft.force[1].x() == Approx(-bonds.stiffness(0).k_n * 0.19e-3).epsilon(1e-10));

    // Beyond s_max: broken, no force.
    p.position[1] = Vec3(1.21e-3, 0.0, 0.0);
    ft.reset(p.size());
    const TermEnergy e = accumulate_bond_forces<true, true>(p, bonds, ft);
    CHECK(bonds.intact[0] == 0);
    CHECK(bonds.count_intact() == 0);
    CHECK(ft.force[0] == Vec3::Zero());
    CHECK(ft.force[1] == Vec3::Zero());
    CHECK(ft.torque[0] == Vec3::Zero());
    CHECK(ft.torque[1] == Vec3::Zero());
    CHECK(e.potential == 0.0);
    // The energy it stored where it broke is released: 1/2 k_n (s - s_0)^2 (no shear or bend).
    CHECK(e.released == Approx(0.5 * bonds.stiffness(0).k_n * 0.21e-3 * 0.21e-3).epsilon(1e-10));

    // Back inside: a broken bond stays broken.
    p.position[1] = Vec3(1.0e-3, 0.0, 0.0);
    ft.reset(p.size());
    CHECK(accumulate_bond_forces<true, true>(p, bonds, ft).released == 0.0);
    CHECK(bonds.intact[0] == 0);
    CHECK(ft.force[1] == Vec3::Zero());
    CHECK(observe_bonds(p, bonds, true).bond.empty());
}

TEST_CASE("bond term: observed bond quantities are those of evaluate", "[bond][term][output]") {
    Particles p =
        chain({Vec3::Zero(), Vec3(1.0e-3, 0.0, 0.0), Vec3(2.0e-3, 0.0, 0.0)}, 0.5e-3, 1000.0);
    Bonds bonds;
    REQUIRE_FALSE(create_fiber_bonds(p, materials, {0, 3, false, 1.5e-3, true}, bonds));
    p.position[2] = Vec3(2.01e-3, 0.0, 0.0);  // bond 1 stretched by 1 %
    const BondObservables o = observe_bonds(p, bonds, true);
    REQUIRE(o.bond.size() == 2);
    CHECK(o.strain[0] == Approx(0.0).margin(1e-14));
    CHECK(o.strain[1] == Approx(0.01).epsilon(1e-10));
    CHECK(o.normal_force[1] == Approx(-bonds.stiffness(1).k_n * 0.01e-3).epsilon(1e-10));
    CHECK(o.energy[1] == Approx(0.5 * bonds.stiffness(1).k_n * 1e-10).epsilon(1e-8));
}

namespace {

/// 100 straight fibers of 30 spheres along x, stacked in y in a shuffled order; then cross-links
/// between fibers that lie side by side, added after all the chain bonds (so out of sphere
/// order, and between spheres far apart in index), every seventh of them pulled beyond s_max
/// (it breaks). Moved and turned at random.
struct Network {
    Particles p;
    Bonds bonds;
};

Network network(Random& rng) {
    Network n;
    constexpr int fibers = 100, spheres = 30;
    const double s_0 = 1.0e-3;
    std::vector<int> slot(fibers);
    for (int f = 0; f < fibers; ++f) slot[f] = f;
    for (int f = fibers - 1; f > 0; --f)
        std::swap(slot[f], slot[static_cast<int>(rng.uniform(0.0, f + 0.999))]);
    const FiberMaterial fm = material_a;
    for (int f = 0; f < fibers; ++f) {
        const std::size_t first = n.p.size();
        for (int k = 0; k < spheres; ++k)
            n.p.add(Vec3(k * s_0, slot[f] * s_0, 0.0), 0.45e-3, 1000.0, f, 0);
        REQUIRE_FALSE(
            create_fiber_bonds(n.p, {fm}, {first, spheres, false, 1.2 * s_0, false}, n.bonds));
    }
    std::vector<int> fiber_at(fibers);
    for (int f = 0; f < fibers; ++f) fiber_at[slot[f]] = f;
    int links = 0;
    for (int y = 0; y + 1 < fibers; ++y)
        for (int k = 0; k < spheres; k += 3) {
            const auto a = static_cast<std::int32_t>(fiber_at[y] * spheres + k);
            const auto b = static_cast<std::int32_t>(fiber_at[y + 1] * spheres + k);
            n.bonds.add(a, b, n.bonds.rest(0), n.bonds.coeff(0), false);
            if (++links % 7 == 0) n.p.position[b] += Vec3(0.0, 0.25 * s_0, 0.0);  // beyond s_max
        }
    jostle(n.p, rng, 0.02e-3, 0.1, 0.05, 50.0);
    return n;
}

}  // namespace

TEST_CASE("bond term: threads change no bit, bonds across ranges and out of sphere order too",
          "[bond][term][threads]") {
    const int before = thread_count();
    Random rng(17);
    const Network start = network(rng);
    const std::size_t n = start.p.size();
    REQUIRE(n >= default_grain);  // a real team from two threads on

    // The schedule: range t gets exactly the groups with a bond that touches its spheres.
    for (std::size_t team = 1; team <= 4; ++team) {
        const BondSchedule s = BondSchedule::of(start.bonds, n, team);
        REQUIRE(s.runs.size() == team);
        for (std::size_t t = 0; t < team; ++t) {
            const auto [first, last, index, count] = range_of(n, t, team);
            const auto in = [&](std::int32_t x) {
                return static_cast<std::size_t>(x) >= first && static_cast<std::size_t>(x) < last;
            };
            constexpr std::size_t group = BondSchedule::group;
            std::vector<bool> want((start.bonds.size() + group - 1) / group, false),
                got(want.size(), false);
            for (std::size_t b = 0; b < start.bonds.size(); ++b)
                if (in(start.bonds.i[b]) || in(start.bonds.j[b])) want[b / group] = true;
            std::uint32_t end = 0;
            for (const auto& [g0, g1] : s.runs[t]) {
                CHECK(g0 >= end);  // ascending and disjoint
                CHECK(g1 > g0);
                end = g1;
                for (std::uint32_t g = g0; g < g1; ++g) got[g] = true;
            }
            CHECK(got == want);
        }
    }

    // Forces, torques, energies and breaks: the same bits on 1 to 4 threads.
    struct Result {
        ForceTorque ft;
        TermEnergy e;
        std::vector<std::uint8_t> intact;
    };
    std::vector<Result> results;
    std::size_t across = 0;  // bonds whose spheres lie in the two threads' ranges, for 2
    const std::size_t half = range_of(n, 0, 2).end;
    for (std::size_t b = 0; b < start.bonds.size(); ++b)
        across += (static_cast<std::size_t>(start.bonds.i[b]) < half) !=
                  (static_cast<std::size_t>(start.bonds.j[b]) < half);
    for (const int threads : {1, 2, 3, 4}) {
        set_thread_count(threads);
        Network net = start;
        Result r;
        r.ft.reset(n);
        r.e = accumulate_bond_forces<true, true>(net.p, net.bonds, r.ft);
        r.intact = net.bonds.intact;
        CHECK(net.bonds.broken == net.bonds.size() - net.bonds.count_intact());
        results.push_back(std::move(r));
    }
    set_thread_count(before);
    const std::size_t broken =
        start.bonds.size() -
        static_cast<std::size_t>(std::count(results[0].intact.begin(), results[0].intact.end(), 1));
    std::cout << "[measured] " << start.bonds.size() << " bonds on " << n << " spheres, " << across
              << " across the 2-thread ranges, " << broken << " broken\n";
    CHECK(across > 30);
    CHECK(broken > 10);
    for (std::size_t k = 1; k < results.size(); ++k) {
        CHECK(results[k].ft.force == results[0].ft.force);
        CHECK(results[k].ft.torque == results[0].ft.torque);
        CHECK(results[k].e.potential == results[0].e.potential);
        CHECK(results[k].e.dissipation == results[0].e.dissipation);
        CHECK(results[k].intact == results[0].intact);
    }
    // And the total is Newton's third law: the bonds' forces cancel (to round-off).
    Vec3 sum = Vec3::Zero();
    double scale = 0.0;
    for (const Vec3& f : results[0].ft.force) {
        sum += f;
        scale = std::max(scale, f.norm());
    }
    CHECK(sum.norm() <= 1e-10 * scale);
}
