#include "geometry/discretise.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>

#include "geometry/overlap.hpp"

namespace fiberdem::geometry {
namespace {

/// A polyline vertex within this fraction of s_0 of the cutting sphere is taken as the cut, so
/// a polyline whose vertices are already s_0 apart (up to the round-off of their coordinates)
/// gives exactly its vertices and keeps its last sphere. Such a chord is s_0 to this tolerance;
/// all other chords are s_0 to round-off.
constexpr double vertex_tolerance = 1e-9;
/// ... or within this fraction of the largest coordinate: a coordinate written with 9
/// significant digits is off by up to 5e-9 of itself, so a chord between two of them by up to
/// 2 sqrt(3) 5e-9 of the largest (1.7e-8). Curve files from other tools carry 9-12 digits; a
/// fiber far from the origin would otherwise lose its last sphere to the rounding.
constexpr double coordinate_rounding = 2e-8;

/// Fit::length: the last centre lands on the curve end to this fraction of the curve length.
constexpr double fit_tolerance = 1e-12;
/// Fit::length: a fit worse than this (a curve folding back on itself) is refused.
constexpr double fit_refused = 1e-10;

/// A point on the polyline: segment k at parameter u in [0, 1]. On a walk that may run past the
/// end, k counts on around a ring, and u exceeds 1 on the extension of an open curve's last
/// segment.
struct Position {
    std::size_t k = 0;
    double u = 0.0;
    Vec3 x = Vec3::Zero();
};

/// The centreline as segments with their arc lengths.
class Polyline {
  public:
    explicit Polyline(const Centreline& curve)
        : curve_(curve),
          n_segments_(curve.closed ? curve.points.size() : curve.points.size() - 1),
          arc_(n_segments_ + 1, 0.0) {
        for (std::size_t k = 0; k < n_segments_; ++k)
            arc_[k + 1] = arc_[k] + (end(k) - start(k)).norm();
        for (const Vec3& x : curve.points)
            largest_ = std::max(largest_, x.lpNorm<Eigen::Infinity>());
    }

    std::size_t n_segments() const { return n_segments_; }
    double length() const { return arc_.back(); }
    const Vec3& start(std::size_t k) const { return curve_.points[k % n_segments_]; }
    const Vec3& end(std::size_t k) const {
        return curve_.points[(k % n_segments_ + 1) % curve_.points.size()];
    }

    /// Arc length from the first vertex to p [m], counting laps around a ring.
    double arc(const Position& p) const {
        const std::size_t k = p.k % n_segments_;
        // Written to be exact at both ends of the segment.
        return double(p.k / n_segments_) * length() + (1.0 - p.u) * arc_[k] + p.u * arc_[k + 1];
    }

    /// A per-vertex value at p (velocity, angular velocity, radius), linear along the segment.
    template <class T>
    T interpolate(const std::vector<T>& values, const Position& p) const {
        const std::size_t i = p.k % n_segments_;
        const std::size_t j = (i + 1) % curve_.points.size();
        return (1.0 - p.u) * values[i] + p.u * values[j];
    }

    /// The vertex nearest to p in arc length (u is linear in it); the earlier one at a tie.
    std::size_t nearest_vertex(const Position& p) const {
        const std::size_t i = p.k % n_segments_;
        return p.u > 0.5 ? (i + 1) % curve_.points.size() : i;
    }

