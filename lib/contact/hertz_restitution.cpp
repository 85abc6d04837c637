#include "lib/contact/hertz_restitution.hpp"

#include <cassert>
#include <cmath>

#include "lib/math.hpp"

namespace fiberdem {

namespace {

// Dimensionless normal force x^(3/2) + c x^(1/4) v before the clamp.
double force(double x, double v, double c) {
    if (x <= 0.0) return 0.0;
    const double q = std::sqrt(std::sqrt(x));  // x^(1/4)
    return x * std::sqrt(x) + c * q * v;
}

// Accuracy of the integration: the step grows geometrically from h_0 (the damping term
// x^(1/4) is singular at the start) to h_max; 1e-3 gives 1e-8 relative error in e.
constexpr double h_0 = 1e-9;
constexpr double h_max = 1e-3;
constexpr double h_growth = 1.1;

}  // namespace

HertzImpact hertz_impact(double beta) {
    assert(beta <= 0.0);
    const double c = std::sqrt(5.0) * -beta;
    auto accel = [c](double x, double v) { return -std::max(0.0, force(x, v, c)); };
    double x = 0.0, v = 1.0, t = 0.0, h = h_0;
    // The longest contact is the undamped one (3.2); 1e7 steps is a safe bound.
    for (long step = 0; step < 10000000; ++step) {
        const double k1x = v, k1v = accel(x, v);
        const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
        const double x_new = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        const double v_new = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if (v_new < 0.0 && x_new <= 0.0) {
            // The overlap closed inside this step (undamped or weakly damped): interpolate.
            const double s = x / (x - x_new);
            return HertzImpact{-(v + s * (v_new - v)), t + s * h};
        }
        if (v_new < 0.0 && force(x_new, v_new, c) <= 0.0) {
            // The force crossed zero inside this step: interpolate; the sphere then coasts at
            // v_end until the overlap x_end closes, which is still part of the contact.
            const double F_old = force(x, v, c), F_new = force(x_new, v_new, c);
            const double s = F_old > 0.0 ? F_old / (F_old - F_new) : 1.0;
            const double v_end = v + s * (v_new - v);
            const double x_end = x + s * (x_new - x);
            return HertzImpact{-v_end, t + s * h + x_end / -v_end};
        }
        x = x_new;
        v = v_new;
        t += h;
        h = std::min(h_max, h * h_growth);
    }
    assert(false && "hertz_impact: the contact did not end");
    return HertzImpact{0.0, t};
}

double hertz_beta_for_restitution(double e) {
    assert(e > 0.0 && e <= 1.0);
    if (e >= 1.0) return 0.0;
    // f(c) = ln e(c) - ln e is decreasing in c = sqrt(5)|beta|, f(0) = -ln e > 0.
    const double target = std::log(e);
    auto f = [target](double c) {
        return std::log(hertz_impact(-c / std::sqrt(5.0)).restitution) - target;
    };
    // Bracket from LIGGGHTS' beta, which the clamp makes too weak: f(c_L) > 0.
    const double beta_liggghts = target / std::sqrt(sqr(target) + sqr(pi));
    double c_lo = std::sqrt(5.0) * -beta_liggghts, f_lo = f(c_lo);
    double c_hi = 1.5 * c_lo + 1e-3, f_hi = f(c_hi);
    while (f_hi > 0.0) {
        c_lo = c_hi;
        f_lo = f_hi;
        c_hi *= 2.0;
        f_hi = f(c_hi);
    }
    // Illinois false position: superlinear and always bracketed.
    int side = 0;
    double c = c_lo;
    for (int it = 0; it < 100; ++it) {
        c = (c_lo * f_hi - c_hi * f_lo) / (f_hi - f_lo);
        const double fc = f(c);
        if (std::abs(fc) < 1e-11 || c_hi - c_lo < 1e-14 * c) break;
        if (fc > 0.0) {
            c_lo = c;
            f_lo = fc;
            if (side == 1) f_hi *= 0.5;
            side = 1;
        } else {
            c_hi = c;
            f_hi = fc;
            if (side == -1) f_lo *= 0.5;
            side = -1;
        }
    }
    return -c / std::sqrt(5.0);
}

double hertz_undamped_duration() {
    return 2.0 * std::pow(1.25, 0.4) * 0.4 * std::sqrt(pi) * std::tgamma(0.4) / std::tgamma(0.9);
}

}  // namespace fiberdem
