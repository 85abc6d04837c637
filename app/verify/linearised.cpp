#include "app/verify/linearised.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

#include "lib/math.hpp"

namespace fiberdem::app {

namespace {

// Generalised forces (F, tau) of the free spheres at state p.
Eigen::VectorXd generalized_forces(const Particles& p,
                                   std::vector<std::unique_ptr<ForceTerm>>& terms,
                                   const std::vector<std::size_t>& free) {
    ForceTorque ft;
    ft.reset(p.size());
    const StepContext ctx{0.0, 0.0};  // no time passes: histories stay as they are
    for (auto& t : terms) t->compute(p, ft, ctx);
    Eigen::VectorXd g(6 * static_cast<long>(free.size()));
    for (std::size_t a = 0; a < free.size(); ++a) {
        g.segment<3>(6 * static_cast<long>(a)) = ft.force[free[a]];
        g.segment<3>(6 * static_cast<long>(a) + 3) = ft.torque[free[a]];
    }
    return g;
}

}  // namespace

Linearised linearise(const Particles& rest, std::vector<std::unique_ptr<ForceTerm>>& terms,
                     double h_x, double h_theta) {
    Linearised lin;
    for (std::size_t i = 0; i < rest.size(); ++i)
        if (!rest.fixed[i]) lin.free.push_back(i);
    const long n = 6 * static_cast<long>(lin.free.size());
    lin.mass.resize(n);
    for (std::size_t a = 0; a < lin.free.size(); ++a) {
        const std::size_t i = lin.free[a];
        lin.mass.segment<3>(6 * static_cast<long>(a)).setConstant(rest.mass[i]);
        lin.mass.segment<3>(6 * static_cast<long>(a) + 3).setConstant(rest.inertia[i]);
    }
    lin.K.resize(n, n);
    lin.C.resize(n, n);
    Particles p = rest;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    for (long k = 0; k < n; ++k) {
        const bool rotation = (k % 6) >= 3;
        const double h = rotation ? h_theta : h_x;
        Eigen::VectorXd dq = zero;
        // Central differences at h and 2h, Richardson-combined: truncation O(h^4), so h can be
        // large enough that the round-off of the forces (relative eps/h) stays negligible.
        auto central = [&](double step) {
            dq[k] = step;
            set_coordinates(p, rest, lin.free, dq, zero);
            const Eigen::VectorXd plus = generalized_forces(p, terms, lin.free);
            set_coordinates(p, rest, lin.free, -dq, zero);
            const Eigen::VectorXd minus = generalized_forces(p, terms, lin.free);
            return Eigen::VectorXd(-(plus - minus) / (2.0 * step));
        };
        lin.K.col(k) = (4.0 * central(h) - central(2.0 * h)) / 3.0;
        dq[k] = h;
        // Damping forces are linear in the velocities at a fixed configuration.
        set_coordinates(p, rest, lin.free, zero, dq);
        const Eigen::VectorXd vplus = generalized_forces(p, terms, lin.free);
        set_coordinates(p, rest, lin.free, zero, -dq);
        const Eigen::VectorXd vminus = generalized_forces(p, terms, lin.free);
        lin.C.col(k) = -(vplus - vminus) / (2.0 * h);
    }
    // Exact Jacobians of an energy are symmetric; keep the symmetric part of the differences.
    lin.K = 0.5 * (lin.K + lin.K.transpose()).eval();
    lin.C = 0.5 * (lin.C + lin.C.transpose()).eval();
    return lin;
}

Eigen::VectorXd coordinates(const Particles& rest, const Particles& now,
                            const std::vector<std::size_t>& free) {
    Eigen::VectorXd q(6 * static_cast<long>(free.size()));
    for (std::size_t a = 0; a < free.size(); ++a) {
        const std::size_t i = free[a];
        q.segment<3>(6 * static_cast<long>(a)) = now.position[i] - rest.position[i];
        const Eigen::AngleAxisd turn(now.orientation[i] * rest.orientation[i].conjugate());
        q.segment<3>(6 * static_cast<long>(a) + 3) = turn.angle() * turn.axis();
    }
    return q;
}

void set_coordinates(Particles& p, const Particles& rest, const std::vector<std::size_t>& free,
                     const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) {
    for (std::size_t a = 0; a < free.size(); ++a) {
        const std::size_t i = free[a];
        const long o = 6 * static_cast<long>(a);
        p.position[i] = rest.position[i] + q.segment<3>(o);
        p.orientation[i] =
            (quat_from_rotation_vector(q.segment<3>(o + 3)) * rest.orientation[i]).normalized();
        p.velocity[i] = q_dot.segment<3>(o);
        p.angular_velocity[i] = q_dot.segment<3>(o + 3);
    }
}

UndampedModes::UndampedModes(const Linearised& lin) : mass_(lin.mass) {
    const Eigen::MatrixXd M = lin.mass.asDiagonal();
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(lin.K, M);
    const Eigen::VectorXd lambda = solver.eigenvalues();
    omega_ = lambda.cwiseMax(0.0).cwiseSqrt();
    phi_ = solver.eigenvectors();  // M-orthonormal
}

Eigen::VectorXd UndampedModes::response(double t, const Eigen::VectorXd& q0,
                                        const Eigen::VectorXd& v0) const {
    const Eigen::VectorXd a = phi_.transpose() * mass_.asDiagonal() * q0;
    const Eigen::VectorXd b = phi_.transpose() * mass_.asDiagonal() * v0;
    // Rigid-body modes have omega = 0 up to the round-off of the differences.
    const double omega_zero = 1e-6 * omega_.maxCoeff();
    Eigen::VectorXd eta(omega_.size());
    for (long k = 0; k < omega_.size(); ++k) {
        const double w = omega_[k];
        eta[k] =
            w <= omega_zero ? a[k] + b[k] * t : a[k] * std::cos(w * t) + b[k] / w * std::sin(w * t);
    }
    return phi_ * eta;
}

DampedResponse::DampedResponse(const Linearised& lin, const Eigen::VectorXd& q0,
                               const Eigen::VectorXd& v0, double dt_sample, long samples)
    : dt_sample_(dt_sample) {
    // In the undamped modes eta = phi^T M q (M-orthonormal phi), scaled by their frequencies,
    // w = (Omega eta, eta') obeys w' = [0 Omega; -Omega, -C_m] w with C_m = phi^T C phi.
    const long n = lin.mass.size();
    const UndampedModes modes(lin);
    const Eigen::VectorXd& omega = modes.omega();
    omega_max_ = omega.maxCoeff();
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    A.topRightCorner(n, n) = omega.asDiagonal();
    A.bottomLeftCorner(n, n) = -Eigen::MatrixXd(omega.asDiagonal());
    A.bottomRightCorner(n, n) = -(modes.phi().transpose() * lin.C * modes.phi());
    const Eigen::MatrixXd step = (A * dt_sample).exp();
    const Eigen::MatrixXd to_modes = modes.phi().transpose() * lin.mass.asDiagonal();
    const Eigen::MatrixXd back = modes.phi() * omega.cwiseInverse().asDiagonal();
    Eigen::VectorXd w(2 * n);
    w << omega.cwiseProduct(to_modes * q0), to_modes * v0;
    for (long k = 0; k <= samples; ++k) {
        q_.push_back(back * w.head(n));
        w = step * w;
    }
}

Eigen::VectorXd DampedResponse::q(double t) const {
    const long k = std::lround(t / dt_sample_);
    if (k < 0 || k >= static_cast<long>(q_.size()) ||
        std::abs(t - static_cast<double>(k) * dt_sample_) > 1e-6 * dt_sample_)
        throw std::out_of_range("DampedResponse: t is not a sample time");
    return q_[static_cast<std::size_t>(k)];
}

Eigen::VectorXd static_solution(const Linearised& lin, const Eigen::VectorXd& f) {
    return lin.K.ldlt().solve(f);
}

}  // namespace fiberdem::app
