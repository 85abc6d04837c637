// One thread team per step (Simulation::step, TeamForceTerm): running every term and the kick in
// one team (and the next step's drift after it) makes the same additions in the same order as
// evaluating the terms one by one, on any number of threads, while bonds break, the neighbour
// list is rebuilt and spheres hit each other and the floor.

#include <algorithm>
#include <catch2/catch.hpp>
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
};

/// A term that reads any sphere and tells no more (TeamForceTerm's defaults).
class NoTeamReads final : public TeamForceTerm {
  public:
    std::string name() const override { return "nothing"; }
    std::string describe() const override { return "adds no force"; }
    std::vector<TimeStepLimit> time_step_limits(const Particles&) const override { return {}; }
    void prepare(const Particles&, const StepContext&) override {}
    void compute_team(const Particles&, ForceTorque&, const StepContext&, const Team&) override {}
    TermEnergy finish() override { return {}; }
};

/// Restores the thread count a test found.
struct KeepThreadCount {
    int before = thread_count();
    ~KeepThreadCount() { set_thread_count(before); }
};

/// term_by_term: a term that is no TeamForceTerm joins, so the terms run one by one. fused:
/// every step but the last runs the next one's drift in its team (Simulation::step(true)).
/// contacts_last: the floor before the contacts (as fiberdem run orders them), so that a
/// thread kicks the blocks no other thread reads before the contacts' barrier; otherwise the
/// contacts' barrier comes before the floor.
/// cut: the team's first cut (set_team_cut; the run's balancing moves it every 100 steps).
Outcome run(int threads, bool term_by_term, bool fused = false, bool contacts_last = true,
            std::vector<std::size_t> cut = {}) {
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
    if (term_by_term) terms.push_back(std::make_unique<test::NoForceTerm>());
    Outcome o;
    set_team_cut(block_count(pile.p.size()), cut);
    Simulation sim(pile.p, std::move(terms), 1e-6, 0.0);
    for (int s = 0; s < 400; ++s) {
        sim.step(fused && s + 1 < 400);
        o.most_contacts = std::max(o.most_contacts, contacts->contact_count());
        o.most_wall_contacts = std::max(o.most_wall_contacts, floor->wall_contacts()[0]);
    }
    REQUIRE_FALSE(sim.divergence());
    o.p = pile.p;
    o.broken = pile.bonds.broken;
    o.builds = contacts->neighbor_list().builds();
    o.total_energy = sim.energy().total();
    return o;
}

}  // namespace

TEST_CASE("simulation: one thread team per step gives the bits of term-by-term evaluation",
          "[simulation][threads]") {
    KeepThreadCount keep;
    std::vector<Outcome> runs;
    for (const int threads : {1, 2, 3}) runs.push_back(run(threads, false));
    runs.push_back(run(2, true));
    runs.push_back(run(1, false, true));
    runs.push_back(run(2, false, true));
    // Thread 0 with one block, thread 1 with the others: any cut gives the same bits.
    runs.push_back(run(2, false, true, true, {0, 1, block_count(Pile().p.size())}));
    // The contacts before the floor: other sums, the same on 1 and 2 threads.
    const Outcome c1 = run(1, false, true, false), c2 = run(2, false, true, false);
    CHECK(c2.p.position == c1.p.position);
    CHECK(c2.p.velocity == c1.p.velocity);
    CHECK(c2.total_energy == c1.total_energy);
    const Outcome& a = runs[0];
    std::cout << "[measured] 1,200 spheres, 400 steps: " << a.broken << " bonds broken, up to "
              << a.most_contacts << " contacts and " << a.most_wall_contacts << " floor contacts, "
              << a.builds
              << " list builds: the same bits in one team on 1, 2 and 3 threads, term by term, and"
              << " with the drift in the previous step's team on 1 and 2 threads"
              << "\n";
    CHECK(a.broken >= 5);
    CHECK(a.most_contacts >= 20);
    CHECK(a.most_wall_contacts >= 20);
    CHECK(a.builds >= 2);
    for (std::size_t k = 1; k < runs.size(); ++k) {
        CHECK(runs[k].broken == a.broken);
        // The stale check sees every drift. Term by term (k = 3) the contacts see a bond that
        // broke in the same evaluation, and may rebuild a step earlier than in a team.
        if (k != 3) CHECK(runs[k].builds == a.builds);
        CHECK(runs[k].p.position == a.p.position);
        CHECK(runs[k].p.velocity == a.p.velocity);
        CHECK(runs[k].p.angular_velocity == a.p.angular_velocity);
        CHECK(runs[k].total_energy == a.total_energy);
    }
}

