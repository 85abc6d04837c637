#include "geometry/discretise.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>

using namespace fiberdem;
using namespace fiberdem::geometry;
using Catch::Matchers::Contains;

namespace {

/// Chords and positions are exact but for a few roundings per step.
constexpr double round_off = 1e-12;
/// A frame is built from unit vectors in a handful of operations.
constexpr double frame_round_off = 1e-14;

Centreline curve_of(std::vector<Vec3> points, bool closed = false) {
    Centreline c;
    c.points = std::move(points);
    c.closed = closed;
    c.label = "test.txt: fiber 1 (line 1)";
    return c;
}

/// n vertices on a circle of radius R [m] in the xy plane (closing segment not included).
std::vector<Vec3> circle(std::size_t n, double R) {
    std::vector<Vec3> p;
    for (std::size_t k = 0; k < n; ++k) {
        const double phi = 2.0 * pi * double(k) / double(n);
        p.emplace_back(R * std::cos(phi), R * std::sin(phi), 0.0);
    }
    return p;
}

/// n segments of an arc of radius R [m] and angle Phi [rad] in the xy plane, starting at the
/// origin along +x.
std::vector<Vec3> arc(std::size_t n, double R, double Phi) {
    std::vector<Vec3> p;
    for (std::size_t k = 0; k <= n; ++k) {
        const double phi = Phi * double(k) / double(n);
        p.emplace_back(R * std::sin(phi), R * (1.0 - std::cos(phi)), 0.0);
    }
    return p;
}

/// Distance from x to the polyline [m], and the arc length at the nearest point [m].
std::pair<double, double> project(const Vec3& x, const std::vector<Vec3>& p, bool closed) {
    double best = INFINITY, best_arc = 0.0, arc_start = 0.0;
    const std::size_t n_segments = closed ? p.size() : p.size() - 1;
    for (std::size_t k = 0; k < n_segments; ++k) {
        const Vec3& a = p[k];
        const Vec3 d = p[(k + 1) % p.size()] - a;
        const double u = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        const double distance = (a + u * d - x).norm();
        if (distance < best) best = distance, best_arc = arc_start + u * d.norm();
        arc_start += d.norm();
    }
    return {best, best_arc};
}

void check_chords(const SphereChain& chain, double s, double tolerance) {
    for (std::size_t k = 1; k < chain.centres.size(); ++k) {
        INFO("chord " << k);
        CHECK((chain.centres[k] - chain.centres[k - 1]).norm() ==
              Approx(s).epsilon(tolerance).margin(0));
    }
}

}  // namespace

TEST_CASE("discretise: a polyline with vertices s_0 apart gives exactly its vertices") {
    const double s_0 = 0.1;
    // 0.3 - 0.2 is 0.09999999999999998: the vertex tolerance must absorb such round-off.
    std::vector<Vec3> straight, zigzag{Vec3::Zero()};
    for (int k = 0; k <= 30; ++k) straight.emplace_back(k * s_0, 0.0, 0.0);
    for (int k = 1; k <= 30; ++k) {
        const Vec3 step = k % 3 == 0   ? Vec3(s_0, 0, 0)
                          : k % 3 == 1 ? Vec3(0, s_0, 0)
                                       : Vec3(0, 0, -s_0);
        zigzag.push_back(zigzag.back() + step);
    }
    for (const auto& points : {straight, zigzag}) {
        const SphereChain chain = discretise(curve_of(points), s_0);
        REQUIRE(chain.centres.size() == points.size());
        for (std::size_t k = 0; k < points.size(); ++k) {
            INFO("centre " << k);
            CHECK(chain.centres[k] == points[k]);
        }
        CHECK(chain.dropped_length == Approx(0.0).margin(1e-15));
        CHECK(chain.spacing == s_0);
        CHECK(chain.velocities.empty());
        CHECK(chain.frames.size() == points.size());
    }
}

