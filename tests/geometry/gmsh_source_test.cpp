#include "geometry/gmsh_source.hpp"

#include <gmsh.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>

#include "geometry/gmsh_session.hpp"

using namespace fiberdem;
using namespace fiberdem::geometry;
using Catch::Matchers::Contains;

namespace {

const std::filesystem::path data = FIBERDEM_GEOMETRY_TEST_DATA;

/// A fresh scratch folder per process.
std::filesystem::path scratch() {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("fiberdem-gmsh-source-test-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    return dir;
}

/// The helix of tests/geometry/data/helix.geo: x = (R cos phi, R sin phi, c phi).
struct Helix {
    double R = 0.01, c = 0.005 / (2.0 * pi), turns = 3;
    double length() const { return turns * 2.0 * pi * std::sqrt(R * R + c * c); }
    double curvature() const { return R / (R * R + c * c); }
    /// Distance from x to the helix [m] (Newton on the nearest parameter, from phi = z / c).
    double distance(const Vec3& x) const {
        double phi = x.z() / c;
        for (int k = 0; k < 30; ++k) {
            const Vec3 h(R * std::cos(phi), R * std::sin(phi), c * phi);
            const Vec3 d(-R * std::sin(phi), R * std::cos(phi), c);
            const Vec3 dd(-R * std::cos(phi), -R * std::sin(phi), 0);
            phi -= (h - x).dot(d) / (d.dot(d) + (h - x).dot(dd));
        }
        return (Vec3(R * std::cos(phi), R * std::sin(phi), c * phi) - x).norm();
    }
};

struct Figures {
    double max_chord_error = 0.0;     ///< max |chord - s_0| / s_0
    double max_helix_distance = 0.0;  ///< max distance of a centre to the analytic helix [m]
};

Figures measure(const SphereChain& chain, double s_0, const Helix& h) {
    Figures f;
    for (std::size_t k = 0; k < chain.centres.size(); ++k) {
        f.max_helix_distance = std::max(f.max_helix_distance, h.distance(chain.centres[k]));
        if (k > 0) {
            const double chord = (chain.centres[k] - chain.centres[k - 1]).norm();
            f.max_chord_error = std::max(f.max_chord_error, std::abs(chord - s_0) / s_0);
        }
    }
    return f;
}

/// Meshes helix.geo in 1D with second-order elements of size h [m], writes it as MSH `version`
/// and returns the largest distance between consecutive nodes [m] (the polyline's chord).
double write_helix_msh(const std::filesystem::path& file, double version, double h) {
    GmshSession session;
    session.open(data / "helix.geo");
    gmsh::option::setNumber("Mesh.MeshSizeMin", h);
    gmsh::option::setNumber("Mesh.MeshSizeMax", h);
    gmsh::model::mesh::generate(1);
    gmsh::model::mesh::setOrder(2);
    gmsh::option::setNumber("Mesh.MshFileVersion", version);
    gmsh::option::setNumber("Mesh.Binary", 0);
    gmsh::write(file.string());
    std::vector<std::size_t> tags;
    std::vector<double> x, u;
    gmsh::model::mesh::getNodes(tags, x, u, 1, 1, true, true);
    std::vector<std::pair<double, Vec3>> nodes;
    for (std::size_t n = 0; n < tags.size(); ++n)
        nodes.emplace_back(u[n], Vec3(x[3 * n], x[3 * n + 1], x[3 * n + 2]));
    std::sort(nodes.begin(), nodes.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    double h_max = 0.0;
    for (std::size_t n = 1; n < nodes.size(); ++n)
        h_max = std::max(h_max, (nodes[n].second - nodes[n - 1].second).norm());
    return h_max;
}

}  // namespace

TEST_CASE("gmsh source: a helix in a .geo is sampled on the CAD curve", "[figures]") {
    const Helix h;
    const double s_0 = 1e-3;
    const auto fibers = read_gmsh_fibers(data / "helix.geo", {{"helix", s_0, Fit::spacing}});
    REQUIRE(fibers.size() == 1);
    const SphereChain& chain = fibers[0].chain;
    CHECK(fibers[0].label ==
          (data / "helix.geo").string() + ": group \"helix\": fiber 1 (curve 1)");
    // The chain covers the helix up to less than one spacing.
    CHECK(chain.centres.size() == std::size_t(h.length() / s_0 * (1 - 1e-6)) + 1);
    CHECK_FALSE(chain.closed);
    const Figures f = measure(chain, s_0, h);
    WARN(".geo helix: max |chord - s_0| / s_0 = "
         << f.max_chord_error << ", max distance to the analytic helix = " << f.max_helix_distance
         << " m = " << f.max_helix_distance / h.length() << " L");
    // Issue 3: on the analytic helix within 1e-9 of its length, chords s_0 within 1e-9.
    CHECK(f.max_helix_distance <= 1e-9 * h.length());
    CHECK(f.max_chord_error <= 1e-9);
}

TEST_CASE("gmsh source: the same helix from .msh 2.2 and 4.1 with second-order elements",
          "[figures]") {
    const Helix h;
    const double s_0 = 1e-3, size = 0.25e-3;
    const auto dir = scratch();
    for (const double version : {2.2, 4.1}) {
        const auto file = dir / ("helix_" + std::to_string(int(version * 10)) + ".msh");
        const double h_nodes = write_helix_msh(file, version, size);
        // The polyline through the nodes is off the curve by up to its sagitta kappa h^2 / 8.
        const double sagitta = h.curvature() * h_nodes * h_nodes / 8.0;
        const auto fibers = read_gmsh_fibers(file, {{"helix", s_0, Fit::spacing}});
        REQUIRE(fibers.size() == 1);
        const Figures f = measure(fibers[0].chain, s_0, h);
        WARN(".msh " << version << " (second order, size " << size
                     << " m): max |chord - s_0| / s_0 = " << f.max_chord_error
                     << ", max distance to the analytic helix = " << f.max_helix_distance
                     << " m (polyline sagitta " << sagitta << " m)");
        CHECK(fibers[0].chain.centres.size() == std::size_t(h.length() / s_0 * (1 - 1e-6)) + 1);
        CHECK(f.max_helix_distance <= sagitta);
        CHECK(f.max_chord_error <= 1e-9);
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("gmsh source: built-in kernel, four arcs give a closed ring and a line its spheres") {
    const double R = 0.02;
    const auto fibers = read_gmsh_fibers(data / "kernels_builtin.geo",
                                         {{"ring", 1e-3, Fit::length}, {"line", 1e-3}});
    REQUIRE(fibers.size() == 2);
    const SphereChain& ring = fibers[0].chain;
    CHECK(ring.closed);
    // 2 pi R / s_0 = 125.66 rounds to 126 equal chords, closing chord included.
    REQUIRE(ring.centres.size() == 126);
    CHECK(ring.spacing == Approx(2 * R * std::sin(pi / 126)).epsilon(1e-12));
    for (std::size_t k = 0; k < ring.centres.size(); ++k) {
        const Vec3& x = ring.centres[k];
        CHECK(std::abs(Vec3(x.x(), x.y(), 0).norm() - R) <= 1e-15);
        CHECK(x.z() == 0.0);
        const Vec3& next = ring.centres[(k + 1) % ring.centres.size()];
        CHECK((next - x).norm() == Approx(ring.spacing).epsilon(1e-12));
    }
    CHECK(ring.centres[0] == Vec3(R, 0, 0));  // the start of the smallest curve
    CHECK(fibers[0].label.find("fiber 1 (curves 1, 3, 2 and 4)") != std::string::npos);
    // The 30 mm line: 31 spheres exactly 1 mm apart.
    const SphereChain& line = fibers[1].chain;
    REQUIRE(line.centres.size() == 31);
    for (std::size_t k = 0; k < 31; ++k)
        CHECK((line.centres[k] - Vec3(0.05, 0, 1e-3 * double(k))).norm() <= 1e-15);
}

TEST_CASE("gmsh source: OpenCASCADE circles with parameter ranges [0, 2 pi] and [4.28, 5.98]") {
    const double s_0 = 1e-3;
    const auto fibers =
        read_gmsh_fibers(data / "kernels_occ.geo", {{"circle", s_0, Fit::length}, {"arc", s_0}});
    REQUIRE(fibers.size() == 2);
    const SphereChain& circle = fibers[0].chain;
    CHECK(circle.closed);
    REQUIRE(circle.centres.size() == 126);
    for (const Vec3& x : circle.centres) {
        CHECK(std::abs(Vec3(x.x(), x.y(), 0).norm() - 0.02) <= 1e-15);
        CHECK(x.z() == Approx(0.01).margin(1e-16));
    }
    // The arc: radius 30 mm over 1.7 rad; theta = 2 asin(s_0 / 2R) per chord.
    const SphereChain& arc = fibers[1].chain;
    const double R = 0.03, theta = 2 * std::asin(s_0 / (2 * R));
    REQUIRE(arc.centres.size() == std::size_t(1.7 / theta) + 1);
    for (std::size_t k = 0; k < arc.centres.size(); ++k) {
        const Vec3& x = arc.centres[k];
        CHECK(std::abs(Vec3(x.x(), x.y(), 0).norm() - R) <= 1e-15);
        if (k > 0) CHECK((x - arc.centres[k - 1]).norm() == Approx(s_0).epsilon(1e-13));
    }
    CHECK(arc.dropped_length ==
          Approx(R * (1.7 - double(arc.centres.size() - 1) * theta)).epsilon(1e-9));
}

TEST_CASE("gmsh source: a first-order .msh circle becomes a ring through its nodes") {
    // A 12-gon of side 1 mm written by hand: a ring of 12 spheres exactly at the nodes.
    const auto dir = scratch();
    const auto file = dir / "polygon.msh";
    const double R = 0.5e-3 / std::sin(pi / 12);
    {
        std::ofstream out(file);
        out.precision(17);
        out << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n12\n";
        for (int k = 0; k < 12; ++k)
            out << k + 1 << " " << R * std::cos(2 * pi * k / 12) << " "
                << R * std::sin(2 * pi * k / 12) << " 0\n";
        out << "$EndNodes\n$Elements\n12\n";
        for (int k = 0; k < 12; ++k)
            out << k + 1 << " 1 2 0 1 " << k + 1 << " " << (k + 1) % 12 + 1 << "\n";
        out << "$EndElements\n";
    }
    const auto fibers = read_gmsh_fibers(file, {{"", 1e-3, Fit::spacing}});
    REQUIRE(fibers.size() == 1);
    CHECK(fibers[0].chain.closed);
    REQUIRE(fibers[0].chain.centres.size() == 12);
    for (int k = 0; k < 12; ++k) {
        const Vec3 node(R * std::cos(2 * pi * k / 12), R * std::sin(2 * pi * k / 12), 0);
        CHECK((fibers[0].chain.centres[std::size_t(k)] - node).norm() <= 1e-18);
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("gmsh source: four curve entities of one .msh group join into one closed ring") {
    // kernels_builtin.geo meshed with second-order elements: the four arcs of "ring" are four
    // curve entities; their end nodes are shared, so the group is one closed loop.
    const auto dir = scratch();
    const auto file = dir / "ring.msh";
    {
        GmshSession session;
        session.open(data / "kernels_builtin.geo");
        gmsh::option::setNumber("Mesh.MeshSizeMax", 2e-3);
        gmsh::model::mesh::generate(1);
        gmsh::model::mesh::setOrder(2);
        gmsh::option::setNumber("Mesh.MshFileVersion", 2.2);
        gmsh::write(file.string());
    }
    const auto fibers = read_gmsh_fibers(file, {{"ring", 1e-3, Fit::length}});
    REQUIRE(fibers.size() == 1);
    const SphereChain& ring = fibers[0].chain;
    CHECK(ring.closed);
    CHECK(ring.centres.size() == 126);  // 2 pi R / s_0 = 125.66 equal chords, as from the .geo
    double off_circle = 0.0;
    for (std::size_t k = 0; k < ring.centres.size(); ++k) {
        off_circle = std::max(off_circle, std::abs(ring.centres[k].norm() - 0.02));
        const Vec3& next = ring.centres[(k + 1) % ring.centres.size()];
        CHECK((next - ring.centres[k]).norm() == Approx(ring.spacing).epsilon(1e-12));
    }
    // A quadratic element spanning theta = h / R = 0.1 rad of the circle is off it by up to
    // ~R theta^4 / 512 = 3.9e-9 m (the polyline through its nodes: R (theta/2)^2 / 8 = 6e-6 m).
    CHECK(off_circle <= 1e-8);
    std::filesystem::remove_all(dir);
}

TEST_CASE("gmsh source: bad input is refused with the file, group and what is wrong") {
    const auto dir = scratch();
    SECTION("a branching mesh names the group and the node") {
        CHECK_THROWS_WITH(read_gmsh_fibers(data / "tee.msh", {{"tee", 1e-3}}),
                          Contains("tee.msh: group \"tee\": node 2 at (0.01, 0, 0) is shared by 3 "
                                   "line elements (1, 2 and 3): a fiber cannot branch"));
    }
    SECTION("a missing group lists the groups of the file") {
        CHECK_THROWS_WITH(
            read_gmsh_fibers(data / "kernels_builtin.geo", {{"rings", 1e-3}}),
            Contains("kernels_builtin.geo: no 1D physical group \"rings\"; its 1D physical "
                     "groups: \"ring\", \"line\""));
    }
    SECTION("an empty file") {
        std::ofstream(dir / "empty.msh").flush();
        CHECK_THROWS_WITH(read_gmsh_fibers(dir / "empty.msh", {{"", 1e-3}}),
                          Contains("empty.msh: the file is empty"));
    }
    SECTION("a missing file") {
        CHECK_THROWS_WITH(read_gmsh_fibers(dir / "none.geo", {{"", 1e-3}}),
                          Contains("none.geo: file not found"));
    }
    SECTION("an unreadable file: not a mesh, a syntax error, a directory") {
        std::ofstream(dir / "junk.msh") << "this is not a mesh\n\x01\x02\x03\n";
        CHECK_THROWS_WITH(read_gmsh_fibers(dir / "junk.msh", {{"", 1e-3}}),
                          Contains("junk.msh: gmsh cannot read the file:"));
        std::ofstream(dir / "bad.geo") << "Point(1) = {0, 0, 0;\n";
        CHECK_THROWS_WITH(
            read_gmsh_fibers(dir / "bad.geo", {{"", 1e-3}}),
            Contains("bad.geo: gmsh cannot read the file:") && Contains("syntax error"));
        std::filesystem::create_directories(dir / "folder.geo");
        CHECK_THROWS_WITH(read_gmsh_fibers(dir / "folder.geo", {{"", 1e-3}}),
                          Contains("folder.geo: not a regular file"));
    }
    SECTION("a curve shorter than one spacing") {
        CHECK_THROWS_WITH(read_gmsh_fibers(data / "kernels_builtin.geo", {{"line", 0.05}}),
                          Contains("group \"line\": fiber 1 (curve 5): curve length 0.03 m is "
                                   "shorter than one spacing s_0 = 0.05 m"));
    }
    std::filesystem::remove_all(dir);
}
