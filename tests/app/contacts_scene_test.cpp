// Scene keys of the contact issue (README key table, docs/scene.md): rectangle walls, moving
// walls, the [contacts] table with their errors, and which terms assemble_terms builds: the
// sphere-sphere contacts only when two unbonded spheres can meet (docs/contact_model.md).

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "app/build_model.hpp"
#include "app/scene.hpp"
#include "tests/app/temp_dir.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using fiberdem::test::TempDir;
using namespace fiberdem;
using namespace fiberdem::app;

namespace {

constexpr std::string_view head = R"([simulation]
duration = 1
gravity = [0.0, 0.0, -9.81]

[materials.straw]
density = 1000
fiberStiffnessYM = 1e7
fiberPoissonsRatio = 0.3

[[fibers]]
file = "fiber.txt"
material = "straw"
radius = 0.5e-3
spacing = 1.0e-3
)";

// A scene with the given fiber file contents and extra text after the [[fibers]] table (keys
// before a table header belong to it). A fiber file starting with "fiber," is a CSV file.
Scene scene_of(const TempDir& dir, std::string_view fiber, std::string_view extra) {
    const bool csv = fiber.substr(0, 6) == "fiber,";
    dir.write(csv ? "fiber.csv" : "fiber.txt", fiber);
    std::string text = std::string(head) + std::string(extra);
    if (csv) text.replace(text.find("fiber.txt"), 9, "fiber.csv");
    return load_scene(dir.write("scene.toml", text));
}

std::string error_of(std::string_view extra) {
    TempDir dir;
    try {
        (void)scene_of(dir, "0 0 0\n0.001 0 0\n", extra);
    } catch (const SceneError& e) {
        return e.what();
    }
    FAIL("load_scene accepted:\n" << extra);
    return {};
}

std::vector<std::string> term_names(const TempDir& dir, std::string_view fiber,
                                    std::string_view extra) {
    const Scene scene = scene_of(dir, fiber, extra);
    Model model = build_model(scene);
    std::vector<std::string> names;
    for (const auto& t : assemble_terms(scene, model)) names.push_back(t->name());
    return names;
}

bool has(const std::vector<std::string>& names, std::string_view name) {
    for (const auto& n : names)
        if (n == name) return true;
    return false;
}

constexpr std::string_view straight = "0 0 0.01\n0.001 0 0.01\n0.002 0 0.01\n0.003 0 0.01\n";
constexpr std::string_view bent = "0 0 0.01\n0.001 0 0.01\n0.002 0.0005 0.01\n0.003 0.001 0.01\n";
constexpr std::string_view contacts = "sphere-sphere contacts (Hertz-Mindlin)";

}  // namespace

TEST_CASE("scene contacts: a rectangle wall and a moving wall parse to the exact values",
          "[scene][contacts]") {
    TempDir dir;
    const Scene s = scene_of(dir, "0 0 0\n0.001 0 0\n", R"(
[[walls]]
type = "rectangle"
centre = [0.0, 0.0, -0.01]
normal = [0.0, 0.0, 2.0]
axis = [1.0, 0.0, 1.0]
half_size = [0.02, 0.01]
material = "straw"
velocity = [0.0, 0.0, 0.1]
angular_velocity = [0.0, 0.0, 3.0]
rotation_centre = [0.001, 0.002, 0.003]

[[walls]]
type = "plane"
point = [0, 0, -0.1]
normal = [0, 0, 1]
material = "straw"
velocity = [0.5, 0, 0]

[contacts]
sphere_sphere = "on"
skin = 2e-4
)");
    REQUIRE(s.walls.size() == 2);
    const WallSpec& r = s.walls[0];
    CHECK(r.type == WallSpec::Type::rectangle);
    CHECK(r.point == Vec3(0.0, 0.0, -0.01));
    CHECK(r.normal == Vec3(0.0, 0.0, 1.0));
    CHECK(r.axis == Vec3(1.0, 0.0, 0.0));  // projected onto the plane, normalised
    CHECK(r.half_u == 0.02);
    CHECK(r.half_v == 0.01);
    CHECK(r.velocity == Vec3(0.0, 0.0, 0.1));
    CHECK(r.angular_velocity == Vec3(0.0, 0.0, 3.0));
    REQUIRE(r.rotation_centre);
    CHECK(*r.rotation_centre == Vec3(0.001, 0.002, 0.003));
    CHECK(s.walls[1].velocity == Vec3(0.5, 0.0, 0.0));
    CHECK_FALSE(s.walls[1].rotation_centre);
    CHECK(s.contacts.sphere_sphere == ContactsSpec::Mode::on);
    REQUIRE(s.contacts.skin);
    CHECK(*s.contacts.skin == 2e-4);

    // Into the model: a rectangle PlaneWall with its motion; the rotation centre defaults to
    // the plane's point.
    const Model m = build_model(s);
    REQUIRE(m.walls.size() == 2);
    CHECK(m.walls[0].bounded());
    CHECK(m.walls[0].motion.centre == Vec3(0.001, 0.002, 0.003));
    CHECK_FALSE(m.walls[1].bounded());
    CHECK(m.walls[1].motion.centre == Vec3(0.0, 0.0, -0.1));
    CHECK(m.walls[1].motion.velocity == Vec3(0.5, 0.0, 0.0));
}

