// Where a sphere touches a wall (plane_contact_point, MeshWallTerm::contact_points), against
// hand-computed points: a rectangle's face from either side, its edge and its corner, a plane
// as a half space; a box's face, edge and corner each found once however many triangles share
// them, at the distance and along the normal of the analytic box.

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "lib/wall/mesh_wall.hpp"
#include "lib/wall/plane_wall.hpp"
#include "tests/lib/wall/mesh_support.hpp"

using namespace fiberdem;

namespace {

const ContactMaterial steel{2e11, 0.3, 0.5, 0.5};

/// The rectangle of half sizes 2 mm (along x) and 1 mm (along y) in the plane z = 0, centred at
/// the origin, where it stands.
PlaneWall plate() {
    return rectangle_wall(Vec3::Zero(), Vec3(0.0, 0.0, 1.0), Vec3(1.0, 0.0, 0.0), 2e-3, 1e-3,
                          steel);
}
PlaneWallTerm::Now at_rest(const PlaneWall& w) {
    return {w.point, w.normal, w.axis, w.normal.cross(w.axis)};
}

}  // namespace

TEST_CASE("wall contact point: a rectangle's face, edge and corner, a plane's half space",
          "[wall][contact-point]") {
    const PlaneWall w = plate();
    const auto now = at_rest(w);
    constexpr double r = 0.5e-3;
    // Above the face: the normal is +z, the overlap r - h.
    auto c = plane_contact_point<true>(w, now, Vec3(1e-3, 0.5e-3, 0.4e-3), r);
    CHECK(c.delta == Approx(0.1e-3).epsilon(1e-12));
    CHECK(c.n == Vec3(0.0, 0.0, 1.0));
    // Below it (two-sided): -z.
    c = plane_contact_point<true>(w, now, Vec3(1e-3, 0.5e-3, -0.3e-3), r);
    CHECK(c.delta == Approx(0.2e-3).epsilon(1e-12));
    CHECK(c.n == Vec3(0.0, 0.0, -1.0));
    // Beside the edge x = 2 mm, 0.3 mm out and 0.45 mm up: distance 0.54 mm, no contact;
    // 0.3 mm out and 0.3 mm up: distance 0.3 sqrt(2) mm along (1, 0, 1) / sqrt(2).
    c = plane_contact_point<true>(w, now, Vec3(2.3e-3, 0.0, 0.45e-3), r);
    CHECK(c.delta <= 0.0);
    c = plane_contact_point<true>(w, now, Vec3(2.3e-3, 0.0, 0.3e-3), r);
    CHECK(c.delta == Approx(r - 0.3e-3 * std::sqrt(2.0)).epsilon(1e-12));
    CHECK(c.n.isApprox(Vec3(1.0, 0.0, 1.0).normalized(), 1e-12));
    // Off the corner (2, 1, 0) mm by (0.2, 0.2, 0.1) mm: distance 0.3 mm.
    c = plane_contact_point<true>(w, now, Vec3(2.2e-3, 1.2e-3, 0.1e-3), r);
    CHECK(c.delta == Approx(0.2e-3).epsilon(1e-12));
    CHECK(c.n.isApprox(Vec3(2.0, 2.0, 1.0) / 3.0, 1e-12));
    // Far beside the rectangle: no contact, however close to its plane.
    CHECK(plane_contact_point<true>(w, now, Vec3(5e-3, 0.0, 0.0), r).delta <= 0.0);
    // An infinite plane is a half space: a centre 1 mm below it overlaps by r + 1 mm.
    const PlaneWall floor{Vec3::Zero(), Vec3(0.0, 0.0, 1.0), steel};
    c = plane_contact_point<false>(floor, at_rest(floor), Vec3(7.0, -3.0, -1e-3), r);
    CHECK(c.delta == Approx(1.5e-3).epsilon(1e-12));
    CHECK(c.n == Vec3(0.0, 0.0, 1.0));
}

TEST_CASE("wall contact point: a box's face, edge and corner, each found once",
          "[wall][contact-point]") {
    // The inside of the box [0, 10 mm]^3 (normals inward), two triangles per face.
    const MeshWallTerm term(
        {MeshWall{test::box_mesh(Vec3::Zero(), Vec3::Constant(10e-3), false), steel}}, {steel},
        1.0);
    constexpr double r = 1e-3;
    struct Case {
        Vec3 x;
        std::size_t points;
        double dist;  // to each point [m]
    };
    // Centre 0.6 mm from the face x = 0 (on a face diagonal, where two triangles meet): one
    // point. Near the edge x = y = 0: the two faces. In the corner: the three faces. The sphere
    // inside the box touches faces only, never the edge or corner itself (those are farther).
    for (const Case& k :
         {Case{Vec3(0.6e-3, 5e-3, 5e-3), 1, 0.6e-3}, Case{Vec3(0.6e-3, 0.6e-3, 5.3e-3), 2, 0.6e-3},
          Case{Vec3(0.6e-3, 0.6e-3, 0.6e-3), 3, 0.6e-3}, Case{Vec3(5e-3, 5e-3, 5e-3), 0, 0.0}}) {
        const std::vector<MeshContactPoint> found = term.contact_points(0, k.x, r);
        REQUIRE(found.size() == k.points);
        for (const MeshContactPoint& c : found) {
            CHECK(std::sqrt(c.dist2) == Approx(k.dist).epsilon(1e-12));
            // The closest point lies on a face of the box, straight below the centre.
            const Vec3 d = k.x - c.q;
            CHECK(((std::abs(d.x()) < 1e-15) + (std::abs(d.y()) < 1e-15) +
                   (std::abs(d.z()) < 1e-15)) == 2);
        }
    }
    // The outside of a box: beside an edge, the edge itself (one point); off a corner, the
    // vertex (one point, shared by six triangles).
    const MeshWallTerm outside(
        {MeshWall{test::box_mesh(Vec3::Zero(), Vec3::Constant(10e-3), true), steel}}, {steel}, 1.0);
    auto found = outside.contact_points(0, Vec3(-0.5e-3, -0.5e-3, 5e-3), r);
    REQUIRE(found.size() == 1);
    CHECK(std::sqrt(found[0].dist2) == Approx(0.5e-3 * std::sqrt(2.0)).epsilon(1e-12));
    CHECK(found[0].q.isApprox(Vec3(0.0, 0.0, 5e-3), 1e-12));
    found = outside.contact_points(0, Vec3(-0.4e-3, -0.4e-3, -0.4e-3), r);
    REQUIRE(found.size() == 1);
    CHECK(std::sqrt(found[0].dist2) == Approx(0.4e-3 * std::sqrt(3.0)).epsilon(1e-12));
    CHECK(found[0].q.norm() < 1e-15);
}
