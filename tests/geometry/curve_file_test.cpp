#include "geometry/curve_file.hpp"

#include <unistd.h>

#include <array>
#include <catch2/catch.hpp>
#include <fstream>
#include <string>

using namespace fiberdem;
using namespace fiberdem::geometry;
using Catch::Matchers::Contains;

namespace {

/// A fresh directory under the system temporary directory, removed at the end of the test.
struct TempDir {
    std::filesystem::path path;

    TempDir() {
        static int count = 0;
        path = std::filesystem::temp_directory_path() /
               ("fiberdem_curve_file_test_" + std::to_string(::getpid()) + "_" +
                std::to_string(count++));
        std::filesystem::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::permissions(path, std::filesystem::perms::owner_all,
                                     std::filesystem::perm_options::add, ec);
        std::filesystem::remove_all(path, ec);
    }

    std::filesystem::path write(const std::string& name, const std::string& text) const {
        const auto file = path / name;
        std::ofstream(file) << text;
        return file;
    }
};

}  // namespace

TEST_CASE("curve file: text fibers end at blank lines and comment lines") {
    const TempDir dir;
    const auto file = dir.write("fibers.txt",
                                "# two fibers and a third after a comment\n"
                                "0 0 0\n"
                                "1.5\t0  0\n"
                                "\n"
                                "\n"
                                "  \n"
                                "0, 1, 0\n"
                                "0,2,0\n"
                                "+1e-3 -2.5E1 3\n"
                                "# end of fiber 2\n"
                                "5 5 5\r\n"
                                "6 5 5\r\n");
    const auto fibers = read_curve_file(file);
    REQUIRE(fibers.size() == 3);
    CHECK(fibers[0].points == std::vector<Vec3>{{0, 0, 0}, {1.5, 0, 0}});
    CHECK(fibers[1].points == std::vector<Vec3>{{0, 1, 0}, {0, 2, 0}, {1e-3, -25, 3}});
    CHECK(fibers[2].points == std::vector<Vec3>{{5, 5, 5}, {6, 5, 5}});
    CHECK(fibers[1].label == file.string() + ": fiber 2 (line 7)");
    for (const auto& fiber : fibers) {
        CHECK(fiber.velocities.empty());
        CHECK_FALSE(fiber.closed);
    }
}

TEST_CASE("curve file: consecutive duplicate points are removed") {
    const TempDir dir;
    const auto fibers =
        read_curve_file(dir.write("dup.txt", "0 0 0\n0 0 0\n1 0 0\n1 0 0\n1 0 0\n0 0 0\n"));
    REQUIRE(fibers.size() == 1);
    // The return to the start is not consecutive, so it stays.
    CHECK(fibers[0].points == std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 0, 0}});
}

TEST_CASE("curve file: CSV columns in any order, with velocities aligned to the vertices") {
    const TempDir dir;
    const auto file = dir.write("fibers.csv",
                                "y, Fiber, vz, x, vx, z, vy, radius\n"
                                "0, 7, 0.3, 0, 0.1, 0, 0.2, 1\n"
                                "0, 7, 9.0, 0, 9.0, 0, 9.0, 1\n"  // duplicate point: dropped
                                "0, 7, 0.6, 1, 0.4, 0, 0.5, 1\n"
                                "# a comment row\n"
                                "\n"
                                "2, 3, 0, 1, 0, 0, 0, 1\n"
                                "3, 3, -1, 1, -1, 0, -1, 1\n");
    const auto fibers = read_curve_file(file);
    REQUIRE(fibers.size() == 2);
    CHECK(fibers[0].points == std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}});
    CHECK(fibers[0].velocities == std::vector<Vec3>{{0.1, 0.2, 0.3}, {0.4, 0.5, 0.6}});
    CHECK(fibers[1].points == std::vector<Vec3>{{1, 2, 0}, {1, 3, 0}});
    CHECK(fibers[1].velocities == std::vector<Vec3>{{0, 0, 0}, {-1, -1, -1}});
    CHECK(fibers[0].label == file.string() + ": fiber 7 (line 2)");
    CHECK(fibers[1].label == file.string() + ": fiber 3 (line 7)");
}

TEST_CASE("curve file: CSV without velocity columns has no velocities") {
    const TempDir dir;
    const auto fibers = read_curve_file(dir.write("plain.CSV", "fiber,x,y,z\n1,0,0,0\n1,0,0,2\n"));
    REQUIRE(fibers.size() == 1);
    CHECK(fibers[0].points == std::vector<Vec3>{{0, 0, 0}, {0, 0, 2}});
    CHECK(fibers[0].velocities.empty());
}