TEST_CASE(
    "discretise: a polyline s_0 apart written with 9 or 12 significant digits keeps every vertex") {
    // A curved fiber far from the origin, its vertices exactly s_0 apart, then rounded as other
    // tools write them: each chord is off by up to ~1e-8 of the coordinates (9 digits), 1e-5 of
    // s_0 here, and the last vertex may fall short of the last cut.
    const double s_0 = 1.0e-3, R = 0.02;
    const Vec3 origin(0.731, -0.412, 0.259);
    const double dphi = 2.0 * std::asin(0.5 * s_0 / R);  // chord exactly s_0
    for (const int digits : {9, 12}) {
        std::vector<Vec3> points;
        for (int k = 0; k <= 40; ++k) {
            const Vec3 x = origin + Vec3(R * std::cos(k * dphi), R * std::sin(k * dphi), 0.0);
            Vec3 rounded;
            for (int c = 0; c < 3; ++c) {
                std::ostringstream text;
                text.precision(digits);
                text << x[c];
                rounded[c] = std::stod(text.str());
            }
            points.push_back(rounded);
        }
        INFO(digits << " digits");
        const SphereChain chain = discretise(curve_of(points), s_0);
        REQUIRE(chain.centres.size() == points.size());
        for (std::size_t k = 0; k < points.size(); ++k) CHECK(chain.centres[k] == points[k]);
    }
}

TEST_CASE("discretise: a segment 1.05 m long at s_0 = 0.1 m holds 11 centres and drops 0.05 m") {
    const SphereChain chain = discretise(curve_of({{0, 0, 0}, {1.05, 0, 0}}), 0.1);
    REQUIRE(chain.centres.size() == 11);
    for (std::size_t k = 0; k < 11; ++k)
        CHECK(chain.centres[k].x() == Approx(0.1 * k).margin(1e-15));
    CHECK(chain.dropped_length == Approx(1.05 - 10 * 0.1).margin(1e-15));
    check_chords(chain, 0.1, round_off);
}

TEST_CASE("discretise: on a 10000-vertex circle chords are s_0 and centres lie on the polyline") {
    const double R = 0.5, s_0 = 0.0123;
    const std::vector<Vec3> points = circle(10000, R);
    for (const bool closed : {false, true}) {
        INFO((closed ? "ring" : "open"));
        const Centreline curve = curve_of(points, closed);
        const SphereChain chain = discretise(curve, s_0);
        CHECK(chain.closed == closed);
        check_chords(chain, s_0, round_off);
        double last_arc = 0.0;
        for (const Vec3& x : chain.centres) {
            const auto [distance, arc_length] = project(x, points, closed);
            CHECK(distance < 1e-15);
            last_arc = arc_length;
        }
        // The circle subtends 2 asin(s_0 / 2R) per chord (the polygon shifts it by ~1e-8).
        const double theta = 2.0 * std::asin(s_0 / (2.0 * R));
        const double Phi = closed ? 2 * pi : 2 * pi * (1.0 - 1e-4);
        CHECK(chain.centres.size() == std::size_t(Phi / theta) + 1);
        CHECK(chain.dropped_length == Approx(curve.length() - last_arc).margin(1e-12));
        if (closed) CHECK((chain.centres.back() - chain.centres.front()).norm() < s_0);
    }
}

TEST_CASE("discretise: on a fine arc the dropped length is the arc beyond the last centre") {
    // A circle of radius R subtends theta = 2 asin(s_0 / 2R) per chord; 10^5 segments make
    // the polygon match the circle to ~1e-9 m.
    const double R = 1.0, Phi = 1.0, s_0 = 0.07;
    const SphereChain chain = discretise(curve_of(arc(100000, R, Phi)), s_0);
    const double theta = 2.0 * std::asin(s_0 / (2.0 * R));
    const std::size_t n = std::size_t(Phi / theta) + 1;
    REQUIRE(chain.centres.size() == n);
    CHECK(chain.dropped_length == Approx(R * (Phi - double(n - 1) * theta)).margin(1e-8));
    check_chords(chain, s_0, round_off);
}

