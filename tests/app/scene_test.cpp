// Scene parsing and validation (app/scene/): exact values, defaults, path resolution, and one
// clear SceneError per kind of bad input (DESIGN.md §8, STYLE.md §6).

#include "app/scene.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <string_view>

#include "tests/app/temp_dir.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using fiberdem::Vec3;
using fiberdem::app::load_scene;
using fiberdem::app::Scene;
using fiberdem::app::SceneError;
using fiberdem::test::TempDir;

namespace {

/// Every key, none at its default.
constexpr std::string_view full_scene = R"(
[simulation]
duration = 0.5
dt = 2e-6
dt_safety = 0.25
output_interval = 0.01
gravity = [0.0, -9.81, 1]
bending = "off"

[materials.straw]
density = 1000.0
fiberStiffnessYM = 1e7
fiberPoissonsRatio = 0.3
fiberNormalDampingRatio = 0.1
fiberTangentialDampingRatio = 0.2
youngsModulus = 5e6
poissonsRatio = 0.25
coefficientRestitution = 0.6
coefficientFriction = 0.4

[materials.glass]
density = 2500
fiberStiffnessYM = 7e10
fiberPoissonsRatio = 0.22

[[fibers]]
file = "fiber.txt"
material = "straw"
radius = 0.5e-3
spacing = 1.0e-3
maxDistanceBond = 1.2e-3
keep_original_shape = "on"
fit = "length"
fixed_first = 2
fixed_last = 1
velocity = [0.1, 0, -0.2]

[[fibers]]
file = "curves/second.txt"
material = "glass"
radius = 1e-3
spacing = 2e-3
keep_original_shape = true

[[walls]]
type = "plane"
point = [0, 0, -0.1]
normal = [0, 0, 2]
material = "glass"
)";

/// Only the required keys.
constexpr std::string_view minimal_scene = R"([simulation]
duration = 1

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

/// `text` with its one occurrence of `from` replaced by `to`.
std::string with(std::string_view text, std::string_view from, std::string_view to) {
    std::string s(text);
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    REQUIRE(s.find(from, at + 1) == std::string::npos);
    return s.replace(at, from.size(), to);
}

/// Writes `text` as scene.toml next to an existing fiber.txt and returns the SceneError message,
/// which must start with the scene path as given.
std::string error_of(std::string_view text) {
    TempDir dir;
    dir.write("fiber.txt", "0 0 0\n1 0 0\n");
    const fs::path scene = dir.write("scene.toml", text);
    try {
        (void)load_scene(scene);
    } catch (const SceneError& e) {
        const std::string message = e.what();
        CHECK_THAT(message, StartsWith(scene.string() + ":"));
        return message;
    }
    FAIL("load_scene accepted:\n" << text);
    return {};
}

}  // namespace