TEST_CASE("simulation: a thread kicks before the barrier only blocks no other thread reads",
          "[simulation][threads]") {
    // 3 blocks of B = parallel_block spheres, on 2 threads: thread 0 has blocks 0 and 1,
    // thread 1 block 2 (team_blocks). Spheres 2 mm apart on a line, none touching, but for
    // three pairs moved next to each other: 10 with 2B + 76 (threads 0 and 1), B + 88 with
    // B + 188 (both thread 0), 2B + 6 with 2B + 176 (both thread 1).
    constexpr int B = static_cast<int>(parallel_block);
    static_assert(B > 188, "the pairs of thread 0 lie in block 1");
    const std::size_t n = 3 * parallel_block;
    Particles p;
    for (std::size_t k = 0; k < n; ++k)
        p.add(Vec3(2e-3 * static_cast<double>(k), 0.0, 0.0), r, 1000.0, 0, 0);
    for (const auto& [i, j] :
         {std::pair<int, int>{10, 2 * B + 76}, {B + 88, B + 188}, {2 * B + 6, 2 * B + 176}})
        p.position[static_cast<std::size_t>(j)] =
            p.position[static_cast<std::size_t>(i)] + Vec3(0.0, 0.0, 1.5 * r);
    const StepContext ctx{0.0, 1e-6};
    const ContactMaterial m{1e7, 0.3, 0.5, 0.5};
    KeepThreadCount keep;
    set_thread_count(2);
    const auto held_by = [&](const TeamForceTerm& term) {
        std::vector<std::uint8_t> held(3, 0);
        term.hold_blocks(2, held);
        return held;
    };
    using Held = std::vector<std::uint8_t>;

    GravityTerm gravity(Vec3(0.0, 0.0, -9.81));
    gravity.prepare(p, ctx);
    CHECK(held_by(gravity) == Held{0, 0, 0});

    // The contacts: thread 0's row 10 reads sphere 2B + 76 (block 2) and leaves its force for
    // thread 1.
    SphereContactTerm contacts({m}, nullptr, 0.1e-3, 1.0);
    contacts.prepare(p, ctx);
    REQUIRE(contacts.neighbor_list().pair_count() == 3);
    CHECK(held_by(contacts) == Held{0, 0, 1});

    // Bonds along one chain 0 - 1 - ... - (n - 1), in groups of 8: thread 0's group of bonds
    // 2B - 8 ... 2B - 1 reads sphere 2B (block 2), and thread 1 evaluates that group too, which
    // reads spheres 2B - 8 ... 2B - 1 (block 1).
    Bonds bonds;
    for (std::size_t k = 0; k + 1 < n; ++k) {
        bonds.i.push_back(static_cast<std::int32_t>(k));
        bonds.j.push_back(static_cast<std::int32_t>(k + 1));
        bonds.shape_of.push_back(0);
        bonds.s_0.push_back(1e-3);
        bonds.kind.push_back(0);
        bonds.intact.push_back(1);
    }
    bonds.shapes.resize(1);
    bonds.kinds.resize(1);
    auto bond_term = make_bond_term(bonds, true, true);
    TeamForceTerm* b = bond_term->team_term();
    REQUIRE(b != nullptr);
    b->prepare(p, ctx);
    CHECK(held_by(*b) == Held{0, 1, 1});

    // A term that reads any sphere and says nothing more holds every block.
    NoTeamReads any;
    any.prepare(p, ctx);
    CHECK(held_by(any) == Held{1, 1, 1});
}
