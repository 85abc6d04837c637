#include "lib/contact/reference_contacts.hpp"

#include <set>

#include "lib/contact/sphere_pair.hpp"

namespace fiberdem {

ReferenceSphereContacts::ReferenceSphereContacts(std::vector<ContactMaterial> materials,
                                                 const Bonds* bonds)
    : pairs_(materials), bonds_(bonds) {}

TermEnergy ReferenceSphereContacts::compute(const Particles& p, ForceTorque& ft,
                                            const StepContext& ctx) {
    using Pair = std::pair<std::int32_t, std::int32_t>;
    std::set<Pair> bonded;
    if (bonds_ != nullptr)
        for (std::size_t b = 0; b < bonds_->size(); ++b)
            if (bonds_->intact[b]) bonded.insert(std::minmax(bonds_->i[b], bonds_->j[b]));
    const auto sphere = [&](std::size_t k) {
        return SphereOf<double>{p.velocity[k], p.angular_velocity[k], p.radius[k], p.mass[k],
                                p.fixed[k] ? 1.0 : 0.0};
    };
    std::map<Pair, Vec3> touching;
    TermEnergy e;
    const auto n = static_cast<std::int32_t>(p.size());
    for (std::int32_t i = 0; i < n; ++i)
        for (std::int32_t j = i + 1; j < n; ++j) {
            if ((p.fixed[i] && p.fixed[j]) || bonded.count({i, j})) continue;
            const Vec3 d = p.position[i] - p.position[j];
            const double r_sum = p.radius[i] + p.radius[j];
            if (d.squaredNorm() >= r_sum * r_sum) continue;  // apart: the history is gone
            const auto last = history_.find({i, j});
            Vec3 xi = last != history_.end() ? last->second : Vec3(Vec3::Zero());
            const SpherePairResult r =
                sphere_pair<double>(pairs_(p.material[i], p.material[j]), sphere(i), sphere(j), d,
                                    d.squaredNorm(), xi, ctx.dt);
            ft.force[i] += r.force_on_i;
            ft.force[j] -= r.force_on_i;
            ft.torque[i] += r.torque_on_i;
            ft.torque[j] += r.torque_on_j;
            e.potential += r.energy;
            e.dissipation += r.dissipation;
            touching.emplace(Pair{i, j}, xi);
        }
    history_ = std::move(touching);
    return e;
}

}  // namespace fiberdem