TEST_CASE("load_scene: a full scene parses to the exact values", "[scene]") {
    TempDir dir;
    dir.write("fiber.txt", "0 0 0\n1 0 0\n");
    dir.write("curves/second.txt", "0 0 0\n1 0 0\n");
    const Scene s = load_scene(dir.write("scene.toml", full_scene));

    CHECK(s.file == dir.path / "scene.toml");

    CHECK(s.simulation.duration == 0.5);
    REQUIRE(s.simulation.dt.has_value());
    CHECK(*s.simulation.dt == 2e-6);
    CHECK(s.simulation.dt_safety == 0.25);
    CHECK(s.simulation.output_interval == 0.01);
    CHECK(s.simulation.gravity == Vec3(0.0, -9.81, 1.0));
    CHECK_FALSE(s.simulation.bending);

    // In order of appearance, not toml++'s alphabetical order.
    REQUIRE(s.materials.size() == 2);
    const auto& straw = s.materials[0];
    CHECK(straw.name == "straw");
    CHECK(straw.density == 1000.0);
    CHECK(straw.fiber.Y == 1e7);
    CHECK(straw.fiber.nu == 0.3);
    CHECK(straw.fiber.D_n == 0.1);
    CHECK(straw.fiber.D_t == 0.2);
    CHECK(straw.contact.E == 5e6);
    CHECK(straw.contact.nu == 0.25);
    CHECK(straw.contact.e == 0.6);
    CHECK(straw.contact.mu == 0.4);
    const auto& glass = s.materials[1];
    CHECK(glass.name == "glass");
    CHECK(glass.density == 2500.0);
    CHECK(glass.fiber.Y == 7e10);
    CHECK(glass.fiber.nu == 0.22);

    REQUIRE(s.fibers.size() == 2);
    const auto& f = s.fibers[0];
    CHECK(f.key == "fibers[0]");
    CHECK(f.file == dir.path / "fiber.txt");
    CHECK(f.material == 0);
    CHECK(f.radius == 0.5e-3);
    CHECK(f.spacing == 1.0e-3);
    CHECK(f.max_distance_bond == 1.2e-3);
    CHECK(f.keep_original_shape);
    CHECK(f.fit == fiberdem::geometry::Fit::length);
    CHECK(f.fixed_first == 2);
    CHECK(f.fixed_last == 1);
    CHECK(f.velocity == Vec3(0.1, 0.0, -0.2));
    CHECK(s.fibers[1].key == "fibers[1]");
    CHECK(s.fibers[1].file == dir.path / "curves" / "second.txt");
    CHECK(s.fibers[1].material == 1);
    CHECK(s.fibers[1].keep_original_shape);

    REQUIRE(s.walls.size() == 1);
    CHECK(s.walls[0].key == "walls[0]");
    CHECK(s.walls[0].point == Vec3(0.0, 0.0, -0.1));
    CHECK(s.walls[0].normal == Vec3(0.0, 0.0, 1.0));  // normalised on load
    CHECK(s.walls[0].material == 1);
}

TEST_CASE("load_scene: defaults of every optional key", "[scene]") {
    TempDir dir;
    dir.write("fiber.txt", "0 0 0\n1 0 0\n");
    const Scene s = load_scene(dir.write("scene.toml", minimal_scene));

    CHECK(s.simulation.duration == 1.0);       // an integer is accepted for a float
    CHECK_FALSE(s.simulation.dt.has_value());  // "auto"
    CHECK(s.simulation.dt_safety == 0.5);
    CHECK(s.simulation.output_interval == 0.0);
    CHECK(s.simulation.gravity == Vec3(0.0, 0.0, -9.81));
    CHECK(s.simulation.bending);

    REQUIRE(s.materials.size() == 1);
    const auto& m = s.materials[0];
    CHECK(m.fiber.D_n == 0.0);
    CHECK(m.fiber.D_t == 0.0);
    CHECK(m.contact.E == 1e7);   // = fiberStiffnessYM
    CHECK(m.contact.nu == 0.3);  // = fiberPoissonsRatio
    CHECK(m.contact.e == 0.5);
    CHECK(m.contact.mu == 0.5);

    REQUIRE(s.fibers.size() == 1);
    const auto& f = s.fibers[0];
    CHECK(f.max_distance_bond == 1.1 * 1.0e-3);
    CHECK_FALSE(f.keep_original_shape);
    CHECK(f.fit == fiberdem::geometry::Fit::spacing);
    CHECK(f.fixed_first == 0);
    CHECK(f.fixed_last == 0);
    CHECK(f.velocity == Vec3::Zero());
    CHECK(s.walls.empty());

    SECTION("dt = \"auto\" and bending = \"on\" spelled out") {
        const std::string text =
            with(minimal_scene, "duration = 1", "duration = 1\ndt = \"auto\"\nbending = \"on\"");
        const Scene t = load_scene(dir.write("auto.toml", text));
        CHECK_FALSE(t.simulation.dt.has_value());
        CHECK(t.simulation.bending);
    }
}

