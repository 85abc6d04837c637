#include "lib/wall/plane_wall.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>

#include "lib/contact/hertz_time_step.hpp"
#include "lib/parallel.hpp"
#include "lib/wall/wall_contact.hpp"

namespace fiberdem {

PlaneWallTerm::PlaneWallTerm(std::vector<PlaneWall> walls,
                             std::vector<ContactMaterial> sphere_materials, double v_impact)
    : walls_(std::move(walls)),
      sphere_materials_(std::move(sphere_materials)),
      v_impact_(v_impact),
      history_(walls_.size()),
      wall_force_(walls_.size(), Vec3::Zero()),
      wall_contacts_(walls_.size(), 0) {
    for (PlaneWall& w : walls_) {
        assert(std::abs(w.normal.norm() - 1.0) < 1e-12);
        if (w.bounded()) {
            // Keep the in-plane axis exactly orthogonal to the normal.
            w.axis = (w.axis - w.axis.dot(w.normal) * w.normal).normalized();
        }
        pairs_.push_back(wall_pairs(w.material, sphere_materials_));
    }
}

std::string PlaneWallTerm::describe() const {
    std::size_t planes = 0, rectangles = 0, moving = 0;
    for (const PlaneWall& w : walls_) {
        (w.bounded() ? rectangles : planes) += 1;
        moving += w.motion.moving() ? 1 : 0;
    }
    std::ostringstream s;
    s << planes << " infinite plane" << (planes == 1 ? "" : "s") << ", " << rectangles
      << " rectangle" << (rectangles == 1 ? "" : "s") << " (" << moving
      << " moving), tangential history, Coulomb friction";
    return s.str();
}

template <bool Bounded>
TermEnergy PlaneWallTerm::compute_wall(std::size_t w, const Particles& p, ForceTorque& ft,
                                       const StepContext& ctx) {
    const PlaneWall& wall = walls_[w];
    auto& history = history_[w];
    history.resize(p.size(), Vec3::Zero());
    // Where the wall is now.
    const WallPose pose = wall_pose(wall.motion, ctx.time);
    const Vec3 point = pose.to_world(wall.point);
    const Vec3 normal = pose.direction_to_world(wall.normal);
    const Vec3 axis_u = pose.direction_to_world(wall.axis);
    const Vec3 axis_v = normal.cross(axis_u);

    // Spheres in blocks on the threads; each sphere writes only its own force and history.
    struct Partial {
        TermEnergy energy;
        Vec3 force_on_wall = Vec3::Zero();
        std::size_t contacts = 0;
        Partial& operator+=(const Partial& o) {
            energy += o.energy;
            force_on_wall += o.force_on_wall;
            contacts += o.contacts;
            return *this;
        }
    };
    const Partial sum = parallel_reduce<Partial>(p.size(), [&](std::size_t begin, std::size_t end) {
        Partial part;
        for (std::size_t i = begin; i < end; ++i) {
            if (p.fixed[i]) continue;
            const Vec3 d = p.position[i] - point;
            const double h = d.dot(normal);  // signed distance from the plane
            const double r = p.radius[i];
            double delta = 0.0;
            Vec3 n = normal;
            if constexpr (!Bounded) {
                delta = r - h;
            } else {
                if (std::abs(h) >= r) {
                    delta = 0.0;
                } else {
                    // Closest point of the plate: clamp the in-plane coordinates.
                    const double a = d.dot(axis_u), b = d.dot(axis_v);
                    const double a_c = std::clamp(a, -wall.half_u, wall.half_u);
                    const double b_c = std::clamp(b, -wall.half_v, wall.half_v);
                    if (a_c == a && b_c == b) {
                        // Face: the side the centre is on.
                        delta = r - std::abs(h);
                        if (h < 0.0) n = -normal;
                    } else {
                        // Edge or corner.
                        const Vec3 gap = d - a_c * axis_u - b_c * axis_v;
                        const double dist = gap.norm();
                        delta = r - dist;
                        if (delta > 0.0) n = gap / dist;
                    }
                }
            }
            if (delta <= 0.0) {
                history[i] = Vec3::Zero();  // the contact opened: its history is gone
                continue;
            }
            const WallContactOutcome o =
                wall_contact(pairs_[w][p.material[i]], p, i, delta, n, wall.motion, ctx.time,
                             history[i], ctx.dt, ft);
            part.force_on_wall -= o.force_on_sphere;
            part.energy.potential += o.energy;
            part.energy.dissipation += o.dissipation;
            part.energy.work += o.work_power;
            ++part.contacts;
        }
        return part;
    });
    wall_force_[w] = sum.force_on_wall;
    wall_contacts_[w] = sum.contacts;
    return sum.energy;
}

TermEnergy PlaneWallTerm::compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) {
    TermEnergy total;
    for (std::size_t w = 0; w < walls_.size(); ++w)
        total += walls_[w].bounded() ? compute_wall<true>(w, p, ft, ctx)
                                     : compute_wall<false>(w, p, ft, ctx);
    return total;
}

std::vector<TimeStepLimit> PlaneWallTerm::time_step_limits(const Particles& p) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    std::vector<TimeStepLimit> best;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.fixed[i]) continue;
            const auto c = HertzMindlinCoefficients::from(pairs_[w][p.material[i]], p.radius[i],
                                                          inf, p.mass[i], inf);
            keep_smallest(best, hertz_time_step_limits(name(), c, v_impact_));
        }
    }
    return best;
}

}  // namespace fiberdem