TEST_CASE("discretise: Fit::length puts the last centre on the curve end") {
    SECTION("a segment stretched to 10 chords") {
        const SphereChain chain = discretise(curve_of({{0, 0, 0}, {1.03, 0, 0}}), 0.1, Fit::length);
        REQUIRE(chain.centres.size() == 11);
        CHECK(chain.spacing == Approx(0.103).epsilon(round_off));
        CHECK(chain.centres.back() == Vec3(1.03, 0, 0));
        check_chords(chain, chain.spacing, 1e-10);
    }
    SECTION("a segment squeezed to 11 chords") {
        const SphereChain chain = discretise(curve_of({{0, 0, 0}, {1.08, 0, 0}}), 0.1, Fit::length);
        REQUIRE(chain.centres.size() == 12);
        CHECK(chain.spacing == Approx(1.08 / 11).epsilon(round_off));
        check_chords(chain, chain.spacing, 1e-10);
    }
    SECTION("a coarse bent polyline") {
        const std::vector<Vec3> points{{0, 0, 0}, {0.3, 0.1, 0}, {0.5, 0.5, 0.2}, {0.4, 0.9, 0.3}};
        const double s_0 = 0.07;
        const SphereChain chain = discretise(curve_of(points), s_0, Fit::length);
        CHECK(chain.centres.front() == points.front());
        CHECK(chain.centres.back() == points.back());
        check_chords(chain, chain.spacing, 1e-10);
        CHECK(chain.dropped_length == 0.0);
        // Off s_0 by at most half a chord spread over all chords.
        const double n_chords = double(chain.centres.size() - 1);
        CHECK(std::abs(chain.spacing - s_0) <= 0.5 * s_0 / (n_chords - 0.5));
        for (const Vec3& x : chain.centres) CHECK(project(x, points, false).first < 1e-15);
    }
}

TEST_CASE("discretise: Fit::length closes a ring with a closing chord equal to the spacing") {
    SECTION("a 10000-vertex circle") {
        const double R = 0.5;
        const SphereChain chain = discretise(curve_of(circle(10000, R), true), 0.0123, Fit::length);
        const std::size_t m = chain.centres.size();
        CHECK(chain.closed);
        check_chords(chain, chain.spacing, 1e-10);
        CHECK((chain.centres.front() - chain.centres.back()).norm() ==
              Approx(chain.spacing).epsilon(1e-10));
        CHECK(chain.spacing == Approx(2.0 * R * std::sin(pi / double(m))).epsilon(1e-7));
    }
    SECTION("a unit square") {
        const SphereChain chain = discretise(
            curve_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, true), 0.3, Fit::length);
        CHECK(chain.centres.size() >= 12);
        check_chords(chain, chain.spacing, 1e-10);
        CHECK((chain.centres.front() - chain.centres.back()).norm() ==
              Approx(chain.spacing).epsilon(1e-10));
    }
}

TEST_CASE("discretise: a curve shorter than one spacing is refused") {
    const Centreline short_segment = curve_of({{0, 0, 0}, {0.05, 0, 0}});
    for (const Fit fit : {Fit::spacing, Fit::length}) {
        CHECK_THROWS_AS(discretise(short_segment, 0.1, fit), GeometryError);
        CHECK_THROWS_WITH(discretise(short_segment, 0.1, fit),
                          Contains("test.txt: fiber 1 (line 1)") && Contains("0.05 m") &&
                              Contains("shorter than one spacing s_0 = 0.1 m"));
    }
    // A curve longer than s_0 that never leaves the sphere around its start.
    const Centreline curled = curve_of({{0, 0, 0}, {0.09, 0, 0}, {0, 0.01, 0}});
    CHECK_THROWS_WITH(discretise(curled, 0.1), Contains("stays within one spacing s_0 = 0.1 m"));
    // A ring needs three spheres: around this triangle the walk is back at the start one
    // spacing after the second centre.
    const Centreline small_ring = curve_of({{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}}, true);
    CHECK_THROWS_WITH(
        discretise(small_ring, 0.12),
        Contains("ring of length 0.341421 m holds only 2 spheres") && Contains("at least three"));
    CHECK_THROWS_WITH(discretise(short_segment, -1.0), Contains("must be a positive number"));
}

