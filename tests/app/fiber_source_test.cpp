// Fiber sources and mesh walls of a scene (app/fiber_source.cpp, the [[fibers]] and [[walls]]
// keys of app/scene/, app/build_model.cpp): gmsh files with physical groups mapped to fiber
// properties, placement, copies, triangle-mesh walls; numbers against hand values.

#include "app/fiber_source.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/build_model.hpp"
#include "geometry/mesh_file.hpp"
#include "tests/app/temp_dir.hpp"

namespace fs = std::filesystem;
using fiberdem::test::TempDir;
using namespace fiberdem;
using namespace fiberdem::app;
using Catch::Matchers::Contains;

namespace {

const std::string head = R"(
[simulation]
duration = 0.01
gravity = [0.0, 0.0, 0.0]

[materials.straw]
density = 1000.0
fiberStiffnessYM = 1e7
fiberPoissonsRatio = 0.3
)";

/// Two straight lines in the built-in kernel: "long" 30 mm along x, "short" 20 mm along y.
const std::string two_groups_geo = R"(
Point(1) = {0, 0, 0};
Point(2) = {0.03, 0, 0};
Point(3) = {0, 0.01, 0};
Point(4) = {0.02, 0.01, 0};
Line(1) = {1, 2};
Line(2) = {3, 4};
Physical Curve("long") = {1};
Physical Curve("short") = {2};
)";

Model build(const TempDir& dir, const std::string& body) {
    return build_model(load_scene(dir.write("scene.toml", head + body)));
}

/// Largest force and torque on any sphere from the assembled terms, at the inserted state.
std::pair<double, double> largest_force_torque(const Scene& scene, Model& model) {
    auto terms = assemble_terms(scene, model);
    ForceTorque ft;
    ft.reset(model.particles.size());
    for (auto& t : terms) t->compute(model.particles, ft, StepContext{0.0, 1e-6});
    double f = 0.0, tq = 0.0;
    for (std::size_t i = 0; i < model.particles.size(); ++i) {
        f = std::max(f, ft.force[i].norm());
        tq = std::max(tq, ft.torque[i].norm());
    }
    return {f, tq};
}

}  // namespace