TEST_CASE("curve file: every bad input names the file, the line and the bad value") {
    struct Case {
        const char* name;
        const char* text;
        std::vector<std::string> fragments;  // besides the file name
    };
    const std::vector<Case> cases = {
        {"empty.txt", "", {"no points"}},
        {"comments.txt", "# nothing\n\n#\n", {"no points"}},
        {"empty.csv", "\n", {"empty file", "fiber,x,y,z"}},
        {"header_only.csv", "fiber,x,y,z\n", {"no points"}},
        {"word.txt", "0 0 0\n1 0 0\n1 abc 0\n", {":3:", "'abc'", "not a number"}},
        {"nan.txt", "0 0 0\nnan 0 0\n", {":2:", "coordinate 'nan' is not a finite number"}},
        {"inf.txt", "0 0 0\n1 -inf 0\n", {":2:", "'-inf'", "not a finite number"}},
        {"huge.txt", "0 0 0\n1 0 1e999\n", {":2:", "'1e999'", "not a finite number"}},
        {"two.txt", "0 0 0\n1 0\n", {":2:", "expected 3 values", "found 2", "'1 0'"}},
        {"six.txt", "0 0 0 1 1 1\n", {":1:", "found 6", ".csv"}},
        {"single.txt", "0 0 0\n1 0 0\n\n2 2 2\n2 2 2\n", {":4:", "fiber 2", "one distinct point"}},
        {"single.csv",
         "fiber,x,y,z\n1,0,0,0\n1,1,0,0\n2,5,5,5\n",
         {":4:", "fiber 2", "one distinct"}},
        {"columns.csv", "fiber,x,y,z\n1,0,0,0\n1,1,0\n", {":3:", "expected 4", "found 3"}},
        {"header.csv",
         "id,x,y,z\n1,0,0,0\n",
         {":1:", "fiber,x,y,z", "missing fiber", "'id,x,y,z'"}},
        {"xyz.csv", "fiber,x\n", {":1:", "missing y,z", "'fiber,x'"}},
        {"partial_v.csv", "fiber,x,y,z,vx,vy\n", {":1:", "only some of vx,vy,vz", "vx,vy,vz"}},
        {"twice.csv", "fiber,x,y,x,z\n", {":1:", "column 'x' appears twice"}},
        {"word.csv", "fiber,x,y,z\n1,0,0,0\n1,0,zero,0\n", {":3:", "'zero'", "not a number"}},
        {"blank_field.csv", "fiber,x,y,z\n1,0,,0\n", {":2:", "coordinate ''", "not a number"}},
        {"v_nan.csv",
         "fiber,x,y,z,vx,vy,vz\n1,0,0,0,0,0,0\n1,1,0,0,0,NaN,0\n",
         {":3:", "velocity 'NaN' is not a finite number"}},
        {"unsorted.csv",
         "fiber,x,y,z\n1,0,0,0\n1,1,0,0\n2,0,1,0\n2,1,1,0\n1,2,0,0\n",
         {":6:", "fiber 1", "appears again"}},
        {"no_fiber.csv", "fiber,x,y,z\n,0,0,0\n", {":2:", "fiber value is empty"}},
    };
    const TempDir dir;
    for (const auto& c : cases) {
        INFO(c.name);
        const auto file = dir.write(c.name, c.text);
        CHECK_THROWS_AS(read_curve_file(file), GeometryError);
        CHECK_THROWS_WITH(read_curve_file(file), Contains(file.string()));
        for (const auto& fragment : c.fragments) {
            CHECK_THROWS_WITH(read_curve_file(file), Contains(fragment));
        }
    }
}

TEST_CASE("curve file: a missing, a directory or an unreadable file is refused") {
    const TempDir dir;
    const auto missing = dir.path / "missing.txt";
    CHECK_THROWS_WITH(read_curve_file(missing),
                      "cannot open '" + missing.string() + "': no such file");
    CHECK_THROWS_WITH(read_curve_file(dir.path),
                      Contains("cannot read '" + dir.path.string()) && Contains("directory"));

    const auto locked = dir.write("locked.txt", "0 0 0\n1 0 0\n");
    std::filesystem::permissions(locked, std::filesystem::perms::none);
    if (std::ifstream(locked)) {
        WARN("running with permission to read any file (root): the unreadable case is skipped");
    } else {
        CHECK_THROWS_WITH(read_curve_file(locked),
                          Contains("cannot read '" + locked.string() + "'"));
    }
}

