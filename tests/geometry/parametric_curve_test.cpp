#include "geometry/parametric_curve.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace fiberdem;
using namespace fiberdem::geometry;
using Catch::Matchers::Contains;

namespace {

/// Chords come from a root solved to ~1e-15 in the parameter: a few roundings per step.
constexpr double chord_round_off = 1e-13;
/// Positions: the root's parameter error times |x'| plus the rounding of x(t) itself.
constexpr double position_round_off = 1e-14;

/// The helix x(t) = (R cos t, R sin t, c t) [m].
struct Helix {
    double R = 0.01, c = 0.005 / (2.0 * pi);
    Vec3 operator()(double t) const { return Vec3(R * std::cos(t), R * std::sin(t), c * t); }
    /// The parameter step whose chord is s: s^2 = 4 R^2 sin^2(dt / 2) + c^2 dt^2 (Newton).
    double step_of_chord(double s) const {
        double dt = s / std::sqrt(R * R + c * c);
        for (int k = 0; k < 60; ++k) {
            const double f = 4 * R * R * sqr(std::sin(0.5 * dt)) + c * c * dt * dt - s * s;
            const double df = 2 * R * R * std::sin(dt) + 2 * c * c * dt;
            dt -= f / df;
        }
        return dt;
    }
};

ParametricCurve one_piece(const Helix& h, double t0, double t1) {
    ParametricCurve c;
    c.pieces.push_back(CurvePiece{h, t0, t1});
    c.label = "helix";
    return c;
}

}  // namespace

TEST_CASE("parametric discretise: centres on a helix are the helix at equal parameter steps") {
    const Helix h;
    const double s_0 = 1e-3, T = 6 * pi;
    // The same helix as one piece, and as three pieces with other parametrisations: one on
    // [2, 5] walked backwards, one scaled to [-1, 1] (a mesh element), one shifted by 100.
    ParametricCurve split;
    split.label = "helix in three pieces";
    split.pieces.push_back(CurvePiece{[&](double t) { return h(2.0 - t); }, 2.0, -0.0});
    split.pieces.push_back(
        CurvePiece{[&](double u) { return h(2.0 + (u + 1.0) * 0.5 * 5.0); }, -1.0, 1.0});
    split.pieces.push_back(CurvePiece{[&](double t) { return h(t - 100.0); }, 107.0, 100.0 + T});
    // Piece 0 above walks t' = 2 - t from t' = 2 down to 0... so x runs from h(0) to h(2).
    for (const ParametricCurve& curve : {one_piece(h, 0.0, T), split}) {
        INFO(curve.label);
        const SphereChain chain = discretise(curve, s_0);
        const double dt = h.step_of_chord(s_0);
        const std::size_t n = std::size_t(T / dt) + 1;
        REQUIRE(chain.centres.size() == n);
        for (std::size_t k = 0; k < n; ++k) {
            INFO("centre " << k);
            CHECK((chain.centres[k] - h(double(k) * dt)).norm() <= position_round_off);
            if (k > 0) {
                CHECK((chain.centres[k] - chain.centres[k - 1]).norm() ==
                      Approx(s_0).epsilon(chord_round_off).margin(0));
            }
        }
        // Dropped: the helix arc beyond the last centre, sqrt(R^2 + c^2) (T - (n-1) dt).
        const double arc = std::sqrt(h.R * h.R + h.c * h.c) * (T - double(n - 1) * dt);
        CHECK(chain.dropped_length == Approx(arc).epsilon(1e-9));
        CHECK(chain.frames.size() == n);
    }
}

TEST_CASE("parametric discretise: Fit::length on a helix spans it with equal chords") {
    const Helix h;
    const double T = 6 * pi;
    const SphereChain chain = discretise(one_piece(h, 0.0, T), 1.3e-3, Fit::length);
    const std::size_t m = chain.centres.size() - 1;
    // Equal chords: the centres are the helix at T k / m, and the spacing is that chord.
    const double dt = T / double(m);
    const double s = std::sqrt(4 * h.R * h.R * sqr(std::sin(0.5 * dt)) + h.c * h.c * dt * dt);
    CHECK(chain.spacing == Approx(s).epsilon(1e-12));
    for (std::size_t k = 0; k <= m; ++k) {
        INFO("centre " << k);
        CHECK((chain.centres[k] - h(double(k) * dt)).norm() <= 1e-12);
    }
    CHECK(chain.centres.back() == h(T));
    CHECK(std::abs(chain.spacing - 1.3e-3) <= 0.5 * 1.3e-3 / (double(m) - 0.5));
    CHECK(chain.dropped_length == 0.0);
}

TEST_CASE("parametric discretise: a circle becomes a ring of N equal chords") {
    const double R = 0.02;
    ParametricCurve circle;
    circle.closed = true;
    circle.label = "circle";
    // An OpenCASCADE-like circle: parameter range [4, 4 + 2 pi].
    circle.pieces.push_back(
        CurvePiece{[R](double t) { return Vec3(R * std::cos(t - 4), R * std::sin(t - 4), 0); }, 4.0,
                   4.0 + 2 * pi});
    SECTION("Fit::length") {
        const SphereChain chain = discretise(circle, 1e-3, Fit::length);
        const std::size_t N = chain.centres.size();
        // 2 pi R / s_0 = 125.66 rounds to 126 chords.
        CHECK(N == 126);
        CHECK(chain.closed);
        CHECK(chain.spacing == Approx(2 * R * std::sin(pi / double(N))).epsilon(1e-12));
        for (std::size_t k = 0; k < N; ++k) {
            const double phi = 2 * pi * double(k) / double(N);
            CHECK((chain.centres[k] - Vec3(R * std::cos(phi), R * std::sin(phi), 0)).norm() <=
                  1e-14);
        }
        CHECK((chain.centres.back() - chain.centres.front()).norm() ==
              Approx(chain.spacing).epsilon(1e-12));
    }
    SECTION("Fit::spacing drops the arc beyond the last centre") {
        const double s_0 = 1e-3;
        const SphereChain chain = discretise(circle, s_0);
        const double theta = 2 * std::asin(s_0 / (2 * R));
        const std::size_t n = std::size_t(2 * pi / theta) + 1;
        CHECK(chain.centres.size() == n);
        CHECK(chain.dropped_length == Approx(R * (2 * pi - double(n - 1) * theta)).epsilon(1e-9));
    }
}

TEST_CASE("parametric discretise: a curve shorter than one spacing is refused") {
    ParametricCurve segment;
    segment.label = "short.geo: fiber 1 (curve 1)";
    segment.pieces.push_back(CurvePiece{[](double t) { return Vec3(t, 0, 0); }, 0.0, 0.05, 1});
    for (const Fit fit : {Fit::spacing, Fit::length}) {
        CHECK_THROWS_WITH(discretise(segment, 0.1, fit),
                          Contains("short.geo: fiber 1 (curve 1)") && Contains("0.05 m") &&
                              Contains("shorter than one spacing s_0 = 0.1 m"));
    }
    CHECK(curve_length(segment, 0.01) == Approx(0.05).epsilon(1e-15));
}