TEST_CASE("scene contacts: a rectangle's default axis is the world axis most nearly in its plane",
          "[scene][contacts]") {
    TempDir dir;
    const Scene s = scene_of(dir, "0 0 0\n0.001 0 0\n", R"(
[[walls]]
type = "rectangle"
centre = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.1]
half_size = [0.02, 0.01]
material = "straw"
)");
    const Vec3 n = Vec3(0.0, 1.0, 0.1).normalized();
    // Smallest normal component: x.
    CHECK((s.walls[0].axis - Vec3::UnitX()).norm() < 1e-15);
    CHECK(std::abs(s.walls[0].axis.dot(n)) < 1e-15);
}

TEST_CASE("scene contacts: bad rectangle, motion and [contacts] values are clear errors",
          "[scene][contacts][errors]") {
    const std::string rect =
        "\n[[walls]]\ntype = \"rectangle\"\ncentre = [0, 0, 0]\nnormal = [0, 0, 1]\n"
        "half_size = [0.01, 0.02]\nmaterial = \"straw\"\n";
    auto replaced = [&](std::string_view from, std::string_view to) {
        std::string s = rect;
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    CHECK_THAT(error_of(replaced("half_size = [0.01, 0.02]", "half_size = [0.01]")),
               Contains("walls[0].half_size = [ 0.01 ]: must be an array of 2 numbers > 0 [m]"));
    CHECK_THAT(error_of(replaced("half_size = [0.01, 0.02]", "half_size = [0.01, -1]")),
               Contains("walls[0].half_size = [ 0.01, -1 ]: must be an array of 2 numbers > 0"));
    CHECK_THAT(error_of(replaced("half_size = [0.01, 0.02]\n", "")),
               Contains("walls[0].half_size: missing required key"));
    CHECK_THAT(error_of(replaced("material", "axis = [0, 0, 3]\nmaterial")),
               Contains("walls[0].axis = [ 0, 0, 3 ]: must not be parallel to the normal"));
    CHECK_THAT(error_of(replaced("centre", "point = [0, 0, 0]\ncentre")),
               Contains("walls[0].point: not a key of type = \"rectangle\" walls; valid keys: "
                        "type, centre, normal, axis, half_size, material, velocity, "
                        "angular_velocity, rotation_centre"));
    CHECK_THAT(
        error_of(replaced("material", "velocity = [0, 1]\nmaterial")),
        Contains("walls[0].velocity = [ 0, 1 ]: must be an array of 3 finite numbers [m/s]"));
    CHECK_THAT(error_of("\n[contacts]\nskin = 0\n"), Contains("contacts.skin = 0: must be"));
    CHECK_THAT(error_of("\n[contacts]\nsphere_sphere = \"sometimes\"\n"),
               Contains("contacts.sphere_sphere = \"sometimes\": must be \"auto\", true, false, "
                        "\"on\" or \"off\""));
    CHECK_THAT(error_of("\n[contacts]\nskn = 1e-4\n"),
               Contains("contacts.skn: unknown key (did you mean skin?)"));
}

TEST_CASE("scene contacts: sphere-sphere contacts are built only when unbonded spheres can meet",
          "[scene][contacts]") {
    TempDir dir;
    const std::string wall =
        "\n[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nmaterial = "
        "\"straw\"\n";
    // A single straight fiber in free space (uniform gravity): none, and no wall term.
    auto names = term_names(dir, straight, "");
    CHECK_FALSE(has(names, contacts));
    CHECK_FALSE(has(names, "plane walls (Hertz-Mindlin)"));
    // ... also clamped.
    CHECK_FALSE(has(term_names(dir, straight, "fixed_first = 1\n"), contacts));
    // Curved: it can touch itself.
    CHECK(has(term_names(dir, bent, ""), contacts));
    // Walls can fold it: contacts and the wall term.
    names = term_names(dir, straight, wall);
    CHECK(has(names, contacts));
    CHECK(has(names, "plane walls (Hertz-Mindlin)"));
    // Two fibers.
    CHECK(has(term_names(dir, std::string(straight) + "\n0 0.01 0.01\n0.001 0.01 0.01\n", ""),
              contacts));
    // Non-uniform initial velocities (CSV): it can fold.
    CHECK(has(term_names(dir,
                         "fiber,x,y,z,vx,vy,vz\n0,0,0,0.01,0,0,0\n0,0.001,0,0.01,0,0,0\n"
                         "0,0.002,0,0.01,0,0,1\n",
                         ""),
              contacts));
    // Forced either way.
    CHECK(has(term_names(dir, straight, "\n[contacts]\nsphere_sphere = \"on\"\n"), contacts));
    CHECK_FALSE(has(term_names(dir, bent, "\n[contacts]\nsphere_sphere = false\n"), contacts));
}