TEST_CASE("discretise: velocities are interpolated linearly along the segments") {
    Centreline curve = curve_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}});
    curve.velocities = {{0, 0, 0}, {2, 0, 0}, {2, 0, 4}};
    const SphereChain chain = discretise(curve, 0.3);
    REQUIRE(chain.velocities.size() == chain.centres.size());
    for (std::size_t k = 0; k < chain.centres.size(); ++k) {
        const Vec3& x = chain.centres[k];
        // (2x, 0, 0) on the first segment, (2, 0, 4y) on the second.
        const Vec3 expected = x.y() == 0.0 ? Vec3(2 * x.x(), 0, 0) : Vec3(2, 0, 4 * x.y());
        CHECK((chain.velocities[k] - expected).norm() < 1e-14);
    }
}

TEST_CASE("rotation-minimising frames: body x is the chord tangent to round-off") {
    std::vector<Vec3> helix;
    for (int k = 0; k < 60; ++k) helix.emplace_back(std::cos(0.3 * k), std::sin(0.3 * k), 0.05 * k);
    for (const bool closed : {false, true}) {
        const std::vector<Quat> frames = rotation_minimising_frames(helix, closed);
        REQUIRE(frames.size() == helix.size());
        const std::size_t n = helix.size();
        for (std::size_t k = 0; k < n; ++k) {
            const Vec3& prev = k > 0 ? helix[k - 1] : helix[closed ? n - 1 : 0];
            const Vec3& next = k + 1 < n ? helix[k + 1] : helix[closed ? 0 : n - 1];
            const Vec3 T = (next - prev).normalized();
            CHECK((frames[k] * Vec3::UnitX() - T).norm() < frame_round_off);
            CHECK(std::abs(frames[k].norm() - 1.0) < frame_round_off);
        }
    }
}