    /// Where the sphere around `from` (radius r_from [m]) first touches the sphere of the
    /// curve's own radius (`radius` at the vertices, linear along each segment) beyond `from`:
    /// |x - from.x| = r_from + r(x). Nullopt at the curve end. The radius changes along a
    /// segment by less than its length (checked by the caller), so the squared gap is a convex
    /// quadratic on each segment and its first sign change is the larger root.
    std::optional<Position> next_touching(const Position& from, double r_from,
                                          const std::vector<double>& radius) const {
        for (std::size_t k = from.k; k < n_segments_; ++k) {
            const Vec3& a = start(k);
            const Vec3& b = end(k);
            const Vec3 d = b - a;
            const double dd = d.squaredNorm();
            const double r_a = radius[k], r_b = radius[k + 1];
            const double touch_end = r_from + r_b;
            const double r_end = (b - from.x).norm();
            if (std::abs(r_end - touch_end) <=
                std::max(vertex_tolerance * touch_end, coordinate_rounding * largest_)) {
                return Position{k, 1.0, b};
            }
            if (dd == 0.0 || r_end <= touch_end) continue;  // no exit on this segment
            // h(w) = |o + w d - x|^2 - (r_from + r_o + w dr)^2 from the search origin o.
            const bool current = k == from.k;
            const Vec3 o = current ? from.x : a;
            const double u_o = current ? from.u : 0.0;
            const double dr = r_b - r_a;
            const double R = r_from + ((1.0 - u_o) * r_a + u_o * r_b);
            const Vec3 rel = o - from.x;
            const double A = (std::sqrt(dd) - dr) * (std::sqrt(dd) + dr);
            const double B = rel.dot(d) - R * dr;
            const double C = (rel.norm() - R) * (rel.norm() + R);
            const double root = std::sqrt(std::max(0.0, B * B - A * C));
            const double w = B >= 0.0 ? -C / (B + root) : (root - B) / A;
            const double u = u_o + std::max(w, 0.0);  // w < 0 only by round-off
            if (u < 1.0) return Position{k, u, a + u * d};
            return Position{k, 1.0, b};
        }
        return std::nullopt;
    }

    /// Where the sphere of radius s [m] around `from` first cuts the polyline beyond `from`.
    /// A plain walk stops at the curve end (nullopt). An extended walk (for Fit::length)
    /// continues straight beyond an open curve's end, and around a ring for one more lap.
    std::optional<Position> next_cut(const Position& from, double s, bool extended) const {
        const bool open_extension = extended && !curve_.closed;
        const std::size_t k_end = !extended       ? n_segments_
                                  : curve_.closed ? from.k + n_segments_ + 1
                                                  : n_segments_;
        for (std::size_t k = from.k; k < k_end; ++k) {
            const Vec3& a = start(k);
            const Vec3& b = end(k);
            const Vec3 d = b - a;
            const double dd = d.squaredNorm();
            const bool extension = open_extension && k + 1 == n_segments_;
            const double r_end = (b - from.x).norm();
            // The extended walk of the fit skips the vertex tolerance, which would make it jump.
            if (!extended && std::abs(r_end - s) <=
                                 std::max(vertex_tolerance * s, coordinate_rounding * largest_)) {
                return Position{k, 1.0, b};
            }
            if (dd == 0.0 || (!extension && r_end <= s)) continue;  // no exit on this segment
            // Every segment before the cut starts inside the sphere, so the cut is the larger
            // root of |o + w d - x|^2 = s^2, w >= 0, measured from the search origin o.
            const bool current = k == from.k;
            const Vec3 o = current ? from.x : a;
            const double u_o = current ? from.u : 0.0;
            const Vec3 rel = o - from.x;
            const double bq = rel.dot(d);
            const double c0 = (rel.norm() - s) * (rel.norm() + s);
            const double root = std::sqrt(std::max(0.0, bq * bq - dd * c0));
            // The cancellation-free form of the larger root.
            const double w = bq >= 0.0 ? -c0 / (bq + root) : (root - bq) / dd;
            const double u = u_o + std::max(w, 0.0);  // w < 0 only by round-off
            if (extension || u < 1.0) return Position{k, u, a + u * d};
            return Position{k, 1.0, b};
        }
        return std::nullopt;
    }

