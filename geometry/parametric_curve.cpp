#include "geometry/parametric_curve.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

namespace fiberdem::geometry {
namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();
constexpr double inf = std::numeric_limits<double>::infinity();

/// A sample within this fraction of s of the cutting sphere is taken as the cut (a curve end
/// exactly one spacing away, a mesh node placed at s_0).
constexpr double cut_tolerance = 1e-12;
/// Brent's method stops when the bracket in the normalised parameter u in [0, 1] is this small.
constexpr double parameter_tolerance = 1e-15;
/// Fit::length: the last chord equals the spacing to this fraction.
constexpr double fit_tolerance = 1e-13;
/// Fit::length: a fit worse than this (a curve folding back on itself) is refused.
constexpr double fit_refused = 1e-10;
/// Sampling: an interval is split where its midpoint leaves the chord's midpoint by more than
/// this fraction of the chord (a turn of ~0.2 rad), so no loop hides between two samples.
constexpr double bend_fraction = 0.05;
/// Sampling stops refining at 2^-max_depth of a piece's initial interval.
constexpr int max_depth = 40;

struct Sample {
    std::size_t k = 0;  ///< piece
    double u = 0.0;     ///< normalised parameter on the piece, in [0, 1]
    Vec3 x = Vec3::Zero();
};

/// A point on the curve: on interval j (between samples j and j + 1), piece k, parameter u.
struct Position {
    std::size_t j = 0;
    std::size_t k = 0;
    double u = 0.0;
    Vec3 x = Vec3::Zero();
};

/// Brent's method (R. P. Brent, Algorithms for Minimization without Derivatives, 1973, ch. 4)
/// for a root of f in [a, b] with f(a) < 0 < f(b); returns it to the absolute tolerance xtol.
template <class F>
double brent_root(const F& f, double a, double b, double fa, double fb, double xtol) {
    double c = a, fc = fa, d = b - a, e = d;
    for (int iteration = 0; iteration < 200; ++iteration) {
        if ((fb > 0.0) == (fc > 0.0)) {
            c = a, fc = fa;
            d = e = b - a;
        }
        if (std::abs(fc) < std::abs(fb)) {
            a = b, b = c, c = a;
            fa = fb, fb = fc, fc = fa;
        }
        const double tol = 2.0 * eps * std::abs(b) + 0.5 * xtol;
        const double m = 0.5 * (c - b);
        if (std::abs(m) <= tol || fb == 0.0) return b;
        if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
            // Inverse quadratic interpolation, or the secant when only two points are known.
            double p, q;
            const double s = fb / fa;
            if (a == c) {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                const double qa = fa / fc, r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0.0) {
                q = -q;
            } else {
                p = -p;
            }
            if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = e = m;  // interpolation would leave the bracket: bisect
            }
        } else {
            d = e = m;
        }
        a = b, fa = fb;
        b += std::abs(d) > tol ? d : (m > 0.0 ? tol : -tol);
        fb = f(b);
    }
    return b;
}

/// The curve with its samples and the arc length at each sample.
class SampledCurve {
  public:
    SampledCurve(const ParametricCurve& curve, double resolution)
        : curve_(curve), resolution_(resolution) {
        samples_.push_back(Sample{0, 0.0, eval(0, 0.0)});
        for (std::size_t k = 0; k < curve.pieces.size(); ++k) {
            const int n = std::max(1, curve.pieces[k].intervals);
            Sample a{k, 0.0, k == 0 ? samples_.back().x : eval(k, 0.0)};
            for (int i = 1; i <= n; ++i) {
                const double u = i == n ? 1.0 : double(i) / double(n);
                const Sample b{k, u, eval(k, u)};
                refine(a, b, 0);
                a = b;
            }
        }
        arc_.assign(samples_.size(), 0.0);
        for (std::size_t j = 0; j + 1 < samples_.size(); ++j) arc_[j + 1] = arc_[j] + lengths_[j];
    }

    const std::vector<Sample>& samples() const { return samples_; }
    double length() const { return arc_.back(); }
    std::size_t last() const { return samples_.size() - 1; }

    Position start() const { return Position{0, 0, 0.0, samples_.front().x}; }
    Position at_sample(std::size_t i) const {
        return Position{i, samples_[i].k, samples_[i].u, samples_[i].x};
    }