TEST_CASE("rotation-minimising frames: a straight chain has one frame throughout") {
    const Vec3 direction = Vec3(1, -2, 3).normalized();
    std::vector<Vec3> points;
    for (int k = 0; k <= 5; ++k) points.push_back(0.7 * k * direction + Vec3(0.1, 0.2, 0.3));
    const SphereChain chain =
        discretise(curve_of({points.front(), points[2], points.back()}), 0.01);
    REQUIRE(chain.frames.size() == chain.centres.size());
    // The chord directions themselves carry the round-off of centres ~3 m from the origin,
    // ~eps * 3 m / 0.01 m; the frames add none of their own.
    const double chord_round_off = 1e-12;
    for (const Quat& q : chain.frames) {
        CHECK(q.angularDistance(chain.frames.front()) < chord_round_off);
        CHECK((q * Vec3::UnitX() - direction).norm() < chord_round_off);
    }
    // Along world x the frame is the identity.
    const auto along_x = rotation_minimising_frames({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, false);
    for (const Quat& q : along_x) CHECK(q.angularDistance(Quat::Identity()) == 0.0);
}

TEST_CASE("rotation-minimising frames: on a planar curve the plane normal is fixed in the body") {
    SECTION("an arc in the xy plane starting along x: body z is the normal") {
        const SphereChain chain = discretise(curve_of(arc(2000, 0.2, 4.0)), 0.01);
        for (const Quat& q : chain.frames) {
            CHECK((q * Vec3::UnitZ() - Vec3::UnitZ()).norm() < frame_round_off);
        }
    }
    SECTION("a ring in a tilted plane") {
        // A rotation-minimising frame turns about the plane normal only, so the normal keeps
        // its body coordinates whatever the first frame.
        const Quat tilt(Eigen::AngleAxisd(0.7, Vec3(1, 2, 0.5).normalized()));
        std::vector<Vec3> points = circle(500, 0.3);
        for (Vec3& x : points) x = tilt * x;
        const SphereChain chain = discretise(curve_of(points, true), 0.02, Fit::length);
        const Vec3 normal = tilt * Vec3::UnitZ();
        const Vec3 normal_in_body = chain.frames.front().conjugate() * normal;
        for (const Quat& q : chain.frames) {
            CHECK((q.conjugate() * normal - normal_in_body).norm() < 1e-13);
        }
    }
}

TEST_CASE("discretise: radii and angular velocities are linear in arc length") {
    // r(a) = 0.01 + 0.02 a [m] and omega(a) = (0, 0, 3a) [rad/s], a the arc length [m].
    Centreline curve = curve_of({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}});
    curve.radii = {0.01, 0.03, 0.05};
    curve.angular_velocities = {{0, 0, 0}, {0, 0, 3}, {0, 0, 6}};
    const SphereChain chain = discretise(curve, 0.3);
    REQUIRE(chain.centres.size() == 7);
    REQUIRE(chain.radii.size() == chain.centres.size());
    REQUIRE(chain.angular_velocities.size() == chain.centres.size());
    for (std::size_t k = 0; k < chain.centres.size(); ++k) {
        INFO("centre " << k);
        const double a = project(chain.centres[k], curve.points, false).second;
        CHECK(std::abs(chain.radii[k] - (0.01 + 0.02 * a)) < round_off);
        CHECK((chain.angular_velocities[k] - Vec3(0, 0, 3 * a)).norm() < round_off);
    }
    CHECK(chain.velocities.empty());
    CHECK(chain.materials.empty());
}

TEST_CASE("discretise: a centre takes the material and line of the vertex nearest in arc length") {
    Centreline curve = curve_of({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}});
    curve.materials = {"glass", "steel", "wood"};
    curve.lines = {2, 3, 4};
    const SphereChain chain = discretise(curve, 0.25);
    REQUIRE(chain.centres.size() == 9);  // x = 0, 0.25, ..., 2
    const std::vector<std::string> expected = {"glass", "glass", "glass", "steel", "steel",
                                               "steel", "steel", "wood",  "wood"};
    CHECK(chain.materials == expected);  // x = 0.5 is a tie: the earlier vertex
    CHECK(chain.lines == std::vector<std::size_t>{2, 2, 2, 3, 3, 3, 3, 4, 4});
}

TEST_CASE("discretise touching: on a straight taper each chord is r_k + r_{k+1}") {
    // r(x) = 0.01 + 0.04 x [m] on [0, 1]. From x_k, the next centre solves
    // x_{k+1} = x_k + r_k + r(x_{k+1}), so r_{k+1} = (0.01 + 0.04 (x_k + r_k)) / (1 - 0.04).
    Centreline curve = curve_of({{0, 0, 0}, {1, 0, 0}});
    curve.radii = {0.01, 0.05};
    const SphereChain chain = discretise_touching(curve, 0.0);
    std::vector<double> x{0.0}, r{0.01};
    while (true) {
        const double r_next = (0.01 + 0.04 * (x.back() + r.back())) / (1.0 - 0.04);
        const double x_next = x.back() + r.back() + r_next;
        if (x_next > 1.0) break;
        x.push_back(x_next);
        r.push_back(r_next);
    }
    REQUIRE(chain.centres.size() == x.size());
    REQUIRE(chain.radii.size() == x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
        INFO("centre " << k);
        CHECK((chain.centres[k] - Vec3(x[k], 0, 0)).norm() < round_off);
        CHECK(std::abs(chain.radii[k] - r[k]) < round_off);
        if (k > 0) {
            CHECK(std::abs((chain.centres[k] - chain.centres[k - 1]).norm() -
                           (chain.radii[k] + chain.radii[k - 1])) < round_off);
        }
    }
    CHECK(std::abs(chain.dropped_length - (1.0 - x.back())) < round_off);
}