TEST_CASE("fiber source: a gmsh circle is a ring of N spheres, N bonds, no force at creation") {
    TempDir dir;
    dir.write("circle.geo", "SetFactory(\"OpenCASCADE\");\nCircle(1) = {0, 0, 0, 0.01};\n");
    const Scene scene = load_scene(dir.write("scene.toml", head + R"(
[[fibers]]
file = "circle.geo"
material = "straw"
radius = 0.5e-3
spacing = 1.0e-3
fit = "length"
keep_original_shape = "on"
)"));
    Model model = build_model(scene);
    // 2 pi R / s_0 = 62.83 rounds to 63 equal chords.
    REQUIRE(model.fibers.size() == 1);
    CHECK(model.fibers[0].closed);
    CHECK(model.particles.size() == 63);
    CHECK(model.bonds.size() == 63);
    CHECK(model.fibers[0].spacing == Approx(2 * 0.01 * std::sin(pi / 63)).epsilon(1e-12));
    // keep_original_shape = on: the ring as inserted is the rest state. The bond force scale is
    // k_n s_0 = Y* A = ~1.7 N; zero means round-off of it.
    const auto [f, tq] = largest_force_torque(scene, model);
    CHECK(f <= 1e-12);
    CHECK(tq <= 1e-15);
}

TEST_CASE("fiber source: two physical groups with different radii give their counts and radii") {
    TempDir dir;
    dir.write("lines.geo", two_groups_geo);
    const Model m = build(dir, R"(
[[fibers]]
file = "lines.geo"
material = "straw"

[fibers.groups.long]
radius = 1e-3
spacing = 2e-3

[fibers.groups.short]
radius = 0.25e-3
spacing = 0.5e-3
maxDistanceBond = 0.6e-3
)");
    REQUIRE(m.fibers.size() == 2);
    // 30 mm at 2 mm: 16 spheres of radius 1 mm; 20 mm at 0.5 mm: 41 spheres of 0.25 mm.
    CHECK(m.fibers[0].count == 16);
    CHECK(m.fibers[1].count == 41);
    CHECK(m.particles.size() == 57);
    CHECK(m.bonds.size() == 15 + 40);
    for (std::size_t i = 0; i < 16; ++i) CHECK(m.particles.radius[i] == 1e-3);
    for (std::size_t i = 16; i < 57; ++i) CHECK(m.particles.radius[i] == 0.25e-3);
    CHECK(m.bonds.coeff(0).s_max == Approx(2.2e-3));   // default 1.1 x the group's spacing
    CHECK(m.bonds.coeff(20).s_max == Approx(0.6e-3));  // given
    CHECK(m.particles.position[15].isApprox(Vec3(0.03, 0, 0)));
}

TEST_CASE("fiber source: scale, rotate and translate place the fibers of a source") {
    TempDir dir;
    dir.write("lines.geo", two_groups_geo);
    // groups as a list: the source's properties for both. Scale 0.1 (30 mm -> 3 mm), turn
    // x into y (90 degrees about z), move by (1, 2, 3) m.
    const Model m = build(dir, R"(
[[fibers]]
file = "lines.geo"
groups = ["short"]
material = "straw"
radius = 0.1e-3
spacing = 0.2e-3
scale = 0.1
rotate = { euler = [1.5707963267948966, 0.0, 0.0], sequence = "ZYX" }
translate = [1.0, 2.0, 3.0]
)");
    REQUIRE(m.fibers.size() == 1);
    // "short" runs from (0, 0.01, 0) to (0.02, 0.01, 0): 2 mm after scaling, 11 spheres.
    REQUIRE(m.fibers[0].count == 11);
    // (x, y, 0) -> scaled (0.1 x, 0.1 y) -> turned (-0.1 y, 0.1 x) -> + (1, 2, 3).
    for (std::size_t k = 0; k < 11; ++k) {
        const Vec3 expected(1.0 - 0.001, 2.0 + 0.2e-3 * double(k), 3.0);
        CHECK((m.particles.position[k] - expected).norm() <= 1e-15);
    }
}

TEST_CASE("fiber source: lattice copies repeat every fiber of the source") {
    TempDir dir;
    dir.write("fiber.txt", "0 0 0\n0.01 0 0\n");
    const Model m = build(dir, R"(
[[fibers]]
file = "fiber.txt"
material = "straw"
radius = 0.5e-3
spacing = 1e-3
copies = { lattice = [1, 3, 2], step = [0.0, 0.002, 0.005] }
)");
    REQUIRE(m.fibers.size() == 6);
    CHECK(m.particles.size() == 6 * 11);
    CHECK(m.bonds.size() == 6 * 10);
    // i fastest, then j, then k: copy 5 is j = 1, k = 1, offset (0, 0.002, 0.005).
    CHECK((m.particles.position[4 * 11] - Vec3(0, 0.002, 0.005)).norm() <= 1e-18);
    CHECK((m.particles.position[4 * 11 + 10] - Vec3(0.01, 0.002, 0.005)).norm() <= 1e-17);
    CHECK(m.fibers[5].label.find("(copy 6)") != std::string::npos);
}

TEST_CASE("fiber source: random copies avoid earlier fibers and walls, or say why they stop") {
    TempDir dir;
    dir.write("fiber.txt", "0 0 0\n0.005 0 0\n");
    const std::string fibers = R"(
[[fibers]]
file = "fiber.txt"
material = "straw"
radius = 0.5e-3
spacing = 1e-3
translate = [0.0, 0.0, 0.002]
)";
    SECTION("30 copies in a box with a floor across it") {
        const Model m = build(dir, fibers + R"(
[[fibers]]
file = "fiber.txt"
material = "straw"
radius = 0.5e-3
spacing = 1e-3
copies = { random = 30, box = [[0.0, 0.0, 0.0], [0.02, 0.02, 0.01]], seed = 3 }

[[walls]]
type = "plane"
point = [0.0, 0.0, 0.001]
normal = [0.0, 0.0, 1.0]
material = "straw"
)");
        REQUIRE(m.fibers.size() == 31);
        // Above the floor (z >= 1 mm + r; the first fiber, at 2 mm, too) and inside the box.
        for (std::size_t i = 6; i < m.particles.size(); ++i) {
            CHECK(m.particles.position[i].z() >= 0.001 + 0.5e-3);
            CHECK(m.particles.position[i].z() <= 0.01 - 0.5e-3);
            CHECK(m.particles.position[i].head<2>().maxCoeff() <= 0.02 - 0.5e-3);
            CHECK(m.particles.position[i].minCoeff() >= 0.5e-3);
        }
        CHECK_THAT(m.notes.back(), Contains("fibers[1].copies: 30 random copies in the box"));
    }
    SECTION("a box too small") {
        const std::string too_small = fibers + R"(
[[fibers]]
file = "fiber.txt"
material = "straw"
radius = 0.5e-3
spacing = 1e-3
copies = { random = 3, box = [[0.0, 0.0, 0.0], [0.004, 0.004, 0.004]], max_attempts = 50 }
)";
        CHECK_THROWS_WITH(build(dir, too_small),
                          Contains("fibers[1].copies: placed 0 of 3 copies in the box [0, 0, 0] "
                                   ".. [0.004, 0.004, 0.004] m; copy 1 found no free position "
                                   "in 50 tries") &&
                              Contains("allow_fewer = true"));
        const Model m =
            build(dir, too_small.substr(0, too_small.size() - 2) + ", allow_fewer = true }\n");
        CHECK(m.fibers.size() == 1);
        CHECK_THAT(m.notes.back(), Contains("placed 0 of 3 copies"));
    }
}