  private:
    const Centreline& curve_;
    std::size_t n_segments_;
    std::vector<double> arc_;  ///< arc length at the start of each segment, then the total [m]
    double largest_ = 0.0;     ///< largest |coordinate| of a vertex [m]
};

/// The centres of a plain walk with spacing s (Fit::spacing).
std::vector<Position> walk(const Polyline& line, bool closed, double s) {
    std::vector<Position> centres{Position{0, 0.0, line.start(0)}};
    while (auto cut = line.next_cut(centres.back(), s, false)) {
        // A ring closes when the cut lands on its first vertex again.
        if (closed && cut->k + 1 == line.n_segments() && cut->u == 1.0) break;
        centres.push_back(*cut);
    }
    return centres;
}

/// Arc length of the m-th centre of an extended walk with spacing s [m]; +inf if it leaves.
double arc_of_centre(const Polyline& line, std::size_t m, double s) {
    Position p{0, 0.0, line.start(0)};
    for (std::size_t i = 0; i < m; ++i) {
        const auto cut = line.next_cut(p, s, true);
        if (!cut) return std::numeric_limits<double>::infinity();
        p = *cut;
    }
    return line.arc(p);
}

/// The spacing [m] that puts the m-th centre on the end of the curve (the start of a ring),
/// by the Illinois variant of regula falsi, starting from s_0.
double fit_spacing(const Polyline& line, std::size_t m, double s_0, const std::string& label) {
    const double L = line.length();
    const auto f = [&](double s) { return arc_of_centre(line, m, s) - L; };
    // Bracket: a chord is never longer than its arc, so f(L/m) >= 0; f -> -L as s -> 0.
    double lo = s_0, hi = s_0, f_lo = f(s_0), f_hi = f_lo;
    if (f_lo <= 0.0) {
        hi = L / double(m);
        f_hi = f(hi);
    } else {
        while (f_lo > 0.0) {
            lo *= 0.5;
            f_lo = f(lo);
        }
    }
    double s = f_lo == 0.0 ? lo : hi, f_s = f_lo == 0.0 ? f_lo : f_hi;
    int side = 0;
    for (int iteration = 0; iteration < 200 && std::abs(f_s) > fit_tolerance * L; ++iteration) {
        // Secant step while both ends are finite, bisection otherwise.
        s = std::isfinite(f_hi) ? (lo * f_hi - hi * f_lo) / (f_hi - f_lo) : 0.5 * (lo + hi);
        if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
        f_s = f(s);
        if (f_s < 0.0) {
            lo = s, f_lo = f_s;
            if (side == -1) f_hi *= 0.5;  // Illinois: halve the end that stays
            side = -1;
        } else {
            hi = s, f_hi = f_s;
            if (side == +1) f_lo *= 0.5;
            side = +1;
        }
        if (hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * hi) break;
    }
    if (!(std::abs(f_s) <= fit_refused * L)) {
        std::ostringstream message;
        message.precision(6);
        message << label << ": cannot fit " << m << " equal chords to the curve length " << L
                << " m (it folds back within one spacing); fit by spacing instead";
        throw GeometryError(message.str());
    }
    return s;
}

/// "file:line: fiber n (line m)" from the curve's label "file: fiber n (line m)".
std::string line_where(const Centreline& curve, std::size_t line) {
    const auto colon = curve.label.find(": fiber");
    if (colon == std::string::npos) return curve.label + ": line " + std::to_string(line);
    return curve.label.substr(0, colon) + ":" + std::to_string(line) + curve.label.substr(colon);
}

/// Where vertex k is: its line, or the curve's label when the curve has no lines.
std::string vertex_where(const Centreline& curve, std::size_t k) {
    return curve.lines.empty() ? curve.label : line_where(curve, curve.lines[k]);
}

/// The per-centre values of the chain at the positions on the polyline.
void fill_chain(const Polyline& line, const Centreline& curve, const std::vector<Position>& centres,
                SphereChain& chain) {
    for (const Position& p : centres) {
        chain.centres.push_back(p.x);
        if (!curve.velocities.empty())
            chain.velocities.push_back(line.interpolate(curve.velocities, p));
        if (!curve.angular_velocities.empty())
            chain.angular_velocities.push_back(line.interpolate(curve.angular_velocities, p));
        if (!curve.radii.empty()) chain.radii.push_back(line.interpolate(curve.radii, p));
        const std::size_t v = line.nearest_vertex(p);
        if (!curve.materials.empty()) chain.materials.push_back(curve.materials[v]);
        if (!curve.lines.empty()) chain.lines.push_back(curve.lines[v]);
    }
    chain.frames = rotation_minimising_frames(chain.centres, curve.closed);
}

/// Throws when two spheres of the chain that are not neighbours overlap (by more than 1e-9 of
/// their radii), naming the line nearest the second sphere and the radii.
void check_no_self_overlap(const Centreline& curve, const SphereChain& chain,
                           const std::string& how) {
    const std::size_t n = chain.centres.size();
    std::vector<std::int32_t> fiber(n, 0), index(n);
    for (std::size_t k = 0; k < n; ++k) index[k] = static_cast<std::int32_t>(k);
    std::vector<std::pair<std::size_t, std::size_t>> ring;
    if (chain.closed) ring.emplace_back(0, n - 1);
    const auto o = find_first_overlap(chain.centres, chain.radii, fiber, index, 1e-9, ring);
    if (!o) return;
    std::ostringstream message;
    message.precision(6);
    message << (chain.lines.empty() ? curve.label : line_where(curve, chain.lines[o->b]))
            << ": radius " << chain.radii[o->b] << " m" << how << ": spheres " << o->a << " and "
            << o->b << " (radius " << chain.radii[o->a] << " m and " << chain.radii[o->b]
            << " m, not neighbours) are " << o->distance << " m apart, less than "
            << o->contact_distance
            << " m: the curve bends too sharply for this radius (reduce the radius or smooth "
               "the curve)";
    throw GeometryError(message.str());
}

}  // namespace

SphereChain discretise(const Centreline& curve, double s_0, Fit fit) {
    if (curve.points.size() < 2) {
        throw GeometryError(curve.label + ": a centreline needs at least two points");
    }
    if (!(s_0 > 0.0) || !std::isfinite(s_0)) {
        throw GeometryError(curve.label + ": spacing s_0 = " + std::to_string(s_0) +
                            " m must be a positive number");
    }
    assert(curve.velocities.empty() || curve.velocities.size() == curve.points.size());
    const Polyline line(curve);
    const double L = line.length();
    const std::size_t min_centres = curve.closed ? 3 : 2;  // a ring of two is one double bond

    std::vector<Position> centres = walk(line, curve.closed, s_0);
    if (centres.size() < min_centres) {
        throw too_short_error(curve.label, L, s_0, curve.closed, centres.size());
    }
    double s = s_0;
    if (fit == Fit::length) {
        // Stretch or squeeze, whichever changes the spacing least: the remainder rounds to a
        // whole number of chords. m chords end on the curve end (a ring: on its start).
        const std::size_t m = length_fit_chords(curve.label, L, s_0, curve.closed, centres.size(),
                                                L - line.arc(centres.back()));
        s = fit_spacing(line, m, s_0, curve.label);
        centres.resize(1);
        for (std::size_t i = 1; i < m; ++i) {
            centres.push_back(*line.next_cut(centres.back(), s, true));  // the fit walked m
        }
        // The m-th centre is the curve end itself; a ring's is its first centre.
        if (!curve.closed)
            centres.push_back(Position{line.n_segments() - 1, 1.0, curve.points.back()});
    }

    SphereChain chain;
    chain.closed = curve.closed;
    chain.spacing = s;
    chain.dropped_length = fit == Fit::length ? 0.0 : L - line.arc(centres.back());
    fill_chain(line, curve, centres, chain);
    if (!curve.radii.empty()) check_no_self_overlap(curve, chain, "");
    return chain;
}

SphereChain discretise_touching(const Centreline& curve, double radius) {
    if (curve.points.size() < 2) {
        throw GeometryError(curve.label + ": a centreline needs at least two points");
    }
    assert(!curve.closed);
    const std::vector<double> radii =
        curve.radii.empty() ? std::vector<double>(curve.points.size(), radius) : curve.radii;
    assert(radii.size() == curve.points.size());
    for (std::size_t k = 0; k + 1 < curve.points.size(); ++k) {
        const double length = (curve.points[k + 1] - curve.points[k]).norm();
        if (std::abs(radii[k + 1] - radii[k]) >= length) {
            std::ostringstream message;
            message.precision(6);
            message << vertex_where(curve, k + 1) << ": radius " << radii[k + 1]
                    << " m differs from the previous vertex's " << radii[k] << " m by more than "
                    << "the segment's length " << length
                    << " m: with spacing = \"touching\" a sphere would swallow its neighbour "
                       "(the radius may change by less than the arc length)";
            throw GeometryError(message.str());
        }
    }
    if (!(radii[0] > 0.0) || !std::isfinite(radii[0])) {
        throw GeometryError(curve.label + ": radius " + std::to_string(radii[0]) +
                            " m must be a positive number");
    }
    const Polyline line(curve);
    std::vector<Position> centres{Position{0, 0.0, line.start(0)}};
    double r = radii[0];
    while (auto cut = line.next_touching(centres.back(), r, radii)) {
        centres.push_back(*cut);
        r = line.interpolate(radii, *cut);
    }
    if (centres.size() < 2) {
        std::ostringstream message;
        message.precision(6);
        message << curve.label << ": curve length " << line.length() << " m holds no second "
                << "sphere touching the first (radius " << radii[0] << " m)";
        throw GeometryError(message.str());
    }
    SphereChain chain;
    chain.closed = false;
    chain.dropped_length = line.length() - line.arc(centres.back());
    fill_chain(line, curve, centres, chain);
    if (chain.radii.empty()) chain.radii.assign(chain.centres.size(), radius);
    double chords = 0.0;
    for (std::size_t k = 1; k < chain.centres.size(); ++k)
        chords += (chain.centres[k] - chain.centres[k - 1]).norm();
    chain.spacing = chords / double(chain.centres.size() - 1);
    check_no_self_overlap(curve, chain, " with spacing = \"touching\"");
    return chain;
}

std::vector<Quat> rotation_minimising_frames(const std::vector<Vec3>& centres, bool closed) {
    const std::size_t n = centres.size();
    if (n < 2) return std::vector<Quat>(n, Quat::Identity());
    assert(!closed || n >= 3);

    // Tangents: central chord inside (and all around a ring), one-sided at open ends.
    std::vector<Vec3> T(n);
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3& prev = k > 0 ? centres[k - 1] : centres[closed ? n - 1 : 0];
        const Vec3& next = k + 1 < n ? centres[k + 1] : centres[closed ? 0 : n - 1];
        Vec3 t = next - prev;
        if (t.squaredNorm() == 0.0) t = centres[k] - prev;  // a hairpin: fall back to one side
        T[k] = t.normalized();
    }