TEST_CASE("discretise touching: on a tapered arc chords are r_k + r_{k+1} and radii r(arc)") {
    // 200 segments of a quarter circle of radius 1 m; r from 0.02 m to 0.005 m, linear in arc.
    Centreline curve = curve_of(arc(200, 1.0, pi / 2));
    const double L = curve.length();
    double a = 0.0;
    for (std::size_t k = 0; k < curve.points.size(); ++k) {
        if (k > 0) a += (curve.points[k] - curve.points[k - 1]).norm();
        curve.radii.push_back(0.02 + (0.005 - 0.02) * a / L);
    }
    const SphereChain chain = discretise_touching(curve, 0.0);
    REQUIRE(chain.centres.size() > 40);
    for (std::size_t k = 0; k < chain.centres.size(); ++k) {
        INFO("centre " << k);
        const auto [distance, arc_k] = project(chain.centres[k], curve.points, false);
        CHECK(distance < round_off);
        CHECK(std::abs(chain.radii[k] - (0.02 + (0.005 - 0.02) * arc_k / L)) < round_off);
        if (k > 0) {
            const double chord = (chain.centres[k] - chain.centres[k - 1]).norm();
            CHECK(std::abs(chord - (chain.radii[k] + chain.radii[k - 1])) <
                  round_off * chain.radii[k]);
        }
    }
    // The next sphere would not fit: the rest of the curve is shorter than the next chord.
    CHECK(chain.dropped_length < 2.0 * chain.radii.back() + 1e-9);
}

TEST_CASE("discretise touching: a constant radius is the walk at s_0 = 2r") {
    const Centreline curve = curve_of(arc(50, 0.2, 2.0));
    const SphereChain touching = discretise_touching(curve, 0.004);
    const SphereChain plain = discretise(curve, 0.008);
    REQUIRE(touching.centres.size() == plain.centres.size());
    for (std::size_t k = 0; k < plain.centres.size(); ++k)
        CHECK((touching.centres[k] - plain.centres[k]).norm() < round_off);
    CHECK(touching.radii == std::vector<double>(plain.centres.size(), 0.004));
}

TEST_CASE("discretise touching: bad radii are refused with the line and the value") {
    Centreline steep = curve_of({{0, 0, 0}, {0.1, 0, 0}, {0.2, 0, 0}});
    steep.radii = {0.01, 0.02, 0.15};
    steep.lines = {2, 3, 4};
    CHECK_THROWS_WITH(discretise_touching(steep, 0.0), Contains("test.txt:4: fiber 1") &&
                                                           Contains("radius 0.15 m") &&
                                                           Contains("swallow"));

    // A hairpin: the spheres on the way back overlap those on the way out.
    Centreline hairpin = curve_of({{0, 0, 0}, {1, 0, 0}, {1, 0.05, 0}, {0, 0.05, 0}});
    hairpin.radii = {0.04, 0.04, 0.04, 0.04};
    hairpin.lines = {2, 3, 4, 5};
    CHECK_THROWS_AS(discretise_touching(hairpin, 0.0), GeometryError);
    CHECK_THROWS_WITH(discretise_touching(hairpin, 0.0),
                      Contains("test.txt:") &&
                          Contains("radius 0.04 m with spacing = \"touching\"") &&
                          Contains("not neighbours") && Contains("bends too sharply"));

    Centreline tiny = curve_of({{0, 0, 0}, {0.01, 0, 0}});
    CHECK_THROWS_WITH(discretise_touching(tiny, 0.01), Contains("no second sphere"));
}
