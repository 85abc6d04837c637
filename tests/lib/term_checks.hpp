#pragma once
// Helpers for the STYLE.md §7 checks of a whole force term (ForceTerm::compute): one evaluation
// into fresh accumulators, a rigid rotation and a permutation of the spheres, central
// differences, and the largest vector of a list (the scale of a round-off tolerance).

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstddef>
#include <functional>
#include <numeric>
#include <vector>

#include "lib/force/force_term.hpp"
#include "lib/math.hpp"
#include "lib/state/particles.hpp"
#include "tests/lib/test_support.hpp"

namespace fiberdem::test {

/// Forces, torques and energy of one evaluation.
struct Evaluation {
    ForceTorque ft;
    TermEnergy energy;
};

/// The term's forces for state p at time `time`, step dt [s], added into zeroed accumulators.
inline Evaluation evaluate(ForceTerm& term, const Particles& p, double dt, double time = 0.0) {
    Evaluation e;
    e.ft.reset(p.size());
    e.energy = term.compute(p, e.ft, StepContext{time, dt});
    return e;
}

inline double max_norm(const std::vector<Vec3>& v) {
    double m = 0.0;
    for (const Vec3& x : v) m = std::max(m, x.norm());
    return m;
}

/// The spheres turned rigidly by R about the point c: positions, velocities, angular velocities
/// and orientations.
inline Particles rotated(const Particles& p, const Mat3& R, const Vec3& c) {
    Particles q = p;
    const Quat qR(R);
    for (std::size_t k = 0; k < p.size(); ++k) {
        q.position[k] = c + R * (p.position[k] - c);
        q.velocity[k] = R * p.velocity[k];
        q.angular_velocity[k] = R * p.angular_velocity[k];
        q.orientation[k] = (qR * p.orientation[k]).normalized();
    }
    return q;
}

/// A random permutation of 0..n-1 (seeded).
inline std::vector<std::size_t> permutation(std::size_t n, Random& rng) {
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    for (std::size_t k = n; k > 1; --k) {
        const auto j = static_cast<std::size_t>(rng.uniform(0.0, static_cast<double>(k)));
        std::swap(perm[k - 1], perm[std::min(j, k - 1)]);
    }
    return perm;
}

/// Sphere k of p stored at perm[k].
inline Particles permuted(const Particles& p, const std::vector<std::size_t>& perm) {
    Particles q = p;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const std::size_t to = perm[k];
        q.position[to] = p.position[k];
        q.velocity[to] = p.velocity[k];
        q.angular_velocity[to] = p.angular_velocity[k];
        q.orientation[to] = p.orientation[k];
        q.radius[to] = p.radius[k];
        q.mass[to] = p.mass[k];
        q.inertia[to] = p.inertia[k];
        q.fiber_id[to] = p.fiber_id[k];
        q.material[to] = p.material[k];
        q.fixed[to] = p.fixed[k];
    }
    return q;
}

/// Central difference (f(+h) - f(-h)) / (2 h) of a scalar function of one offset.
inline double central_difference(const std::function<double(double)>& f, double h) {
    return (f(h) - f(-h)) / (2.0 * h);
}

/// Unit vectors of the world axes.
inline const std::vector<Vec3>& world_axes() {
    static const std::vector<Vec3> axes{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    return axes;
}

/// The wall checks of sphere 0 against a term that `fresh()` builds anew for each evaluation
/// (so that no tangential history carries over): its force is minus the gradient of the
/// term's energy in its position (central differences of step h [m]), within fd_tolerance of
/// the force, and its torque is below torque_round_off r F (a force through the centre).
template <class MakeTerm>
void check_force_is_energy_gradient(MakeTerm&& fresh, const Particles& p0, double dt, double h,
                                    double fd_tolerance, double torque_round_off, double r) {
    auto t0 = fresh();
    const Evaluation e0 = evaluate(t0, p0, dt);
    const double F = e0.ft.force[0].norm();
    REQUIRE(F > 0.0);
    for (const Vec3& e : world_axes()) {
        const double dU = central_difference(
            [&](double x) {
                Particles p = p0;
                p.position[0] += x * e;
                auto t = fresh();
                return evaluate(t, p, dt).energy.potential;
            },
            h);
        CHECK(e0.ft.force[0].dot(e) == Approx(-dU).margin(fd_tolerance * F));
    }
    CHECK(e0.ft.torque[0].norm() <= torque_round_off * r * F);
}

/// From a fresh history, one evaluation's spring energy 1/2 k_t |v_t dt|^2 is quadratic in the
/// slip velocities of sphere 0 (radius r [m]): its tangential force (perpendicular to the
/// contact normal n) is -dU/dv / dt and its torque -dU/d(omega r) r / dt, by central
/// differences of step h [m/s], within fd_tolerance of the force F.
template <class MakeTerm>
void check_slip_is_spring_gradient(MakeTerm&& fresh, const Particles& p0, const Vec3& n, double dt,
                                   double h, double fd_tolerance, double r) {
    auto t0 = fresh();
    const Evaluation e0 = evaluate(t0, p0, dt);
    const double F = e0.ft.force[0].norm();
    REQUIRE((e0.ft.force[0] - e0.ft.force[0].dot(n) * n).norm() > 1e-3 * F);
    const auto energy = [&](const Particles& p) {
        auto t = fresh();
        return evaluate(t, p, dt).energy.potential;
    };
    for (const Vec3& e : world_axes()) {
        const Vec3 e_t = e - e.dot(n) * n;
        const double dU_dv = central_difference(
            [&](double x) {
                Particles p = p0;
                p.velocity[0] += x * e_t;
                return energy(p);
            },
            h);
        CHECK(e0.ft.force[0].dot(e_t) == Approx(-dU_dv / dt).margin(fd_tolerance * F));
        const double dU_dw = central_difference(
            [&](double x) {
                Particles p = p0;
                p.angular_velocity[0] += x / r * e;
                return energy(p);
            },
            h);
        CHECK(e0.ft.torque[0].dot(e) == Approx(-dU_dw * r / dt).margin(fd_tolerance * F * r));
    }
}

}  // namespace fiberdem::test