TEST_CASE("fiber source: a mesh wall is read, placed and oriented into the domain") {
    TempDir dir;
    dir.write("fiber.txt", "0 0 0\n0.005 0 0\n");
    // A unit cube, 12 triangles, wound outwards.
    std::string stl = "solid cube\n";
    const auto facet = [&](Vec3 a, Vec3 b, Vec3 c) {
        stl += "facet normal 0 0 0\nouter loop\n";
        for (const Vec3& v : {a, b, c})
            stl += "vertex " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " +
                   std::to_string(v.z()) + "\n";
        stl += "endloop\nendfacet\n";
    };
    const auto quad = [&](Vec3 a, Vec3 b, Vec3 c, Vec3 d) { facet(a, b, c), facet(a, c, d); };
    quad({0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0});
    quad({0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1});
    quad({0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1});
    quad({0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0});
    quad({0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0});
    quad({1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1});
    dir.write("cube.stl", stl + "endsolid\n");
    const std::string base = R"(
[[fibers]]
file = "fiber.txt"
material = "straw"
radius = 0.5e-3
spacing = 1e-3

[[walls]]
type = "mesh"
file = "cube.stl"
material = "straw"
scale = 0.02
translate = [-0.01, -0.01, -0.01]
)";
    const Model m = build(dir, base);
    REQUIRE(m.mesh_walls.size() == 1);
    CHECK(m.walls.empty());
    CHECK(m.mesh_wall_material == std::vector<int>{0});
    const TriangleMesh& mesh = m.mesh_walls[0];
    CHECK(mesh.triangles.size() == 12);
    // The cube [-0.01, 0.01]^3: volume 8e-6 m^3, normals inward (negative signed volume).
    CHECK(geometry::signed_volume(mesh) == Approx(-8e-6).epsilon(1e-12));
    const Model flipped = build(dir, base + "flip_normals = true\n");
    CHECK(geometry::signed_volume(flipped.mesh_walls[0]) == Approx(8e-6).epsilon(1e-12));
}

