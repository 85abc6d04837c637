#include "lib/integrate/clamps.hpp"

#include <algorithm>
#include <cassert>

#include "lib/parallel.hpp"

namespace fiberdem {

Clamps::Clamps(const Particles& p, std::vector<ClampMotion> groups) {
    for (ClampMotion& m : groups) {
        assert(!m.spheres.empty());
        Group g;
        g.centre0 = Vec3::Zero();
        for (const std::int32_t i : m.spheres) {
            assert(p.fixed[i]);
            g.centre0 += p.position[i];
        }
        g.centre0 /= static_cast<double>(m.spheres.size());
        for (const std::int32_t i : m.spheres) {
            g.offset0.push_back(p.position[i] - g.centre0);
            g.orientation0.push_back(p.orientation[i]);
        }
        g.motion = std::move(m);
        groups_.push_back(std::move(g));
    }
}

Vec3 Clamps::centre(std::size_t g, double t) const {
    return groups_[g].centre0 + t * groups_[g].motion.velocity;
}

void Clamps::place(Particles& p, double t, std::vector<double>* moved) const {
    for (std::size_t k = 0; k < groups_.size(); ++k) {
        const Group& g = groups_[k];
        if (!g.motion.moving()) continue;
        const Quat turn = quat_from_rotation_vector(t * g.motion.angular_velocity);
        const Vec3 c = centre(k, t);
        for (std::size_t s = 0; s < g.motion.spheres.size(); ++s) {
            const auto i = static_cast<std::size_t>(g.motion.spheres[s]);
            const Vec3 arm = turn * g.offset0[s];
            const Vec3 x = c + arm;
            if (moved != nullptr) {
                double& m = (*moved)[i / parallel_block];
                m = std::max(m, (x - p.position[i]).norm());
            }
            p.position[i] = x;
            p.orientation[i] = (turn * g.orientation0[s]).normalized();
            p.velocity[i] = g.motion.velocity + g.motion.angular_velocity.cross(arm);
            p.angular_velocity[i] = g.motion.angular_velocity;
        }
    }
}

double Clamps::power(const Particles& p, const ForceTorque& ft) const {
    double w = 0.0;
    for (const Group& g : groups_) {
        if (!g.motion.moving()) continue;
        for (const std::int32_t i : g.motion.spheres)
            w -= ft.force[i].dot(p.velocity[i]) + ft.torque[i].dot(p.angular_velocity[i]);
    }
    return w;
}

Clamps::Reaction Clamps::reaction(std::size_t g, const Particles& p, const ForceTorque& ft,
                                  double t) const {
    Reaction r;
    const Vec3 c = centre(g, t);
    for (const std::int32_t i : groups_[g].motion.spheres) {
        r.force += ft.force[i];
        r.torque += ft.torque[i] + (p.position[i] - c).cross(ft.force[i]);
    }
    return r;
}

}  // namespace fiberdem
