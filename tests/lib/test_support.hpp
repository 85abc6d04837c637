#pragma once
// Helpers shared by the lib/ tests: a seeded random source for states, rotations by a world-frame
// rotation vector, two-sphere bond setups with two different materials, fiber chains, and a term
// that adds nothing.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "lib/bond/bond_coefficients.hpp"
#include "lib/bond/cohesion_fiber_bond.hpp"
#include "lib/force/force_term.hpp"
#include "lib/math.hpp"
#include "lib/state/particles.hpp"

namespace fiberdem::test {

/// A term that adds no force and is not centre-of-mass neutral: with it a Simulation uses only
/// the lab-frame energy check.
class NoForceTerm final : public ForceTerm {
  public:
    std::string name() const override { return "nothing"; }
    std::string describe() const override { return "adds no force"; }
    TermEnergy compute(const Particles&, ForceTorque&, const StepContext&) override { return {}; }
    std::vector<TimeStepLimit> time_step_limits(const Particles&) const override { return {}; }
};

/// Seeded random numbers; every test uses a fixed seed so that a failure reproduces.
class Random {
  public:
    explicit Random(std::uint64_t seed) : gen_(seed) {}

    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(gen_);
    }
    /// Components uniform in [-scale, scale].
    Vec3 vector(double scale) {
        return Vec3(uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale));
    }
    /// Uniform on the unit sphere.
    Vec3 unit_vector() {
        std::normal_distribution<double> g;
        Vec3 u(g(gen_), g(gen_), g(gen_));
        return u.normalized();
    }
    /// Uniform on SO(3): a normalised Gaussian quaternion.
    Quat rotation() {
        std::normal_distribution<double> g;
        Quat q(g(gen_), g(gen_), g(gen_), g(gen_));
        return q.normalized();
    }

  private:
    std::mt19937_64 gen_;
};

/// q turned by the world-frame rotation vector phi [rad], applied on the left: exp(phi) q.
inline Quat turned(const Vec3& phi, const Quat& q) {
    return (quat_from_rotation_vector(phi) * q).normalized();
}

/// A world_from_body rotation whose body x axis is the unit vector x_axis (any roll about it).
inline Quat frame_with_x(const Vec3& x_axis) {
    Mat3 world_from_body;
    world_from_body.col(0) = x_axis;
    world_from_body.col(1) = x_axis.unitOrthogonal();
    world_from_body.col(2) = x_axis.cross(world_from_body.col(1));
    return Quat(world_from_body).normalized();
}

/// The same two spheres with i and j exchanged.
inline BondEnds swapped(const BondEnds& e) {
    return BondEnds{e.x_j, e.x_i, e.v_j, e.v_i, e.omega_j, e.omega_i, e.q_j, e.q_i};
}

/// A solid sphere of the given radius [m] and density [kg/m^3].
inline BondSphere solid_sphere(double r, double density, const FiberMaterial& m) {
    const double mass = density * 4.0 / 3.0 * pi * r * r * r;
    return BondSphere{r, mass, 0.4 * mass * r * r, m};
}

// Two different fiber materials and unequal radii, used wherever a generic bond is needed.
inline constexpr FiberMaterial material_a{1.0e7, 0.3, 0.3, 0.2};
inline constexpr FiberMaterial material_b{3.0e7, 0.4, 0.5, 0.4};
inline constexpr double r_a = 0.5e-3;       // [m]
inline constexpr double r_b = 0.7e-3;       // [m]
inline constexpr double rho_a = 1000.0;     // [kg/m^3]
inline constexpr double rho_b = 1500.0;     // [kg/m^3]
inline constexpr double s_0_ab = 1.2e-3;    // rest length of the generic bond [m]
inline constexpr double s_max_ab = 1.6e-3;  // [m]

/// One bond in a rest configuration and in a deformed, moving state derived from it.
struct RandomBond {
    BondCoefficients c;
    BondStiffness k;  ///< c at s_0_ab
    BondRest rest;
    BondEnds at_rest;  ///< the configuration the rest state was taken from (zero velocities)
    BondEnds ends;     ///< the deformed, moving state
};

/// Random orientation and position of the rest configuration (keep_original_shape on), then a
/// random displacement of size `stretch` * s_0 of each centre, random rotations of each sphere of
/// up to `turn` [rad] per axis, random velocities up to `speed` [m/s] and angular velocities up to
/// speed / r_a [rad/s].
inline RandomBond random_bond(Random& rng, double stretch, double turn, double speed) {
    const BondSphere i = solid_sphere(r_a, rho_a, material_a);
    const BondSphere j = solid_sphere(r_b, rho_b, material_b);
    RandomBond b;
    b.c = BondCoefficients::from_materials(i, j, s_max_ab);
    b.k = b.c.at(s_0_ab);
    BondEnds& e = b.at_rest;
    e.x_i = rng.vector(1e-3);
    e.x_j = e.x_i + s_0_ab * rng.unit_vector();
    e.v_i = e.v_j = e.omega_i = e.omega_j = Vec3::Zero();
    e.q_i = rng.rotation();
    e.q_j = rng.rotation();
    b.rest = rest_from_current(e, r_a, r_b);

    b.ends = e;
    b.ends.x_i += rng.vector(stretch * s_0_ab);
    b.ends.x_j += rng.vector(stretch * s_0_ab);
    b.ends.q_i = turned(rng.vector(turn), e.q_i);
    b.ends.q_j = turned(rng.vector(turn), e.q_j);
    b.ends.v_i = rng.vector(speed);
    b.ends.v_j = rng.vector(speed);
    b.ends.omega_i = rng.vector(speed / r_a);
    b.ends.omega_j = rng.vector(speed / r_a);
    return b;
}

/// Points of a helix about z: radius R [m], turn per sphere a [rad], rise per sphere p [m].
inline std::vector<Vec3> helix(std::size_t n, double R, double a, double p, const Vec3& origin) {
    std::vector<Vec3> x;
    for (std::size_t k = 0; k < n; ++k) {
        const double phi = a * static_cast<double>(k);
        x.push_back(origin +
                    Vec3(R * std::cos(phi), R * std::sin(phi), p * static_cast<double>(k)));
    }
    return x;
}

/// Spheres at the given centres, all of radius r, density rho, material index 0, fiber 0.
inline Particles chain(const std::vector<Vec3>& x, double r, double rho) {
    Particles p;
    for (const Vec3& xk : x) p.add(xk, r, rho, 0, 0);
    return p;
}

}  // namespace fiberdem::test