TEST_CASE("fiber source: bad gmsh sources and new keys are refused with the key and the reason") {
    TempDir dir;
    dir.write("lines.geo", two_groups_geo);
    dir.write("fiber.txt", "0 0 0\n0.01 0 0\n");
    const auto message = [&](const std::string& body) {
        try {
            build(dir, body);
        } catch (const SceneError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string fiber = "[[fibers]]\nmaterial = \"straw\"\nradius = 0.5e-3\nspacing = 1e-3\n";
    CHECK_THAT(message(fiber + "file = \"lines.geo\"\ngroups = [\"long\", \"middle\"]\n"),
               Contains("scene.toml: fibers[0]: ") &&
                   Contains("lines.geo: no 1D physical group \"middle\"; its 1D physical groups: "
                            "\"long\", \"short\""));
    CHECK_THAT(message(fiber + "file = \"fiber.txt\"\ngroups = [\"long\"]\n"),
               Contains("fibers[0].groups: physical groups are for gmsh files (.geo, .msh)"));
    CHECK_THAT(
        message(fiber + "file = \"lines.geo\"\nrotate = { axis = [0, 0, 1], euler = [0, 0, 0] }\n"),
        Contains("fibers[0].rotate: give either axis and angle [rad], or euler [rad]"));
    CHECK_THAT(
        message(fiber +
                "file = \"lines.geo\"\nrotate = { euler = [0, 0, 0], sequence = \"ZZY\" }\n"),
        Contains("fibers[0].rotate.sequence = \"ZZY\": must be three of X, Y, Z"));
    CHECK_THAT(
        message(fiber + "file = \"fiber.txt\"\ncopies = { lattice = [2, 1, 1], random = 3 }\n"),
        Contains("fibers[0].copies: give either lattice"));
    CHECK_THAT(
        message(fiber +
                "file = \"fiber.txt\"\ncopies = { random = 3, box = [[0, 0, 0], [1, 0, 1]] }\n"),
        Contains("fibers[0].copies.box = [ [ 0, 0, 0 ], [ 1, 0, 1 ] ]: must be [[x0, y0, z0], "
                 "[x1, y1, z1]] [m] with x0 < x1"));
    CHECK_THAT(message(fiber + "file = \"fiber.txt\"\nscale = -1\n"),
               Contains("fibers[0].scale = -1: must be > 0"));
    CHECK_THAT(message("[[fibers]]\nfile = \"lines.geo\"\nmaterial = \"straw\"\n"
                       "[fibers.groups.long]\nradius = 1e-3\n"),
               Contains("fibers[0].groups.long.spacing: missing required key (a number > 0 m "
                        "(here or in the [[fibers]] table))"));
    CHECK_THAT(message(fiber + "file = \"fiber.txt\"\n[[walls]]\ntype = \"mesh\"\nfile = "
                               "\"lines.geo\"\nmaterial = \"straw\"\npoint = [0, 0, 0]\n"),
               Contains("walls[0].point: not a key of type = \"mesh\" walls; valid keys: type, "
                        "file, material"));
    CHECK_THAT(message(fiber + "file = \"fiber.txt\"\n[[walls]]\ntype = \"mesh\"\nfile = "
                               "\"lines.geo\"\nmaterial = \"straw\"\n"),
               Contains("walls[0]: ") && Contains("lines.geo: no triangles"));
    // A spiral whose end comes back to 0.2 mm of its first leg.
    dir.write("hairpin.txt", "0 0 0\n0.01 0 0\n0.01 0.0045 0\n0.005 0.0045 0\n0.005 0.0002 0\n");
    CHECK_THAT(message(fiber + "file = \"hairpin.txt\"\n"),
               Contains("touches itself: its spheres") && Contains("(not neighbours)"));
}