TEST_CASE("load_scene: relative geometry paths are resolved against the scene's folder",
          "[scene]") {
    TempDir dir;
    dir.write("case/fiber.txt", "0 0 0\n1 0 0\n");
    const fs::path absolute = dir.write("elsewhere/abs.txt", "0 0 0\n1 0 0\n");
    const std::string text = std::string(minimal_scene) + "\n[[fibers]]\nfile = \"" +
                             absolute.string() +
                             "\"\nmaterial = \"straw\"\nradius = 1e-3\nspacing = 2e-3\n";
    const Scene s = load_scene(dir.write("case/scene.toml", text));
    REQUIRE(s.fibers.size() == 2);
    CHECK(s.fibers[0].file == dir.path / "case" / "fiber.txt");
    CHECK(s.fibers[1].file == absolute);  // absolute paths are kept
}

TEST_CASE("load_scene: unknown keys and tables list the valid ones", "[scene][errors]") {
    const std::string e = error_of(with(minimal_scene, "duration = 1", "dutation = 1"));
    CHECK_THAT(e, Contains("simulation.dutation: unknown key"));
    CHECK_THAT(e, Contains("did you mean duration?"));
    CHECK_THAT(e, Contains("valid keys: duration, dt, dt_safety, output_interval, gravity, "
                           "bending"));

    const std::string f =
        error_of(with(minimal_scene, "radius = 0.5e-3", "radius = 0.5e-3\nradus = 1"));
    CHECK_THAT(f, Contains("fibers[0].radus: unknown key"));
    CHECK_THAT(f, Contains("valid keys: file, material, radius, spacing, maxDistanceBond, "
                           "maxDistanceBondFactor, keep_original_shape, fit, fixed_first, "
                           "fixed_last, velocity"));

    const std::string m = error_of(with(minimal_scene, "density = 1000", "density = 1000\nE = 1"));
    CHECK_THAT(m, Contains("materials.straw.E: unknown key"));
    CHECK_THAT(m, Contains("fiberStiffnessYM"));
    CHECK_THAT(m, Contains("coefficientFriction"));

    const std::string t = error_of(std::string(minimal_scene) + "\n[output]\nevery = 1\n");
    CHECK_THAT(t, Contains("output: unknown top-level table"));
    CHECK_THAT(t, Contains("valid top-level tables: simulation, materials, fibers, spheres, "
                           "walls"));

    const std::string r = error_of("dt = 1e-6\n" + std::string(minimal_scene));
    CHECK_THAT(r, Contains("dt: key outside any table (it belongs in [simulation])"));

    // Of several unknown keys the first in the file is reported, not the alphabetically first.
    const std::string o =
        error_of(with(minimal_scene, "duration = 1", "duration = 1\nzeta = 1\nalpha = 2"));
    CHECK_THAT(o, Contains("simulation.zeta: unknown key"));
}

TEST_CASE("load_scene: out-of-range numbers name key, value and valid range", "[scene][errors]") {
    SECTION("negative radius") {
        const std::string e = error_of(with(minimal_scene, "radius = 0.5e-3", "radius = -0.5e-3"));
        CHECK_THAT(e, Contains("fibers[0].radius = -0.0005: must be > 0 m"));
    }
    SECTION("Poisson's ratio 0.7") {
        const std::string e =
            error_of(with(minimal_scene, "fiberPoissonsRatio = 0.3", "fiberPoissonsRatio = 0.7"));
        CHECK_THAT(e, Contains("materials.straw.fiberPoissonsRatio = 0.7: must be in [0, 0.5)"));
    }
    SECTION("contact Poisson's ratio 0.5 (upper bound excluded)") {
        const std::string e =
            error_of(with(minimal_scene, "density = 1000", "density = 1000\npoissonsRatio = 0.5"));
        CHECK_THAT(e, Contains("materials.straw.poissonsRatio = 0.5: must be in [0, 0.5)"));
    }
    SECTION("restitution 0") {
        const std::string e = error_of(
            with(minimal_scene, "density = 1000", "density = 1000\ncoefficientRestitution = 0"));
        CHECK_THAT(e, Contains("materials.straw.coefficientRestitution = 0: must be in (0, 1]"));
    }
    SECTION("duration nan") {
        const std::string e = error_of(with(minimal_scene, "duration = 1", "duration = nan"));
        CHECK_THAT(e, Contains("simulation.duration = nan: must be a finite number > 0 s"));
    }
    SECTION("negative output interval") {
        const std::string e =
            error_of(with(minimal_scene, "duration = 1", "duration = 1\noutput_interval = -0.1"));
        CHECK_THAT(e, Contains("simulation.output_interval = -0.1: must be >= 0 s"));
    }
}