    /// x at parameter u in [0, 1] of piece k [m]; exact at both ends of the piece's range.
    Vec3 eval(std::size_t k, double u) const {
        const CurvePiece& p = curve_.pieces[k];
        const double t = u == 1.0 ? p.t_end : p.t_begin + u * (p.t_end - p.t_begin);
        const Vec3 x = p.point(t);
        if (!x.allFinite()) {
            std::ostringstream message;
            message << curve_.label << ": the curve has a non-finite point at parameter " << t;
            throw GeometryError(message.str());
        }
        return x;
    }

    /// Arc length from the first sample to p [m].
    double arc(const Position& p) const {
        if (p.j == last()) return length();
        const Sample& a = samples_[p.j];
        const double u_a = a.k == p.k ? a.u : 0.0;
        if (p.u == u_a) return arc_[p.j];
        const Vec3 m = eval(p.k, 0.5 * (u_a + p.u));
        return arc_[p.j] + richardson(a.x, m, p.x);
    }

    /// Where the sphere of radius s [m] around `from` first cuts the curve beyond it; nullopt
    /// when the curve ends first. Cost: one distance per sample passed, then ~10 evaluations.
    std::optional<Position> next_cut(const Position& from, double s) const {
        const Vec3& c = from.x;
        double d_prev = -s;
        for (std::size_t i = from.j + 1; i <= last(); ++i) {
            const Sample& b = samples_[i];
            const double d = (b.x - c).norm() - s;
            if (std::abs(d) <= cut_tolerance * s) return at_sample(i);
            if (d > 0.0) {
                // Bracket on interval i - 1 of piece b.k: from its start (or from `from`).
                const Sample& a = samples_[i - 1];
                double u_lo = a.k == b.k ? a.u : 0.0;
                if (i - 1 == from.j && from.k == b.k) u_lo = from.u;
                const auto f = [&](double u) { return (eval(b.k, u) - c).norm() - s; };
                const double u = brent_root(f, u_lo, b.u, d_prev, d, parameter_tolerance);
                if (u >= b.u) return at_sample(i);
                return Position{i - 1, b.k, u, eval(b.k, u)};
            }
            d_prev = d;
        }
        return std::nullopt;
    }

  private:
    /// Arc of the interval a..b with midpoint m: chord sums at h and h/2, Richardson-extrapolated.
    static double richardson(const Vec3& a, const Vec3& m, const Vec3& b) {
        return (4.0 * ((m - a).norm() + (b - m).norm()) - (b - a).norm()) / 3.0;
    }

    /// Appends samples after a up to and including b, splitting where the curve bends or the
    /// chord exceeds the resolution.
    void refine(const Sample& a, const Sample& b, int depth) {
        const double u_m = 0.5 * (a.u + b.u);
        const Sample m{b.k, u_m, eval(b.k, u_m)};
        const double chord = (b.x - a.x).norm();
        const double bend = (m.x - 0.5 * (a.x + b.x)).norm();
        if (depth < max_depth && (chord > resolution_ || bend > bend_fraction * chord)) {
            refine(a, m, depth + 1);
            refine(m, b, depth + 1);
            return;
        }
        lengths_.push_back(richardson(a.x, m.x, b.x));
        samples_.push_back(b);
    }

    const ParametricCurve& curve_;
    double resolution_;
    std::vector<Sample> samples_;
    std::vector<double> lengths_;  ///< arc length of each interval [m]
    std::vector<double> arc_;      ///< arc length at each sample [m]
};

/// The centres of a plain walk with spacing s (Fit::spacing).
std::vector<Position> walk(const SampledCurve& curve, bool closed, double s) {
    std::vector<Position> centres{curve.start()};
    while (auto cut = curve.next_cut(centres.back(), s)) {
        if (closed && cut->j == curve.last()) break;  // back on the start of the ring
        centres.push_back(*cut);
    }
    return centres;
}

/// Fit::length: m chords with the last one ending on the target (the curve end, or the start
/// of a ring). g(s) = |target - c_{m-1}(s)| - s decreases with s; -inf when m - 1 chords do
/// not fit on the curve.
struct LengthFit {
    const SampledCurve& curve;
    std::size_t m;
    Vec3 target;
    std::vector<Position> centres;  ///< c_0 .. c_{m-1} of the last evaluation

    double g(double s) {
        centres.assign(1, curve.start());
        for (std::size_t i = 1; i < m; ++i) {
            const auto cut = curve.next_cut(centres.back(), s);
            if (!cut || cut->j == curve.last()) return -inf;
            centres.push_back(*cut);
        }
        return (target - centres.back().x).norm() - s;
    }
};

