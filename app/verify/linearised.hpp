#pragma once
// The linearised equations of motion of a small system about a rest state, M q'' + C q' + K q = 0,
// and their exact (modal) solution, for `fiberdem verify` (DESIGN.md §7). K and C are built by
// central differences of the forces and torques of the assembled force terms, so they are the
// model's own Jacobians, not a re-derivation.
//
// Coordinates: 6 per free sphere, (x, theta): the displacement of the centre [m] and the world-
// frame rotation vector [rad] with q = exp(theta) q_rest (the integrator's convention). The mass
// vector holds (m, m, m, I, I, I) per free sphere.

#include <Eigen/Core>
#include <complex>
#include <memory>
#include <vector>

#include "lib/force/force_term.hpp"

namespace fiberdem::app {

struct Linearised {
    std::vector<std::size_t> free;  ///< the sphere of each block of 6 coordinates
    Eigen::VectorXd mass;           ///< diagonal of M [kg, kg m^2]
    Eigen::MatrixXd K;              ///< stiffness -d(F, tau)/d(x, theta) [N/m, N, N m]
    Eigen::MatrixXd C;              ///< damping -d(F, tau)/d(v, omega)
};

/// Linearises the terms about `rest` (velocities zero). h_x [m] and h_theta [rad] are the
/// difference steps; K is Richardson-extrapolated from central differences at h and 2h (error
/// O(h^4)), so about 1e-4 of s_0 and 1e-4 rad balance truncation against round-off.
/// The difference step for linearise: this fraction of s_0 [m], and in rad.
inline constexpr double linearise_step = 1e-4;

Linearised linearise(const Particles& rest, std::vector<std::unique_ptr<ForceTerm>>& terms,
                     double h_x, double h_theta);

/// The coordinates q of state `now` relative to `rest`.
Eigen::VectorXd coordinates(const Particles& rest, const Particles& now,
                            const std::vector<std::size_t>& free);

/// Sets positions, orientations, velocities and angular velocities of p to rest + q, q_dot.
void set_coordinates(Particles& p, const Particles& rest, const std::vector<std::size_t>& free,
                     const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot);

/// Undamped modes: K phi = omega^2 M phi (generalized symmetric eigenproblem), phi M-orthonormal,
/// omega ascending; and the exact response from (q0, v0): every mode oscillates at its own
/// frequency, zero modes move uniformly.
class UndampedModes {
  public:
    explicit UndampedModes(const Linearised& lin);
    const Eigen::VectorXd& omega() const { return omega_; }  ///< [rad/s], ascending
    const Eigen::MatrixXd& phi() const { return phi_; }      ///< columns M-orthonormal
    /// q(t) of the free response from q(0) = q0, q'(0) = v0.
    Eigen::VectorXd response(double t, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0) const;

  private:
    Eigen::VectorXd mass_;
    Eigen::VectorXd omega_;
    Eigen::MatrixXd phi_;
};

/// Damped response of the first-order system z = (q, q'), z' = A z with
/// A = [0 I; -M^-1 K, -M^-1 C] (non-proportional damping allowed), at the sample times
/// k dt_sample, k = 0 .. samples. Computed in frequency-scaled undamped modal coordinates (masses
/// and inertias differ by orders of magnitude) by repeated application of the matrix exponential
/// exp(A dt_sample) (Pade, scaling and squaring): no eigenvectors, so nearly critically damped
/// modes cost no accuracy. Needs a system without rigid-body modes (e.g. one clamped sphere).
class DampedResponse {
  public:
    DampedResponse(const Linearised& lin, const Eigen::VectorXd& q0, const Eigen::VectorXd& v0,
                   double dt_sample, long samples);
    /// q(t) at a sample time t = k dt_sample [s]; throws std::out_of_range at any other time.
    Eigen::VectorXd q(double t) const;
    /// Largest undamped modal frequency [rad/s].
    double omega_max() const { return omega_max_; }

  private:
    double dt_sample_;
    std::vector<Eigen::VectorXd> q_;  ///< q at k dt_sample
    double omega_max_ = 0.0;
};

/// Static displacement K q = f for a system without rigid-body modes (LDLT solve).
Eigen::VectorXd static_solution(const Linearised& lin, const Eigen::VectorXd& f);

}  // namespace fiberdem::app