TEST_CASE("load_scene: maxDistanceBond must lie in (spacing, 2 * spacing)", "[scene][errors]") {
    SECTION("<= spacing: no bond would form") {
        const std::string e = error_of(
            with(minimal_scene, "spacing = 1.0e-3", "spacing = 1.0e-3\nmaxDistanceBond = 1.0e-3"));
        CHECK_THAT(e, Contains("fibers[0].maxDistanceBond = 0.001 m <= spacing = 0.001 m: no "
                               "bond would form"));
        CHECK_THAT(e, Contains("must be in (spacing, 2 * spacing) = (0.001, 0.002) m"));
    }
    SECTION(">= 2 * spacing: bonds would skip a sphere") {
        const std::string e = error_of(
            with(minimal_scene, "spacing = 1.0e-3", "spacing = 1.0e-3\nmaxDistanceBond = 2.5e-3"));
        CHECK_THAT(e, Contains("fibers[0].maxDistanceBond = 0.0025 m >= 2 * spacing = 0.002 m: "
                               "bonds would skip a sphere"));
        CHECK_THAT(e, Contains("must be in (spacing, 2 * spacing) = (0.001, 0.002) m"));
    }
}

TEST_CASE("load_scene: geometry file and material references are checked", "[scene][errors]") {
    SECTION("missing geometry file") {
        TempDir dir;
        const fs::path scene =
            dir.write("scene.toml", with(minimal_scene, "\"fiber.txt\"", "\"missing.txt\""));
        try {
            (void)load_scene(scene);
            FAIL("accepted a missing geometry file");
        } catch (const SceneError& e) {
            const std::string m = e.what();
            CHECK_THAT(m, StartsWith(scene.string() + ": fibers[0].file = \"missing.txt\""));
            CHECK_THAT(m, Contains("file not found: " + (dir.path / "missing.txt").string()));
        }
    }
    SECTION("unknown material name lists the defined ones") {
        const std::string text =
            with(minimal_scene, "material = \"straw\"", "material = \"glas\"") +
            "\n[materials.steel]\ndensity = 7800\nfiberStiffnessYM = 2e11\n"
            "fiberPoissonsRatio = 0.29\n";
        const std::string e = error_of(text);
        CHECK_THAT(e, Contains("fibers[0].material = \"glas\": no such material; defined "
                               "materials: straw, steel"));
    }
}

