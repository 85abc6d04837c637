// Regression files of the force terms (STYLE.md §7.7): for every term a few configurations with
// each sphere's force and torque and the term's energy to 17 significant digits, in
// tests/reference/<term>.txt, compared here within a stated relative tolerance; and a check
// that every term app/build_model.cpp can build has its file. These catch change, not error:
// the physics is asserted by the other tests of each term.
//
// Regenerate (after a change whose effect on the numbers is understood):
//     FIBERDEM_REGENERATE=1 build/tests/lib/lib_tests "[regression]"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/contact/sphere_contact_term.hpp"
#include "lib/force/gravity.hpp"
#include "lib/force/viscous_damping.hpp"
#include "lib/wall/mesh_wall.hpp"
#include "lib/wall/plane_wall.hpp"
#include "tests/lib/term_checks.hpp"
#include "tests/lib/test_support.hpp"
#include "tests/lib/wall/mesh_support.hpp"

using namespace fiberdem;
using namespace fiberdem::test;

namespace {

namespace fs = std::filesystem;

// Forces, torques and the potential and external energies: relative to the configuration's
// largest value of each. 1e-12 leaves room for the last bits that a reordered or fused sum, or
// another CPU's vector path (lib/cpu_dispatch.hpp), changes, about 1e-15 of these; a change of
// the physics changes far more.
constexpr double tolerance = 1e-12;
// Dissipation and wall work: a contact's tangential dissipation is a difference of two spring
// energies over dt, which loses about three digits to cancellation.
constexpr double power_tolerance = 1e-9;
constexpr double dt = 1.0e-6;  // [s]

const fs::path reference_dir = fs::path(FIBERDEM_SOURCE_DIR) / "tests" / "reference";
const char* const regenerate_command =
    "FIBERDEM_REGENERATE=1 build/tests/lib/lib_tests \"[regression]\"";

/// One configuration's result.
struct Record {
    std::string name;
    std::vector<Vec3> force, torque;
    TermEnergy energy;
};

// --- the configurations ---------------------------------------------------------------------

// The spheres moved by v dt, then evaluated again: terms with a history see it built.
Record two_steps(const std::string& name, ForceTerm& term, Particles p) {
    evaluate(term, p, dt);
    for (std::size_t k = 0; k < p.size(); ++k) p.position[k] += dt * p.velocity[k];
    const Evaluation e = evaluate(term, p, dt, dt);
    return Record{name, e.ft.force, e.ft.torque, e.energy};
}

void jostle(Particles& p, Random& rng, double dx, double turn, double v, double w) {
    for (std::size_t k = 0; k < p.size(); ++k) {
        p.position[k] += rng.vector(dx);
        p.orientation[k] = turned(rng.vector(turn), p.orientation[k]);
        p.velocity[k] = rng.vector(v);
        p.angular_velocity[k] = rng.vector(w);
    }
}

Particles random_spheres(Random& rng, int n) {
    Particles p;
    for (int k = 0; k < n; ++k) {
        p.add(rng.vector(0.05), rng.uniform(0.5e-3, 1.0e-3), rng.uniform(1000.0, 3000.0), k, 0);
        p.velocity[k] = rng.vector(0.5);
        p.angular_velocity[k] = rng.vector(500.0);
    }
    return p;
}

const std::vector<ContactMaterial> sphere_materials{{1.0e7, 0.3, 0.5, 0.3}, {3.0e7, 0.4, 0.7, 0.5}};

std::vector<Record> bond_records() {
    std::vector<Record> out;
    const std::vector<FiberMaterial> materials{material_a, material_b};
    for (const bool bending : {true, false})
        for (const bool damping : {true, false})
            for (const std::uint64_t seed : {1u, 2u}) {
                Random rng(seed);
                // A helix bonded as inserted (keep_original_shape on), deformed and moving.
                Particles p = chain(helix(12, 2.0e-3, 0.5, 0.4e-3, Vec3(0.3e-3, -0.2e-3, 0.1e-3)),
                                    0.5e-3, 1000.0);
                for (std::size_t k = 0; k < p.size(); ++k) {
                    p.orientation[k] = rng.rotation();
                    p.material[k] = static_cast<std::int32_t>(k % 2);
                }
                Bonds bonds;
                REQUIRE_FALSE(
                    create_fiber_bonds(p, materials, {0, p.size(), false, 1.5e-3, true}, bonds));
                jostle(p, rng, 0.03e-3, 0.2, 0.05, 100.0);
                auto term = make_bond_term(bonds, bending, damping);
                out.push_back(two_steps(std::string("bending ") + (bending ? "on" : "off") +
                                            ", damping " + (damping ? "on" : "off") +
                                            ", helix seed " + std::to_string(seed),
                                        *term, p));
            }
    return out;
}

std::vector<Record> sphere_contact_records() {
    std::vector<Record> out;
    for (const std::uint64_t seed : {1u, 2u}) {
        Random rng(seed);
        // 27 spheres on a lattice closer than their diameters, moving and spinning.
        Particles p;
        for (int k = 0; k < 27; ++k) {
            const Vec3 x = 1.95e-3 * Vec3(k % 3, (k / 3) % 3, k / 9) + rng.vector(0.05e-3);
            p.add(x, rng.uniform(0.9e-3, 1.1e-3), k % 3 == 0 ? 2500.0 : 1200.0, k, k % 2);
            p.velocity[k] = rng.vector(0.3);
            p.angular_velocity[k] = rng.vector(300.0);
        }
        SphereContactTerm term(sphere_materials, nullptr, 0.3e-3, 1.0);
        out.push_back(two_steps("27-sphere cluster, seed " + std::to_string(seed), term, p));
    }
    return out;
}

// Spheres near a tilted plane and a rectangle (face, edge and corner contacts).
Particles near_planes(Random& rng, const Vec3& n, const Vec3& u) {
    Particles p;
    const Vec3 v = n.cross(u);
    for (int k = 0; k < 24; ++k) {
        // Half at the plane through the origin, half at the rectangle's centre.
        const Vec3 plane = Vec3(-0.01, 0.0, 0.0) - Vec3(-0.01, 0.0, 0.0).dot(n) * n;
        const Vec3 base = k < 12 ? plane : Vec3(0.01, 0.0, 0.0);
        const Vec3 x = base + rng.uniform(-2.5e-3, 2.5e-3) * u + rng.uniform(-1.5e-3, 1.5e-3) * v +
                       rng.uniform(0.97, 1.01) * 1.0e-3 * n;
        p.add(x, 1.0e-3, 2500.0, k, k % 2);
        p.velocity[k] = rng.vector(0.2);
        p.angular_velocity[k] = rng.vector(200.0);
    }
    return p;
}

std::vector<Record> plane_wall_records() {
    std::vector<Record> out;
    const Vec3 n = Vec3(0.3, -0.4, 1.0).normalized(), u = n.unitOrthogonal();
    const ContactMaterial wall{2.0e7, 0.25, 0.6, 0.4};
    for (const bool moving : {false, true}) {
        Random rng(moving ? 2 : 1);
        const WallMotion motion =
            moving ? WallMotion{Vec3(0.0, 0.1, -0.05), Vec3(0.0, 0.0, 2.0), Vec3::Zero()}
                   : WallMotion{};
        PlaneWallTerm term(
            {PlaneWall{Vec3::Zero(), n, wall, motion},
             rectangle_wall(Vec3(0.01, 0.0, 0.0), n, u, 2.0e-3, 1.0e-3, wall, motion)},
            sphere_materials, 1.0);
        out.push_back(
            two_steps(std::string("plane and rectangle, ") + (moving ? "moving" : "fixed"), term,
                      near_planes(rng, n, u)));
    }
    return out;
}

std::vector<Record> mesh_wall_records() {
    std::vector<Record> out;
    const ContactMaterial wall{2.0e7, 0.25, 0.6, 0.4};
    for (const bool moving : {false, true}) {
        Random rng(moving ? 2 : 1);
        const WallMotion motion =
            moving ? WallMotion{Vec3(0.01, 0.0, 0.0), Vec3(0.0, 0.5, 1.0), Vec3::Constant(5e-3)}
                   : WallMotion{};
        std::vector<MeshWall> walls{
            MeshWall{box_mesh(Vec3::Zero(), Vec3::Constant(10e-3), false), wall, motion},
            MeshWall{box_mesh(Vec3::Constant(3e-3), Vec3::Constant(7e-3), true), wall, motion}};
        // Spheres at the container's floor, edges and corner and the obstacle's faces, edges
        // and corner, each jittered.
        const double d = 0.98e-3;
        const std::vector<Vec3> at{Vec3(1.7e-3, 8.1e-3, d),
                                   Vec3(1.7e-3, d, d),
                                   Vec3(d, d, d),
                                   Vec3(4.3e-3, 5.6e-3, 7e-3 + d),
                                   Vec3(5e-3, 5e-3, 7e-3 + d),
                                   Vec3(4.3e-3, 7e-3, 7e-3) + d * Vec3(0.0, 0.6, 0.8),
                                   Vec3::Constant(7e-3) + d * Vec3(0.5, 0.6, 0.62).normalized()};
        Particles p;
        int k = 0;
        for (int copy = 0; copy < 2; ++copy)
            for (const Vec3& x : at) {
                p.add(x + rng.vector(0.02e-3), 1.0e-3, 2500.0, k, k % 2);
                p.velocity[k] = rng.vector(0.2);
                p.angular_velocity[k] = rng.vector(200.0);
                ++k;
            }
        MeshWallTerm term(std::move(walls), sphere_materials, 1.0);
        out.push_back(two_steps(
            std::string("box container and obstacle, ") + (moving ? "moving" : "fixed"), term, p));
    }
    return out;
}

std::vector<Record> gravity_records() {
    std::vector<Record> out;
    for (const std::uint64_t seed : {1u, 2u}) {
        Random rng(seed);
        GravityTerm term(Vec3(0.5, -1.0, -9.81));
        out.push_back(two_steps("20 random spheres, seed " + std::to_string(seed), term,
                                random_spheres(rng, 20)));
    }
    return out;
}

std::vector<Record> viscous_damping_records() {
    std::vector<Record> out;
    for (const std::uint64_t seed : {1u, 2u}) {
        Random rng(seed);
        ViscousDampingTerm term(3.5);
        out.push_back(two_steps("20 random spheres, seed " + std::to_string(seed), term,
                                random_spheres(rng, 20)));
    }
    return out;
}

/// Every term with a regression file, by the file's name.
const std::vector<std::pair<std::string, std::function<std::vector<Record>()>>>& regressions() {
    static const std::vector<std::pair<std::string, std::function<std::vector<Record>()>>> r{
        {"bond", bond_records},
        {"sphere_contact", sphere_contact_records},
        {"plane_wall", plane_wall_records},
        {"mesh_wall", mesh_wall_records},
        {"gravity", gravity_records},
        {"viscous_damping", viscous_damping_records},
    };
    return r;
}

// --- the files ------------------------------------------------------------------------------

std::string number(double x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
}

std::string today_utc() {
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[16];
    std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
    return buf;
}

void write_file(const fs::path& path, const std::string& term, const std::vector<Record>& records) {
    std::ostringstream s;
    s << "# fiberdem regression reference: force term \"" << term << "\"\n"
      << "# fiberdem version: " << FIBERDEM_VERSION << "\n"
      << "# date (UTC): " << today_utc() << "\n"
      << "# tolerance: relative " << tolerance
      << " of the configuration's largest |force|, |torque|, |potential|, |external|; "
      << power_tolerance << " for dissipation and work\n"
      << "# regenerate: " << regenerate_command << "\n"
      << "# written by tests/lib/force/term_regression_test.cpp; per configuration: its name, the\n"
      << "# energy (potential [J] dissipation [W] external [J] work [W]), then per sphere k\n"
      << "# force [N] and torque [N m]: k fx fy fz tx ty tz\n";
    for (const Record& r : records) {
        s << "config " << r.name << "\n"
          << "energy " << number(r.energy.potential) << ' ' << number(r.energy.dissipation) << ' '
          << number(r.energy.external) << ' ' << number(r.energy.work) << "\n";
        for (std::size_t k = 0; k < r.force.size(); ++k) {
            s << "sphere " << k;
            for (int c = 0; c < 3; ++c) s << ' ' << number(r.force[k][c]);
            for (int c = 0; c < 3; ++c) s << ' ' << number(r.torque[k][c]);
            s << "\n";
        }
    }
    // Written whole to a temporary file, then renamed: never a half-written reference.
    const fs::path tmp = path.string() + ".tmp";
    {
        std::ofstream f(tmp);
        f << s.str();
        REQUIRE(f.good());
    }
    fs::rename(tmp, path);
}

std::vector<Record> read_file(const fs::path& path) {
    std::ifstream f(path);
    REQUIRE(f.good());
    std::vector<Record> out;
    std::string line;
    int line_no = 0;
    while (std::getline(f, line)) {
        ++line_no;
        if (line.empty() || line[0] == '#') continue;
        INFO(path.string() << " line " << line_no << ": " << line);
        std::istringstream s(line);
        std::string key;
        s >> key;
        if (key == "config") {
            out.push_back(Record{line.substr(7), {}, {}, {}});
        } else if (key == "energy") {
            REQUIRE(!out.empty());
            TermEnergy& e = out.back().energy;
            s >> e.potential >> e.dissipation >> e.external >> e.work;
            REQUIRE(!s.fail());
        } else if (key == "sphere") {
            REQUIRE(!out.empty());
            std::size_t k = 0;
            Vec3 F, T;
            s >> k >> F[0] >> F[1] >> F[2] >> T[0] >> T[1] >> T[2];
            REQUIRE(!s.fail());
            REQUIRE(k == out.back().force.size());
            out.back().force.push_back(F);
            out.back().torque.push_back(T);
        } else {
            FAIL("unknown line");
        }
    }
    return out;
}

double max_abs(std::initializer_list<double> v) {
    double m = 0.0;
    for (const double x : v) m = std::max(m, std::abs(x));
    return m;
}

void compare(const Record& now, const Record& ref) {
    INFO("configuration \"" << ref.name << "\"");
    REQUIRE(now.name == ref.name);
    REQUIRE(now.force.size() == ref.force.size());
    const double F = max_norm(ref.force), T = max_norm(ref.torque);
    for (std::size_t k = 0; k < ref.force.size(); ++k) {
        INFO("sphere " << k);
        CHECK((now.force[k] - ref.force[k]).lpNorm<Eigen::Infinity>() <= tolerance * F);
        CHECK((now.torque[k] - ref.torque[k]).lpNorm<Eigen::Infinity>() <= tolerance * T);
    }
    const double E = max_abs({ref.energy.potential, ref.energy.external});
    CHECK(std::abs(now.energy.potential - ref.energy.potential) <= tolerance * E);
    CHECK(std::abs(now.energy.external - ref.energy.external) <= tolerance * E);
    const double P = max_abs({ref.energy.dissipation, ref.energy.work});
    CHECK(std::abs(now.energy.dissipation - ref.energy.dissipation) <= power_tolerance * P);
    CHECK(std::abs(now.energy.work - ref.energy.work) <= power_tolerance * P);
}

// --- which terms exist ------------------------------------------------------------------------

/// CamelCase to snake_case: "PlaneWall" -> "plane_wall".
std::string snake(const std::string& camel) {
    std::string s;
    for (const char c : camel) {
        if (std::isupper(static_cast<unsigned char>(c)) && !s.empty()) s += '_';
        s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    return s;
}

/// The terms a model-building source creates, as file names: each `make_unique<XTerm>` gives
/// "x" (snake case), each `make_x_term(` gives "x".
std::set<std::string> terms_built_in(const std::string& source) {
    std::set<std::string> names;
    const std::regex made(R"(make_unique<(\w+)Term>)"), factory(R"(make_(\w+)_term\s*\()");
    for (auto it = std::sregex_iterator(source.begin(), source.end(), made);
         it != std::sregex_iterator(); ++it)
        names.insert(snake((*it)[1].str()));
    for (auto it = std::sregex_iterator(source.begin(), source.end(), factory);
         it != std::sregex_iterator(); ++it)
        names.insert((*it)[1].str());
    return names;
}

/// The names without a regression (a file and a generator here).
std::vector<std::string> without_regression(const std::set<std::string>& names) {
    std::vector<std::string> missing;
    for (const std::string& n : names) {
        const bool generated = std::any_of(regressions().begin(), regressions().end(),
                                           [&](const auto& r) { return r.first == n; });
        if (!generated || !fs::is_regular_file(reference_dir / (n + ".txt"))) missing.push_back(n);
    }
    return missing;
}

std::string read_text(const fs::path& path) {
    std::ifstream f(path);
    REQUIRE(f.good());
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace

TEST_CASE("regression: every force term matches its reference file", "[regression]") {
    const bool regenerate = std::getenv("FIBERDEM_REGENERATE") != nullptr;
    for (const auto& [term, records] : regressions()) {
        INFO("term " << term);
        const fs::path path = reference_dir / (term + ".txt");
        const std::vector<Record> now = records();
        if (regenerate) {
            write_file(path, term, now);
            WARN("wrote " << path.string());
            continue;
        }
        REQUIRE(fs::is_regular_file(path));
        const std::vector<Record> ref = read_file(path);
        REQUIRE(now.size() == ref.size());
        for (std::size_t c = 0; c < ref.size(); ++c) compare(now[c], ref[c]);
    }
}

TEST_CASE("regression: a reference file states version, date, tolerance and the command",
          "[regression]") {
    for (const auto& [term, records] : regressions()) {
        INFO("term " << term);
        const std::string text = read_text(reference_dir / (term + ".txt"));
        CHECK(text.find("# fiberdem version: ") != std::string::npos);
        CHECK(text.find("# date (UTC): 20") != std::string::npos);
        CHECK(text.find("# tolerance: relative ") != std::string::npos);
        CHECK(text.find(std::string("# regenerate: ") + regenerate_command) != std::string::npos);
    }
}

TEST_CASE("regression: every term app/build_model.cpp can build has a reference file",
          "[regression]") {
    const std::set<std::string> built =
        terms_built_in(read_text(fs::path(FIBERDEM_SOURCE_DIR) / "app" / "build_model.cpp"));
    // The six terms of today; a new one appears here by its make_unique<...Term> or factory.
    CHECK(built.size() >= 6);
    const std::vector<std::string> missing = without_regression(built);
    std::string list;
    for (const std::string& n : missing) list += " " + n;
    INFO("terms without a regression file and generator:" << list);
    CHECK(missing.empty());
}

TEST_CASE("regression: the check names a term that has no reference file", "[regression]") {
    // A test of the test: a model builder with one more term, and one with a factory.
    const std::set<std::string> names = terms_built_in(
        "terms.push_back(std::make_unique<GravityTerm>(g));\n"
        "terms.push_back(std::make_unique<RollingResistanceTerm>(m, c));\n"
        "terms.push_back(make_bond_term(bonds, true, true));\n"
        "terms.push_back(make_cohesion_term (x));\n");
    CHECK(names == std::set<std::string>{"gravity", "rolling_resistance", "bond", "cohesion"});
    CHECK(without_regression(names) == std::vector<std::string>{"cohesion", "rolling_resistance"});
}
