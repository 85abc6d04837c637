#include "geometry/mesh_file.hpp"

#include <gmsh.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>

#include "geometry/gmsh_session.hpp"
#include "geometry/mesh_query.hpp"

using namespace fiberdem;
using namespace fiberdem::geometry;
using Catch::Matchers::Contains;

namespace {

std::filesystem::path scratch() {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("fiberdem-triangle-mesh-test-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    return dir;
}

/// The 12 triangles of the cube [c - a/2, c + a/2]^3 as point triples, all wound outwards
/// except those listed in `reversed`.
std::vector<std::array<Vec3, 3>> cube(const Vec3& c, double a, std::vector<int> reversed = {}) {
    const auto v = [&](int i, int j, int k) {
        return Vec3(c.x() + a * (i - 0.5), c.y() + a * (j - 0.5), c.z() + a * (k - 0.5));
    };
    // Each face as a quad wound counter-clockwise seen from outside.
    const std::array<std::array<Vec3, 4>, 6> faces{{
        {v(0, 0, 0), v(0, 1, 0), v(1, 1, 0), v(1, 0, 0)},  // z = 0
        {v(0, 0, 1), v(1, 0, 1), v(1, 1, 1), v(0, 1, 1)},  // z = 1
        {v(0, 0, 0), v(1, 0, 0), v(1, 0, 1), v(0, 0, 1)},  // y = 0
        {v(0, 1, 0), v(0, 1, 1), v(1, 1, 1), v(1, 1, 0)},  // y = 1
        {v(0, 0, 0), v(0, 0, 1), v(0, 1, 1), v(0, 1, 0)},  // x = 0
        {v(1, 0, 0), v(1, 1, 0), v(1, 1, 1), v(1, 0, 1)},  // x = 1
    }};
    std::vector<std::array<Vec3, 3>> out;
    for (const auto& f : faces) {
        out.push_back({f[0], f[1], f[2]});
        out.push_back({f[0], f[2], f[3]});
    }
    for (const int t : reversed) std::swap(out[std::size_t(t)][1], out[std::size_t(t)][2]);
    return out;
}

void write_ascii_stl(const std::filesystem::path& file,
                     const std::vector<std::array<Vec3, 3>>& triangles) {
    std::ofstream out(file);
    out.precision(17);
    out << "solid test\n";
    for (const auto& t : triangles) {
        out << "  facet normal 0 0 0\n    outer loop\n";
        for (const Vec3& x : t)
            out << "      vertex " << x.x() << " " << x.y() << " " << x.z() << "\n";
        out << "    endloop\n  endfacet\n";
    }
    out << "endsolid test\n";
}

void write_binary_stl(const std::filesystem::path& file,
                      const std::vector<std::array<Vec3, 3>>& triangles) {
    std::ofstream out(file, std::ios::binary);
    char header[80] = "solid but binary";  // a binary header may start with "solid"
    out.write(header, 80);
    const std::uint32_t n = std::uint32_t(triangles.size());
    out.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : triangles) {
        float f[12] = {0, 0, 0};
        for (int v = 0; v < 3; ++v)
            for (int k = 0; k < 3; ++k) f[3 + 3 * v + k] = float(t[std::size_t(v)][k]);
        out.write(reinterpret_cast<const char*>(f), 48);
        const std::uint16_t attribute = 0;
        out.write(reinterpret_cast<const char*>(&attribute), 2);
    }
}

/// Every triangle's normal points towards `inside` (true) or away from it.
bool all_normals_towards(const TriangleMesh& m, const Vec3& centre, bool towards) {
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        const auto& tri = m.triangles[t];
        const Vec3 g = (m.vertices[std::size_t(tri[0])] + m.vertices[std::size_t(tri[1])] +
                        m.vertices[std::size_t(tri[2])]) /
                       3.0;
        if (((centre - g).dot(triangle_normal(m, t)) > 0.0) != towards) return false;
    }
    return true;
}

}  // namespace