TEST_CASE("load_scene: syntax errors, missing keys, wrong types", "[scene][errors]") {
    SECTION("TOML syntax error gives file:line:column") {
        // minimal_scene line 12 is `radius = 0.5e-3`.
        const std::string e = error_of(with(minimal_scene, "radius = 0.5e-3", "radius = = 1"));
        CHECK_THAT(e, Contains("scene.toml:12:"));
        CHECK_THAT(e, Contains("TOML syntax error"));
    }
    SECTION("missing required key is named") {
        const std::string e = error_of(with(minimal_scene, "radius = 0.5e-3\n", ""));
        CHECK_THAT(e, Contains("fibers[0].radius: missing required key (a number > 0 m)"));
    }
    SECTION("missing [simulation]") {
        const std::string e = error_of(with(minimal_scene, "[simulation]\nduration = 1\n", ""));
        CHECK_THAT(e, Contains("simulation: missing required table [simulation]"));
    }
    SECTION("dt = \"fast\"") {
        const std::string e =
            error_of(with(minimal_scene, "duration = 1", "duration = 1\ndt = \"fast\""));
        CHECK_THAT(e, Contains("simulation.dt = \"fast\": must be a number > 0 s or \"auto\""));
    }
    SECTION("a string where a number is expected") {
        const std::string e = error_of(with(minimal_scene, "density = 1000", "density = \"1000\""));
        CHECK_THAT(e, Contains("materials.straw.density = \"1000\": must be a number > 0 kg/m^3"));
    }
    SECTION("gravity with two components") {
        const std::string e =
            error_of(with(minimal_scene, "duration = 1", "duration = 1\ngravity = [0, -9.81]"));
        CHECK_THAT(e, Contains("simulation.gravity = [ 0, -9.81 ]: must be an array of 3 finite "
                               "numbers [m/s^2]"));
    }
    SECTION("values print as TOML on one line, floats exactly") {
        // toml++ would wrap an array holding nan onto several lines, and print 0.7 as
        // 0.69999999999999996 at its full 17 digits.
        CHECK_THAT(error_of(with(minimal_scene, "duration = 1",
                                 "duration = 1\ngravity = [0.7, nan, -inf]")),
                   Contains("simulation.gravity = [ 0.7, nan, -inf ]: must be an array of 3 "
                            "finite numbers [m/s^2]"));
        CHECK_THAT(error_of(with(minimal_scene, "duration = 1", "duration = -1.0000001")),
                   Contains("simulation.duration = -1.0000001000000001: must be > 0 s"));
        CHECK_THAT(error_of(with(minimal_scene, "duration = 1", "duration = { s = 1 }")),
                   Contains("simulation.duration = { s = 1 }: must be a number > 0 s"));
    }
    SECTION("bending = \"yes\"") {
        const std::string e =
            error_of(with(minimal_scene, "duration = 1", "duration = 1\nbending = \"yes\""));
        CHECK_THAT(e, Contains("simulation.bending = \"yes\": must be true, false, \"on\" or "
                               "\"off\""));
    }
    SECTION("fit = \"exact\"") {
        const std::string e =
            error_of(with(minimal_scene, "spacing = 1.0e-3", "spacing = 1.0e-3\nfit = \"exact\""));
        CHECK_THAT(e, Contains("fibers[0].fit = \"exact\": must be one of \"spacing\", "
                               "\"length\""));
    }
    SECTION("fixed_first = 2.0") {
        const std::string e = error_of(
            with(minimal_scene, "spacing = 1.0e-3", "spacing = 1.0e-3\nfixed_first = 2.0"));
        CHECK_THAT(e, Contains("fibers[0].fixed_first = 2.0: must be an integer >= 0"));
    }
    SECTION("[fibers] instead of [[fibers]]") {
        const std::string e = error_of(with(minimal_scene, "[[fibers]]", "[fibers]"));
        CHECK_THAT(e, Contains("fibers: must be an array of tables: write [[fibers]]"));
    }
    SECTION("no [[fibers]]") {
        std::string text(minimal_scene);
        text = text.substr(0, text.find("[[fibers]]"));
        CHECK_THAT(error_of(text), Contains("fibers: no fiber source"));
    }
}

TEST_CASE("load_scene: walls", "[scene][errors]") {
    const std::string wall =
        "\n[[walls]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 0, 1]\nmaterial = "
        "\"straw\"\n";
    SECTION("unknown type lists the valid ones") {
        const std::string e =
            error_of(std::string(minimal_scene) + with(wall, "type = \"plane\"", "type = \"box\""));
        CHECK_THAT(e, Contains("walls[0].type = \"box\": must be one of \"plane\""));
    }
    SECTION("zero normal") {
        const std::string e = error_of(std::string(minimal_scene) +
                                       with(wall, "normal = [0, 0, 1]", "normal = [0, 0, 0]"));
        CHECK_THAT(e, Contains("walls[0].normal = [ 0, 0, 0 ]: must be a nonzero finite vector"));
    }
    SECTION("missing point") {
        const std::string e =
            error_of(std::string(minimal_scene) + with(wall, "point = [0, 0, 0]\n", ""));
        CHECK_THAT(e, Contains("walls[0].point: missing required key"));
    }
}