double solve_length_fit(LengthFit& fit, double s_0, const std::string& label, double L) {
    // Bracket: g(lo) > 0 > g(hi).
    double lo = s_0, hi = s_0, g_lo = fit.g(s_0), g_hi = g_lo;
    for (int k = 0; k < 200 && g_lo <= 0.0; ++k) {
        hi = lo, g_hi = g_lo;
        lo *= 0.8;
        g_lo = fit.g(lo);
    }
    for (int k = 0; k < 200 && g_hi >= 0.0; ++k) {
        lo = hi, g_lo = g_hi;
        hi *= 1.25;
        g_hi = fit.g(hi);
    }
    // Illinois variant of regula falsi; bisection while an end is -inf.
    double s = lo, g_s = g_lo;
    int side = 0;
    for (int iteration = 0; iteration < 400; ++iteration) {
        if (std::abs(g_s) <= fit_tolerance * s) break;
        s = std::isfinite(g_hi) ? (lo * g_hi - hi * g_lo) / (g_hi - g_lo) : 0.5 * (lo + hi);
        if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
        g_s = fit.g(s);
        if (g_s > 0.0) {
            lo = s, g_lo = g_s;
            if (side == +1) g_hi *= 0.5;
            side = +1;
        } else {
            hi = s, g_hi = g_s;
            if (side == -1) g_lo *= 0.5;
            side = -1;
        }
        if (hi - lo <= 4.0 * eps * hi) break;
    }
    if (!(std::abs(g_s) <= fit_refused * s)) {
        std::ostringstream message;
        message.precision(6);
        message << label << ": cannot fit " << fit.m << " equal chords to the curve length " << L
                << " m (it folds back within one spacing); fit by spacing instead";
        throw GeometryError(message.str());
    }
    if (fit.centres.size() != fit.m) fit.g(s);  // the centres of the accepted spacing
    return s;
}

}  // namespace

double curve_length(const ParametricCurve& curve, double resolution) {
    if (curve.pieces.empty()) return 0.0;
    return SampledCurve(curve, resolution).length();
}

SphereChain discretise(const ParametricCurve& curve, double s_0, Fit fit) {
    if (curve.pieces.empty()) throw GeometryError(curve.label + ": the curve has no pieces");
    if (!(s_0 > 0.0) || !std::isfinite(s_0)) {
        throw GeometryError(curve.label + ": spacing s_0 = " + std::to_string(s_0) +
                            " m must be a positive number");
    }
    // Samples a quarter spacing apart at most: a cut is bracketed between two of them, and an
    // excursion of the curve out of the sphere and back shorter than that is not resolved.
    const SampledCurve sampled(curve, 0.25 * s_0);
    const double L = sampled.length();
    const std::size_t min_centres = curve.closed ? 3 : 2;

    std::vector<Position> centres = walk(sampled, curve.closed, s_0);
    if (centres.size() < min_centres) {
        throw too_short_error(curve.label, L, s_0, curve.closed, centres.size());
    }
    double s = s_0;
    if (fit == Fit::length) {
        const std::size_t m = length_fit_chords(curve.label, L, s_0, curve.closed, centres.size(),
                                                L - sampled.arc(centres.back()));
        LengthFit length_fit{sampled, m, sampled.samples().back().x, {}};
        s = solve_length_fit(length_fit, s_0, curve.label, L);
        centres = length_fit.centres;
        // The target must be the first cut beyond the last centre, or the chain folds back.
        const Position& c = centres.back();
        for (std::size_t i = c.j + 1; i < sampled.last(); ++i) {
            if ((sampled.samples()[i].x - c.x).norm() > s * (1.0 + 1e-9)) {
                std::ostringstream message;
                message.precision(6);
                message << curve.label << ": cannot fit " << m
                        << " equal chords to the curve length " << L
                        << " m (it folds back within one spacing); fit by spacing instead";
                throw GeometryError(message.str());
            }
        }
        if (!curve.closed) centres.push_back(sampled.at_sample(sampled.last()));
    }

    SphereChain chain;
    chain.closed = curve.closed;
    chain.spacing = s;
    chain.dropped_length =
        fit == Fit::length ? 0.0 : std::max(0.0, L - sampled.arc(centres.back()));
    for (const Position& p : centres) chain.centres.push_back(p.x);
    chain.frames = rotation_minimising_frames(chain.centres, curve.closed);
    return chain;
}

}  // namespace fiberdem::geometry