TEST_CASE("triangle mesh: an STL cube with reversed facets gets inward normals") {
    const auto dir = scratch();
    const auto triangles = cube(Vec3(1, 2, 3), 0.5, {1, 4, 7, 10});
    write_ascii_stl(dir / "cube.stl", triangles);
    write_binary_stl(dir / "cube_binary.stl", triangles);
    for (const auto* name : {"cube.stl", "cube_binary.stl"}) {
        INFO(name);
        OrientationReport report;
        const TriangleMesh m = read_triangle_mesh(dir / name, {}, &report);
        CHECK(m.vertices.size() == 8);  // shared vertices merged
        CHECK(m.triangles.size() == 12);
        CHECK(report.components == 1);
        CHECK(report.closed_components == 1);
        // The spheres are inside the closed cube: normals inward, signed volume -a^3.
        CHECK(signed_volume(m) == Approx(-0.125).epsilon(1e-12));
        CHECK(all_normals_towards(m, Vec3(1, 2, 3), true));
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("triangle mesh: an obstacle inside a container points its normals outwards") {
    const auto dir = scratch();
    auto triangles = cube(Vec3(0, 0, 0), 1.0, {0, 3});
    const auto inner = cube(Vec3(0.1, 0, 0), 0.2, {2, 5, 11});
    triangles.insert(triangles.end(), inner.begin(), inner.end());
    write_ascii_stl(dir / "nested.stl", triangles);
    OrientationReport report;
    TriangleMesh m = read_triangle_mesh(dir / "nested.stl", {}, &report);
    CHECK(report.components == 2);
    CHECK(report.closed_components == 2);
    // Container inwards (-1), obstacle outwards (+0.008): the domain lies between them.
    CHECK(signed_volume(m) == Approx(-1.0 + 0.008).epsilon(1e-12));
    TriangleMesh outer = m, obstacle = m;
    outer.triangles.resize(12);
    obstacle.triangles.erase(obstacle.triangles.begin(), obstacle.triangles.begin() + 12);
    CHECK(all_normals_towards(outer, Vec3(0, 0, 0), true));
    CHECK(all_normals_towards(obstacle, Vec3(0.1, 0, 0), false));
    flip_normals(m);
    CHECK(signed_volume(m) == Approx(1.0 - 0.008).epsilon(1e-12));
    std::filesystem::remove_all(dir);
}

TEST_CASE("triangle mesh: an open surface keeps the winding of most of its triangles") {
    // Four triangles of the unit square in z = 0; three are wound with +z normals.
    TriangleMesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}};
    m.triangles = {{0, 1, 4}, {1, 2, 4}, {2, 4, 3}, {3, 0, 4}};
    const OrientationReport report = orient_triangles(m, "square");
    CHECK(report.closed_components == 0);
    CHECK(report.flipped == 1);
    for (std::size_t t = 0; t < 4; ++t) CHECK(triangle_normal(m, t).z() == Approx(1.0));
}

TEST_CASE("triangle mesh: a gmsh box meshed from .geo and a physical surface from .msh") {
    const auto dir = scratch();
    {
        std::ofstream geo(dir / "box.geo");
        geo << "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 0.2, 0.1, 0.05};\n"
            << "Physical Surface(\"bottom\") = {5};\nPhysical Surface(\"all\") = {1:6};\n"
            << "Mesh.MeshSizeMax = 0.02;\n";
    }
    OrientationReport report;
    const TriangleMesh box = read_triangle_mesh(dir / "box.geo", {"all"}, &report);
    CHECK(report.closed_components == 1);
    // Flat faces are meshed exactly: the volume is the box's to round-off, normals inward.
    CHECK(signed_volume(box) == Approx(-0.2 * 0.1 * 0.05).epsilon(1e-12));
    CHECK(all_normals_towards(box, Vec3(0.1, 0.05, 0.025), true));

    // The same file meshed and written as MSH 4.1; its bottom face (z = 0) alone.
    {
        GmshSession session;
        session.open(dir / "box.geo");
        gmsh::model::mesh::generate(2);
        gmsh::write((dir / "box.msh").string());
    }
    const TriangleMesh bottom = read_triangle_mesh(dir / "box.msh", {"bottom"});
    double area = 0.0;
    for (std::size_t t = 0; t < bottom.triangles.size(); ++t) {
        const auto& tri = bottom.triangles[t];
        const Vec3& a = bottom.vertices[std::size_t(tri[0])];
        const Vec3 n = (bottom.vertices[std::size_t(tri[1])] - a)
                           .cross(bottom.vertices[std::size_t(tri[2])] - a);
        area += 0.5 * n.norm();
        CHECK(a.z() == 0.0);
        CHECK(std::abs(n.normalized().z()) == Approx(1.0));
    }
    CHECK(area == Approx(0.2 * 0.1).epsilon(1e-12));
    CHECK_THROWS_WITH(read_triangle_mesh(dir / "box.msh", {"top"}),
                      Contains("box.msh: no 2D physical group \"top\"; its 2D physical groups: "
                               "\"bottom\", \"all\""));
    std::filesystem::remove_all(dir);
}