TEST_CASE("load_scene: a missing scene file is a clear error", "[scene][errors]") {
    TempDir dir;
    const fs::path missing = dir.path / "nope.toml";
    try {
        (void)load_scene(missing);
        FAIL("accepted a missing scene file");
    } catch (const SceneError& e) {
        CHECK(std::string(e.what()) == missing.string() + ": scene file not found");
    }
}

namespace {

/// The keys docs/scene.md's key table lists per table ("simulation", "materials.NAME", ...): the
/// first column names the table (empty: the row above's), the second holds one or more keys in
/// backticks; `copies.K` is key K of random copies ("copies").
std::map<std::string, std::set<std::string>> documented_keys() {
    std::ifstream in(fs::path(FIBERDEM_SOURCE_DIR) / "docs" / "scene.md");
    REQUIRE(in);
    std::map<std::string, std::set<std::string>> keys;
    std::string line, table;
    bool in_table = false;
    const auto backticked = [](const std::string& cell) {
        std::vector<std::string> out;
        for (std::size_t a = cell.find('`'); a != std::string::npos;) {
            const std::size_t b = cell.find('`', a + 1);
            if (b == std::string::npos) break;
            out.push_back(cell.substr(a + 1, b - a - 1));
            a = cell.find('`', b + 1);
        }
        return out;
    };
    while (std::getline(in, line)) {
        if (line.rfind("| table | key |", 0) == 0) {
            in_table = true;
            continue;
        }
        if (!in_table) continue;
        if (line.empty() || line[0] != '|') break;
        if (line.rfind("|---", 0) == 0) continue;
        std::vector<std::string> cells;
        std::size_t from = 1;
        for (std::size_t bar; cells.size() < 2 && (bar = line.find('|', from)) != std::string::npos;
             from = bar + 1)
            cells.push_back(line.substr(from, bar - from));
        REQUIRE(cells.size() == 2);
        if (const auto t = backticked(cells[0]); !t.empty()) {
            table = t[0];
            for (const char c : {'[', ']'})
                table.erase(std::remove(table.begin(), table.end(), c), table.end());
        }
        for (const std::string& key : backticked(cells[1])) {
            if (key.rfind("copies.", 0) == 0)
                keys["copies"].insert(key.substr(7));
            else
                keys[table].insert(key);
        }
    }
    return keys;
}

}  // namespace

TEST_CASE("scene: docs/scene.md lists exactly the keys the parser accepts", "[scene][docs]") {
    const auto documented = documented_keys();
    for (const auto& [table, accepted] : fiberdem::app::scene_keys()) {
        INFO("table " << table);
        REQUIRE(documented.count(table) == 1);
        std::set<std::string> want(accepted.begin(), accepted.end());
        if (table == "copies") {
            // The copies row documents random, box and mesh in its valid column.
            for (const char* k : {"random", "box", "mesh"}) want.erase(k);
        }
        std::set<std::string> missing, extra;
        std::set_difference(want.begin(), want.end(), documented.at(table).begin(),
                            documented.at(table).end(), std::inserter(missing, missing.end()));
        std::set_difference(documented.at(table).begin(), documented.at(table).end(), want.begin(),
                            want.end(), std::inserter(extra, extra.end()));
        for (const auto& k : missing) UNSCOPED_INFO("accepted but not documented: " << k);
        for (const auto& k : extra) UNSCOPED_INFO("documented but not accepted: " << k);
        CHECK(missing.empty());
        CHECK(extra.empty());
    }
    CHECK(documented.size() == fiberdem::app::scene_keys().size());
}
