// The time loop on threads (Simulation::step, lib/parallel.hpp): every thread count and every
// split of the spheres between the threads makes the same additions in the same order, while
// bonds break, the neighbour list is rebuilt and spheres hit each other and the floor.

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/contact/sphere_contact_term.hpp"
#include "lib/force/gravity.hpp"
#include "lib/force/viscous_damping.hpp"
#include "lib/parallel.hpp"
#include "lib/simulation.hpp"
#include "lib/wall/plane_wall.hpp"
#include "tests/lib/falling_pile.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;

namespace {

constexpr double r = 0.5e-3, s_0 = 1.0e-3;  // [m]

/// The falling pile (tests/lib/falling_pile.hpp): about a quarter of its bonds break.
using Pile = test::FallingPile;

struct Outcome {
    Particles p;
    std::size_t broken = 0, most_contacts = 0, most_wall_contacts = 0, builds = 0;
    double total_energy = 0.0;
    std::size_t split_moves = 0;
};

/// A term that adds no force and keeps thread 1 busy for 200 us in each step.
class SlowThread final : public ForceTerm {
  public:
    std::string name() const override { return "slow thread"; }
    std::string describe() const override { return "adds no force"; }
    std::vector<TimeStepLimit> time_step_limits(const Particles&) const override { return {}; }
    TermEnergy compute(const Particles& p, ForceTorque&, const StepContext&) override {
        parallel_ranges(p.size(), [](const Range& r) {
            if (r.index != 1) return;
            const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
            while (std::chrono::steady_clock::now() < until) {
            }
        });
        return {};
    }
};

/// Restores the thread count a test found.
struct KeepThreadCount {
    int before = thread_count();
    ~KeepThreadCount() { set_thread_count(before); }
};

/// contacts_last: the floor before the contacts (as fiberdem run orders them); otherwise the
/// contacts' second loop (the forces left for later ranges) comes before the floor.
/// slow_thread: thread 1 works 200 us more in every loop, so that the run's balancing
/// (every 100 steps) moves the split towards thread 0.
Outcome run(int threads, bool contacts_last = true, bool slow_thread = false) {
    set_thread_count(threads);
    Pile pile;
    const ContactMaterial m{1e7, 0.3, 0.5, 0.5};
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(make_bond_term(pile.bonds, true, true));
    terms.push_back(std::make_unique<GravityTerm>(Vec3(0.0, 0.0, -9.81)));
    auto contact_term = std::make_unique<SphereContactTerm>(std::vector<ContactMaterial>{m},
                                                            &pile.bonds, 0.2e-3, 1.0);
    auto* contacts = contact_term.get();
    auto floor_term = std::make_unique<PlaneWallTerm>(
        std::vector<PlaneWall>{PlaneWall{Vec3::Zero(), Vec3(0.0, 0.0, 1.0), m}},
        std::vector<ContactMaterial>{m}, 1.0);
    auto* floor = floor_term.get();
    if (contacts_last) {
        terms.push_back(std::move(floor_term));
        terms.push_back(std::move(contact_term));
    } else {
        terms.push_back(std::move(contact_term));
        terms.push_back(std::move(floor_term));
    }
    if (slow_thread) terms.push_back(std::make_unique<SlowThread>());
    Outcome o;
    Simulation sim(pile.p, std::move(terms), 1e-6, 0.0);
    for (int s = 0; s < 400; ++s) {
        sim.step();
        o.most_contacts = std::max(o.most_contacts, contacts->contact_count());
        o.most_wall_contacts = std::max(o.most_wall_contacts, floor->wall_contacts()[0]);
    }
    REQUIRE_FALSE(sim.divergence());
    o.p = pile.p;
    o.broken = pile.bonds.broken;
    o.builds = contacts->neighbor_list().builds();
    o.total_energy = sim.energy().total();
    o.split_moves = sim.profile().cut_moves;
    return o;
}

}  // namespace

TEST_CASE("simulation: every thread count and split gives the same bits", "[simulation][threads]") {
    KeepThreadCount keep;
    std::vector<Outcome> runs;
    for (const int threads : {1, 2, 3}) runs.push_back(run(threads));
    // Thread 1 slower: the split moves during the run, the bits do not.
    runs.push_back(run(2, true, true));
    // The contacts before the floor: other sums, the same on 1 and 2 threads.
    const Outcome c1 = run(1, false), c2 = run(2, false);
    CHECK(c2.p.position == c1.p.position);
    CHECK(c2.p.velocity == c1.p.velocity);
    CHECK(c2.total_energy == c1.total_energy);
    const Outcome& a = runs[0];
    std::cout << "[measured] 1,200 spheres, 400 steps: " << a.broken << " bonds broken, up to "
              << a.most_contacts << " contacts and " << a.most_wall_contacts << " floor contacts, "
              << a.builds << " list builds, the split moved " << runs[3].split_moves
              << " times with a slow thread: the same bits on 1, 2 and 3 threads\n";
    CHECK(a.broken >= 5);
    CHECK(a.most_contacts >= 20);
    CHECK(a.most_wall_contacts >= 20);
    CHECK(a.builds >= 2);
    CHECK(runs[3].split_moves >= 1);
    for (std::size_t k = 1; k < runs.size(); ++k) {
        CHECK(runs[k].broken == a.broken);
        CHECK(runs[k].builds == a.builds);
        CHECK(runs[k].p.position == a.p.position);
        CHECK(runs[k].p.velocity == a.p.velocity);
        CHECK(runs[k].p.angular_velocity == a.p.angular_velocity);
        CHECK(runs[k].total_energy == a.total_energy);
    }
}