    // First frame: body y = e x T_0 with e the coordinate axis least aligned with T_0 (ties
    // go to z). A fiber along world x starts with the identity frame, and one in the xy plane
    // keeps body z = world z.
    int axis = 0;
    for (int i = 1; i < 3; ++i) {
        if (std::abs(T[0][i]) <= std::abs(T[0][axis])) axis = i;
    }
    Vec3 U = Vec3::Unit(axis).cross(T[0]);

    std::vector<Quat> frames(n);
    for (std::size_t k = 0; k < n; ++k) {
        if (k > 0) {
            // Double reflection (Wang, Juettler, Zheng, Liu, ACM TOG 27(1), 2008, Algorithm 1):
            // reflect in the bisector plane of the chord, then in the plane mapping the
            // reflected tangent onto T_k. Exact for a straight chain (both leave U as is).
            const Vec3 v_1 = centres[k] - centres[k - 1];
            const double c_1 = v_1.squaredNorm();
            Vec3 U_L = U, T_L = T[k - 1];
            if (c_1 > 0.0) {
                U_L -= (2.0 / c_1) * v_1.dot(U) * v_1;
                T_L -= (2.0 / c_1) * v_1.dot(T[k - 1]) * v_1;
            }
            const Vec3 v_2 = T[k] - T_L;
            const double c_2 = v_2.squaredNorm();
            U = c_2 > 0.0 ? Vec3(U_L - (2.0 / c_2) * v_2.dot(U_L) * v_2) : U_L;
        }
        // Remove round-off drift so the frame is orthonormal and body x is T_k exactly.
        U = (U - U.dot(T[k]) * T[k]).normalized();
        Mat3 world_from_body;
        world_from_body << T[k], U, T[k].cross(U);
        frames[k] = Quat(world_from_body).normalized();
    }
    return frames;
}

}  // namespace fiberdem::geometry