TEST_CASE("curve file: radius, spin and material columns are read per vertex") {
    const TempDir dir;
    const auto file = dir.write("tapered.csv",
                                "fiber,x,y,z,radius,wz,wx,wy,Material\n"
                                "1,0,0,0,0.002,3,1,2,glass\n"
                                "1,1,0,0,0.001,6,4,5,steel\n");
    const auto fibers = read_curve_file(file);
    REQUIRE(fibers.size() == 1);
    CHECK(fibers[0].radii == std::vector<double>{0.002, 0.001});
    CHECK(fibers[0].angular_velocities == std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}});
    CHECK(fibers[0].materials == std::vector<std::string>{"glass", "steel"});
    CHECK(fibers[0].lines == std::vector<std::size_t>{2, 3});
    CHECK(fibers[0].velocities.empty());
}

TEST_CASE("curve file: bad radius, spin and material values name the file, line and value") {
    struct Case {
        const char* name;
        const char* text;
        std::vector<std::string> fragments;
    };
    const std::vector<Case> cases = {
        {"negative.csv",
         "fiber,x,y,z,radius\n1,0,0,0,0.1\n1,1,0,0,-0.002\n",
         {":3:", "radius -0.002 m must be positive"}},
        {"zero.csv", "fiber,x,y,z,radius\n1,0,0,0,0\n", {":2:", "radius 0 m must be positive"}},
        {"word.csv",
         "fiber,x,y,z,radius\n1,0,0,0,thick\n",
         {":2:", "radius 'thick' is not a number"}},
        {"nan_w.csv",
         "fiber,x,y,z,wx,wy,wz\n1,0,0,0,0,nan,0\n",
         {":2:", "angular velocity 'nan' is not a finite number"}},
        {"partial_w.csv", "fiber,x,y,z,wx,wz\n", {":1:", "only some of wx,wy,wz"}},
        {"material.csv", "fiber,x,y,z,material\n1,0,0,0,\n", {":2:", "material value is empty"}},
        {"twice.csv", "fiber,x,y,z,radius,RADIUS\n", {":1:", "column 'radius' appears twice"}},
    };
    const TempDir dir;
    for (const auto& c : cases) {
        INFO(c.name);
        const auto file = dir.write(c.name, c.text);
        CHECK_THROWS_AS(read_curve_file(file), GeometryError);
        // "file:line:" then the value and what is wrong.
        CHECK_THROWS_WITH(read_curve_file(file),
                          Contains(file.string() + c.fragments[0]) && Contains(c.fragments[1]));
    }
}

TEST_CASE("sphere file: one sphere a row, optional columns default to nothing") {
    const TempDir dir;
    const auto file = dir.write("bed.csv",
                                "x,y,z,radius,vx,vy,vz,wx,wy,wz,material\n"
                                "0,0,1,0.002,1,2,3,4,5,6,glass\n"
                                "# a comment\n"
                                "1,0,1,0.003,0,0,0,0,0,0,steel\n");
    const auto spheres = read_sphere_file(file);
    REQUIRE(spheres.size() == 2);
    CHECK(spheres[0].x == Vec3(0, 0, 1));
    CHECK(spheres[0].v == Vec3(1, 2, 3));
    CHECK(spheres[0].omega == Vec3(4, 5, 6));
    CHECK(spheres[0].radius == 0.002);
    CHECK(spheres[0].material == "glass");
    CHECK(spheres[1].line == 4);
    const auto plain = read_sphere_file(dir.write("plain.csv", "z,y,x\n3,2,1\n"));
    REQUIRE(plain.size() == 1);
    CHECK(plain[0].x == Vec3(1, 2, 3));
    CHECK(plain[0].v == Vec3::Zero());
    CHECK(plain[0].omega == Vec3::Zero());
    CHECK_FALSE(plain[0].radius);
    CHECK_FALSE(plain[0].material);

    for (const auto& [name, text, fragment] : std::vector<std::array<std::string, 3>>{
             {"empty.csv", "", "empty file; expected a header naming the columns x,y,z"},
             {"header.csv", "x,y,z\n", "no spheres found"},
             {"missing.csv", "x,y,radius\n", ":1: the header must name the columns x,y,z"},
             {"negative.csv", "x,y,z,radius\n0,0,0,-1\n", ":2: radius -1 m must be positive"},
             {"word.csv", "x,y,z\n0,a,0\n", ":2: coordinate 'a' is not a number"},
         }) {
        INFO(name);
        const auto bad = dir.write(name, text);
        CHECK_THROWS_WITH(read_sphere_file(bad), Contains(bad.string()) && Contains(fragment));
    }
}
