#include "lib/wall/plane_wall.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace fiberdem {

PlaneWallTerm::PlaneWallTerm(std::vector<PlaneWall> walls,
                             std::vector<ContactMaterial> sphere_materials, double v_impact)
    : walls_(std::move(walls)),
      sphere_materials_(std::move(sphere_materials)),
      v_impact_(v_impact),
      history_(walls_.size()),
      wall_force_(walls_.size(), Vec3::Zero()) {}

std::string PlaneWallTerm::describe() const {
    std::ostringstream s;
    s << walls_.size() << " infinite plane" << (walls_.size() == 1 ? "" : "s")
      << ", tangential history, Coulomb friction";
    return s.str();
}

TermEnergy PlaneWallTerm::compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    TermEnergy total;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        const PlaneWall& wall = walls_[w];
        auto& history = history_[w];
        history.resize(p.size(), Vec3::Zero());
        wall_force_[w] = Vec3::Zero();
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double gap = (p.position[i] - wall.point).dot(wall.normal);
            const double delta = p.radius[i] - gap;
            if (delta <= 0.0) {
                history[i] = Vec3::Zero();  // the contact opened: its history is gone
                continue;
            }
            // Contact point at the middle of the overlap.
            const Vec3 arm = -(p.radius[i] - 0.5 * delta) * wall.normal;
            const ContactKinematics k{delta, wall.normal,
                                      p.velocity[i] + p.angular_velocity[i].cross(arm)};
            const auto c = HertzMindlinCoefficients::from(
                sphere_materials_[p.material[i]], wall.material, p.radius[i], inf, p.mass[i], inf);
            const ContactResult r = hertz_mindlin(c, k, history[i], ctx.dt);
            ft.force[i] += r.force_on_a;
            ft.torque[i] += arm.cross(r.force_on_a);
            wall_force_[w] -= r.force_on_a;
            total.potential += r.energy;
            total.dissipation += r.dissipation;
        }
    }
    return total;
}

std::vector<TimeStepLimit> hertz_time_step_limits(const std::string& term,
                                                  const HertzMindlinCoefficients& c, double v) {
    // Largest overlap of a Hertz impact at speed v, and the tangent stiffness there.
    const double delta_max =
        std::pow(15.0 * c.m_star * v * v / (16.0 * c.Y_star * std::sqrt(c.R_star)), 0.4);
    const double k_max = 2.0 * c.Y_star * std::sqrt(c.R_star * delta_max);
    const double omega = std::sqrt(k_max / c.m_star);
    const double S_n = k_max;
    const double gamma_n = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(S_n * c.m_star);
    const double zeta = gamma_n / (2.0 * std::sqrt(k_max * c.m_star));
    const double t_c = 2.87 * std::pow(sqr(c.m_star) / (c.R_star * sqr(c.Y_star) * v), 0.2);

    TimeStepLimit stability{term, "Hertz normal at impact speed", damped_critical_step(omega, zeta),
                            omega, zeta};
    TimeStepLimit resolution{term, "Hertz collision time / 20", t_c / 20.0, 2.0 * pi / t_c, zeta};
    return {stability, resolution};
}

std::vector<TimeStepLimit> PlaneWallTerm::time_step_limits(const Particles& p) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    std::vector<TimeStepLimit> best;
    for (const PlaneWall& wall : walls_) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.fixed[i]) continue;
            const auto c = HertzMindlinCoefficients::from(
                sphere_materials_[p.material[i]], wall.material, p.radius[i], inf, p.mass[i], inf);
            auto limits = hertz_time_step_limits(name(), c, v_impact_);
            if (best.empty()) {
                best = limits;
                continue;
            }
            for (std::size_t k = 0; k < limits.size(); ++k)
                if (limits[k].dt < best[k].dt) best[k] = limits[k];
        }
    }
    return best;
}

}  // namespace fiberdem
