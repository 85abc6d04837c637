// A run's state (Simulation::export_state, DESIGN.md §9): N steps straight give the bits of k
// steps, an export, an import into a freshly built simulation and N - k more steps, on another
// thread count, while bonds break, the neighbour list is rebuilt and spheres slide on a plane
// floor and against a mesh wall with tangential history.

#include <algorithm>
#include <catch2/catch.hpp>
#include <iostream>
#include <memory>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/contact/sphere_contact_term.hpp"
#include "lib/force/gravity.hpp"
#include "lib/parallel.hpp"
#include "lib/simulation.hpp"
#include "lib/wall/mesh_wall.hpp"
#include "lib/wall/plane_wall.hpp"
#include "tests/lib/falling_pile.hpp"
#include "tests/lib/test_support.hpp"

using namespace fiberdem;

namespace {

constexpr double r = 0.5e-3, s_0 = 1.0e-3;  // [m]
constexpr double dt = 1e-6;                 // [s]

/// The falling pile (tests/lib/falling_pile.hpp), moving at 0.6 m/s towards a vertical mesh wall
/// at x = 10.1 mm.
struct Pile : test::FallingPile {
    Pile() : FallingPile(0.6) {}
};

/// A built run: the pile, its terms and the simulation over them.
struct Run {
    Pile pile;
    SphereContactTerm* contacts = nullptr;
    PlaneWallTerm* floor = nullptr;
    MeshWallTerm* side = nullptr;
    std::unique_ptr<Simulation> sim;

    /// with_mesh: the mesh wall too.
    explicit Run(bool with_mesh) {
        const ContactMaterial m{1e7, 0.3, 0.5, 0.5};
        std::vector<std::unique_ptr<ForceTerm>> terms;
        terms.push_back(make_bond_term(pile.bonds, true, true));
        terms.push_back(std::make_unique<GravityTerm>(Vec3(0.0, 0.0, -9.81)));
        auto floor_term = std::make_unique<PlaneWallTerm>(
            std::vector<PlaneWall>{PlaneWall{Vec3::Zero(), Vec3(0.0, 0.0, 1.0), m}},
            std::vector<ContactMaterial>{m}, 1.0);
        floor = floor_term.get();
        terms.push_back(std::move(floor_term));
        if (with_mesh) {
            // The plane x = 10.1 mm as two triangles, wound so that the normal is -x.
            const double x = 10.1e-3, h = 20e-3;
            TriangleMesh mesh{{Vec3(x, -h, -h), Vec3(x, h, -h), Vec3(x, h, h), Vec3(x, -h, h)},
                              {{0, 2, 1}, {0, 3, 2}}};
            REQUIRE(triangle_normal(mesh, 0).isApprox(Vec3(-1.0, 0.0, 0.0)));
            auto side_term =
                std::make_unique<MeshWallTerm>(std::vector<MeshWall>{MeshWall{std::move(mesh), m}},
                                               std::vector<ContactMaterial>{m}, 1.0);
            side = side_term.get();
            terms.push_back(std::move(side_term));
        }
        auto contact_term = std::make_unique<SphereContactTerm>(std::vector<ContactMaterial>{m},
                                                                &pile.bonds, 0.2e-3, 1.0);
        contacts = contact_term.get();
        terms.push_back(std::move(contact_term));
        sim = std::make_unique<Simulation>(pile.p, std::move(terms), dt, 0.0);
    }

    /// Steps up to step `last`.
    void run_to(std::size_t last) {
        while (sim->steps() < last) sim->step();
        REQUIRE_FALSE(sim->divergence());
    }
};

/// Restores the thread count a test found.
struct KeepThreadCount {
    int before = thread_count();
    ~KeepThreadCount() { set_thread_count(before); }
};

/// Whether two archives hold the same arrays with the same bytes; names the first that differs.
bool same_bits(const StateArchive& a, const StateArchive& b) {
    if (a.entries().size() != b.entries().size()) return false;
    for (const auto& [name, e] : a.entries()) {
        const auto it = b.entries().find(name);
        if (it == b.entries().end() || it->second.element_size != e.element_size ||
            it->second.bytes != e.bytes) {
            UNSCOPED_INFO("state array " << name << " differs");
            return false;
        }
    }
    return true;
}

/// Whether any of the Vec3 of an archive's array is nonzero.
bool any_nonzero(const StateArchive& a, const std::string& name) {
    for (const Vec3& v : a.get<Vec3>(name))
        if (v != Vec3::Zero()) return true;
    return false;
}

}  // namespace

TEST_CASE(
    "simulation state: k steps, export, import into a new run, N - k steps give the bits "
    "of N steps",
    "[simulation][state]") {
    KeepThreadCount keep;
    constexpr std::size_t k = 250, N = 600;
    for (const bool with_mesh : {true, false}) {
        INFO("mesh wall: " << with_mesh);
        set_thread_count(1);
        Run straight(with_mesh);
        straight.run_to(k);
        const StateArchive at_k = straight.sim->export_state();
        const std::size_t broken_at_k = straight.pile.bonds.broken;
        const std::size_t builds_at_k = straight.contacts->neighbor_list().builds();
        straight.run_to(N);
        const StateArchive at_n = straight.sim->export_state();

        // The state at k holds contact histories of every kind, and more happens after it.
        const std::string contact_term = with_mesh ? "term.4." : "term.3.";  // the last term
        CHECK(any_nonzero(at_k, contact_term + "history"));
        CHECK(any_nonzero(at_k, "term.2.0.history"));                 // the floor
        if (with_mesh) CHECK(any_nonzero(at_k, "term.3.0.history"));  // the mesh wall
        CHECK(straight.pile.bonds.broken > broken_at_k);
        CHECK(straight.contacts->neighbor_list().builds() > builds_at_k);

        // The rest of the run on two threads, from a run built anew.
        set_thread_count(2);
        Run resumed(with_mesh);
        resumed.sim->import_state(at_k);
        CHECK(resumed.sim->steps() == k);
        CHECK(same_bits(resumed.sim->export_state(), at_k));
        resumed.run_to(N);
        CHECK(same_bits(resumed.sim->export_state(), at_n));
        CHECK(resumed.pile.p.position == straight.pile.p.position);
        CHECK(resumed.pile.bonds.broken == straight.pile.bonds.broken);
        CHECK(resumed.sim->energy().total() == straight.sim->energy().total());
        std::cout << "[measured] 1,200 spheres" << (with_mesh ? ", plane and mesh walls" : "")
                  << ": " << N << " steps on 1 thread = " << k << " steps, export, import, "
                  << N - k << " steps on 2 threads, bit for bit in every state array ("
                  << straight.pile.bonds.broken - broken_at_k << " bonds broke and "
                  << straight.contacts->neighbor_list().builds() - builds_at_k
                  << " list builds after the export)\n";
    }
}

TEST_CASE("simulation state: an archive of another run is refused, naming the array",
          "[simulation][state]") {
    Run a(false);
    a.run_to(10);
    StateArchive state = a.sim->export_state();
    Run b(true);  // another pipeline: the mesh wall's term
    CHECK_THROWS_WITH(b.sim->import_state(state), Catch::Contains("simulation.terms"));
    Run c(false);
    state.put("particles.velocity", std::vector<Vec3>(7, Vec3::Zero()));
    CHECK_THROWS_WITH(c.sim->import_state(state),
                      Catch::Contains("particles.velocity") && Catch::Contains("expected 1200"));
    CHECK_THROWS_AS(a.sim->export_state().get<float>("simulation.steps"), StateError);
}
