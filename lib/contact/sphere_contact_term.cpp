#include "lib/contact/sphere_contact_term.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>
#include <tuple>

#include "lib/contact/hertz_time_step.hpp"

namespace fiberdem {

SphereContactTerm::SphereContactTerm(std::vector<ContactMaterial> materials, const Bonds* bonds,
                                     double skin, double v_impact)
    : materials_(std::move(materials)),
      pairs_(materials_),
      bonds_(bonds),
      v_impact_(v_impact),
      list_(skin) {
    assert(skin > 0.0);
}

std::string SphereContactTerm::describe() const {
    std::ostringstream s;
    s << "Verlet list (skin " << list_.skin() << " m, cell list), tangential history, Coulomb "
      << "friction" << (bonds_ != nullptr && bonds_->size() > 0 ? ", bonded pairs excluded" : "");
    return s.str();
}

void SphereContactTerm::rebuild(const Particles& p) {
    list_.build(p, bonded_exclusions(bonds_, p.size()));
    std::swap(history_, old_history_);
    list_.carry_over(old_history_, history_, Vec3(Vec3::Zero()));
    intact_at_build_ = bonds_ != nullptr ? bonds_->count_intact() : 0;
}

TermEnergy SphereContactTerm::compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) {
    const std::size_t n = p.size();
    if (inv_mass_.size() != n) {
        inv_mass_.resize(n);
        for (std::size_t i = 0; i < n; ++i) inv_mass_[i] = p.fixed[i] ? 0.0 : 1.0 / p.mass[i];
    }
    // A broken bond turns its pair into a contact pair: rebuild so that the list has it.
    const bool bonds_changed = bonds_ != nullptr && bonds_->count_intact() != intact_at_build_;
    if (bonds_changed || list_.stale(p)) rebuild(p);

    TermEnergy total;
    std::size_t contacts = 0;
    double max_overlap = 0.0;
    const auto& row_start = list_.row_start();
    const auto& partner = list_.partner();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 x_i = p.position[i];
        const double r_i = p.radius[i];
        for (std::int32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
            const std::int32_t j = partner[k];
            const Vec3 d = x_i - p.position[j];  // from j to i
            const double r_sum = r_i + p.radius[j];
            const double dist2 = d.squaredNorm();
            if (dist2 >= r_sum * r_sum) {
                history_[k] = Vec3::Zero();  // the contact opened: its history is gone
                continue;
            }
            const double dist = std::sqrt(dist2);
            const double delta = r_sum - dist;
            const Vec3 n_ji = d / dist;
            // Both contact points at the middle of the overlap: arm_i = -(r_i - delta/2) n,
            // arm_j = +(r_j - delta/2) n, the same point seen from both centres, so that the
            // torques conserve angular momentum exactly.
            const Vec3 arm_i = -(r_i - 0.5 * delta) * n_ji;
            const Vec3 arm_j = (p.radius[j] - 0.5 * delta) * n_ji;
            const Vec3 v_rel = p.velocity[i] + p.angular_velocity[i].cross(arm_i) - p.velocity[j] -
                               p.angular_velocity[j].cross(arm_j);
            const HertzMindlinPair& pair = pairs_(p.material[i], p.material[j]);
            const HertzMindlinCoefficients c{pair.Y_star,
                                             pair.G_star,
                                             r_i * p.radius[j] / r_sum,
                                             1.0 / (inv_mass_[i] + inv_mass_[j]),
                                             pair.beta,
                                             pair.mu};
            const ContactResult r =
                hertz_mindlin(c, ContactKinematics{delta, n_ji, v_rel}, history_[k], ctx.dt);
            ft.force[i] += r.force_on_a;
            ft.force[j] -= r.force_on_a;
            ft.torque[i] += arm_i.cross(r.force_on_a);
            ft.torque[j] -= arm_j.cross(r.force_on_a);
            total.potential += r.energy;
            total.dissipation += r.dissipation;
            ++contacts;
            max_overlap = std::max(max_overlap, delta);
        }
    }
    contacts_ = contacts;
    max_overlap_ = max_overlap;
    return total;
}

std::vector<TimeStepLimit> SphereContactTerm::time_step_limits(const Particles& p) const {
    // Every pair of distinct sphere kinds (material, radius, mass) that can meet.
    std::vector<std::tuple<std::int32_t, double, double>> kinds;
    for (std::size_t i = 0; i < p.size(); ++i)
        kinds.emplace_back(p.material[i], p.radius[i], p.mass[i]);
    std::sort(kinds.begin(), kinds.end());
    kinds.erase(std::unique(kinds.begin(), kinds.end()), kinds.end());
    if (kinds.size() > 64) {
        // Many kinds: per material the smallest radius and mass bound the limits from below.
        std::vector<std::tuple<std::int32_t, double, double>> worst;
        for (const auto& [mat, r, m] : kinds) {
            if (worst.empty() || std::get<0>(worst.back()) != mat) {
                worst.emplace_back(mat, r, m);
            } else {
                std::get<1>(worst.back()) = std::min(std::get<1>(worst.back()), r);
                std::get<2>(worst.back()) = std::min(std::get<2>(worst.back()), m);
            }
        }
        kinds = worst;
    }
    std::vector<TimeStepLimit> best;
    for (std::size_t a = 0; a < kinds.size(); ++a)
        for (std::size_t b = a; b < kinds.size(); ++b) {
            const auto& [mat_a, r_a, m_a] = kinds[a];
            const auto& [mat_b, r_b, m_b] = kinds[b];
            const auto c = HertzMindlinCoefficients::from(pairs_(mat_a, mat_b), r_a, r_b, m_a, m_b);
            keep_smallest(best, hertz_time_step_limits(name(), c, v_impact_));
        }
    return best;
}

}  // namespace fiberdem