TEST_CASE("triangle mesh: bad files are refused with the file and the problem") {
    const auto dir = scratch();
    std::ofstream(dir / "empty.stl").flush();
    CHECK_THROWS_WITH(read_triangle_mesh(dir / "empty.stl"),
                      Contains("empty.stl: the file is empty"));
    {
        std::ofstream out(dir / "two.stl");
        out << "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"
               "endfacet\nendsolid\n";
    }
    CHECK_THROWS_WITH(read_triangle_mesh(dir / "two.stl"),
                      Contains("two.stl:3: a facet loop has 2 vertices; STL needs 3"));
    std::ofstream(dir / "junk.stl") << "not an stl";
    CHECK_THROWS_WITH(read_triangle_mesh(dir / "junk.stl"),
                      Contains("junk.stl: neither an ASCII STL"));
    std::ofstream(dir / "mesh.obj") << "v 0 0 0";
    CHECK_THROWS_WITH(read_triangle_mesh(dir / "mesh.obj"),
                      Contains("unknown mesh format \".obj\"; valid: .stl, .msh, .geo"));
    CHECK_THROWS_WITH(read_triangle_mesh(dir / "none.stl"), Contains("none.stl: file not found"));
    std::filesystem::remove_all(dir);
}

TEST_CASE("mesh query: closest points, winding numbers and distances on a unit cube") {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    const auto closest = [&](const Vec3& p) { return closest_point_on_triangle(p, a, b, c).q; };
    CHECK((closest(Vec3(0.2, 0.3, 5)) - Vec3(0.2, 0.3, 0)).norm() <= 1e-16);  // face
    CHECK(closest(Vec3(0.5, -2, 1)) == Vec3(0.5, 0, 0));                      // edge
    CHECK(closest(Vec3(-1, -1, 0)) == a);                                     // vertex
    CHECK(closest(Vec3(1, 1, 0)).isApprox(Vec3(0.5, 0.5, 0)));

    TriangleMesh m;
    for (const auto& t : cube(Vec3(0, 0, 0), 1.0)) {
        const int base = int(m.vertices.size());
        m.vertices.insert(m.vertices.end(), t.begin(), t.end());
        m.triangles.push_back({base, base + 1, base + 2});
    }
    CHECK(winding_number(m, Vec3(0.1, 0.2, -0.3)) == Approx(1.0).epsilon(1e-12));  // outward
    CHECK(winding_number(m, Vec3(2, 0, 0)) == Approx(0.0).margin(1e-12));
    const MeshQuery q(m);
    CHECK(q.inside(Vec3(0.4, 0.4, 0.4)));
    CHECK_FALSE(q.inside(Vec3(0.6, 0, 0)));
    CHECK(q.closer_than(Vec3(0.3, 0, 0), 0.21));  // 0.2 from the face x = 0.5
    CHECK_FALSE(q.closer_than(Vec3(0.3, 0, 0), 0.19));
    CHECK_FALSE(q.closer_than(Vec3(0, 0, 0), 0.49));
}
