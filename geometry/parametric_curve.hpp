#pragma once
// A centreline given by its parametrisation (a CAD curve, a chain of curved mesh elements), and
// its discretisation into a sphere chain by sphere-curve intersection on the curve itself: the
// next centre is found by root finding in the parameter, not on a polyline (DESIGN.md §1).

#include <functional>
#include <string>
#include <vector>

#include "geometry/centreline.hpp"
#include "geometry/discretise.hpp"

namespace fiberdem::geometry {

/// One parametrised piece x(t) [m] of a centreline, walked from t_begin to t_end (t_end <
/// t_begin walks it backwards). The parameter range is whatever the source uses ([0, 2 pi] for
/// an OpenCASCADE circle, [-1, 1] for a mesh element).
struct CurvePiece {
    std::function<Vec3(double)> point;  ///< x(t) [m], finite on the whole range
    double t_begin = 0.0;
    double t_end = 1.0;
    int intervals = 8;  ///< initial sample intervals (1 is enough for a straight segment)
};

/// Pieces joined end to end: the end of piece k is the start of piece k + 1 (to round-off) and,
/// for a ring, the end of the last piece is the start of the first.
struct ParametricCurve {
    std::vector<CurvePiece> pieces;
    bool closed = false;
    std::string label;  ///< where it came from, for messages: "helix.geo: group \"helix\""
};

/// Length of the curve [m], from its samples refined to chords of at most `resolution` [m]
/// with a Richardson step (relative error ~ (kappa h)^4 for curvature kappa, chord h).
double curve_length(const ParametricCurve& curve, double resolution);

/// Discretises the curve into sphere centres with chord spacing s_0 [m] > 0, with the
/// semantics of discretise(const Centreline&, ...) (the Fit modes, dropped_length, rings,
/// rotation-minimising frames, the same errors for a curve shorter than one spacing).
///
/// The curve is first sampled (chords <= s_0 / 4, refined where it bends); each next centre is
/// the first point beyond the previous one where |x(t) - x_prev| = s, bracketed between two
/// samples and solved by Brent's method in t to round-off (|t error| <= 1e-15 of the piece's
/// range, far below the 1e-12 asked), so each chord is s to ~1e-13 relative and each centre lies
/// on the curve to the accuracy of x(t) itself. Fit::length solves the spacing so that the last
/// chord ends on the curve end (for a ring: on the first centre) to 1e-13 relative.
SphereChain discretise(const ParametricCurve& curve, double s_0, Fit fit = Fit::spacing);

}  // namespace fiberdem::geometry
