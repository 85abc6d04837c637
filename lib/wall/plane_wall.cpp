#include "lib/wall/plane_wall.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>

#include "lib/contact/hertz_time_step.hpp"
#include "lib/cpu_dispatch.hpp"
#include "lib/parallel.hpp"
#include "lib/simd/lanes.hpp"
#include "lib/wall/wall_contact.hpp"

namespace fiberdem {

PlaneWallTerm::PlaneWallTerm(std::vector<PlaneWall> walls,
                             std::vector<ContactMaterial> sphere_materials, double v_impact)
    : walls_(std::move(walls)),
      sphere_materials_(std::move(sphere_materials)),
      v_impact_(v_impact),
      touching_(walls_.size()),
      next_(walls_.size()),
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

PlaneWallTerm::Partial& PlaneWallTerm::Partial::operator+=(const Partial& o) {
    energy += o.energy;
    force_on_wall += o.force_on_wall;
    contacts += o.contacts;
    return *this;
}

namespace {

using PlanePartial = PlaneWallTerm::Partial;
using PlaneNow = PlaneWallTerm::Now;

/// A sphere found touching the wall, with what the scan learnt of the contact.
struct WallTouch {
    std::int32_t sphere;
    double delta;
    Vec3 n, v_wall, history;
};

/// The contacts t[0 .. count) (count <= L::width) in the lanes of L: lane l is contact t[l];
/// lanes past count repeat contact 0 and are dropped. Adds each sphere's force and torque into
/// ft, its advanced history to `found` and its bookkeeping to `part`, in the order of t.
template <class L>
[[gnu::always_inline]] inline void touching_in_lanes(const std::vector<HertzMindlinPair>& pairs,
                                                     const Particles& p, double dt,
                                                     const WallTouch* t, int count, ForceTorque& ft,
                                                     PlaneWallTerm::Touching& found,
                                                     PlanePartial& part) {
    using V = Eigen::Matrix<L, 3, 1>;
    auto at = [&](int l) -> const WallTouch& { return t[l < count ? l : 0]; };
    auto sphere = [&](int l) { return static_cast<std::size_t>(at(l).sphere); };
    auto pair = [&](int l) -> const HertzMindlinPair& { return pairs[p.material[sphere(l)]]; };
    const L r = lanes<L>([&](int l) { return p.radius[sphere(l)]; });
    const HertzMindlinCoefficientsOf<L> c{lanes<L>([&](int l) { return pair(l).Y_star; }),
                                          lanes<L>([&](int l) { return pair(l).G_star; }),
                                          r,
                                          lanes<L>([&](int l) { return p.mass[sphere(l)]; }),
                                          lanes<L>([&](int l) { return pair(l).beta; }),
                                          lanes<L>([&](int l) { return pair(l).mu; })};
    V xi = lanes3<L>([&](int l) { return at(l).history; });
    const WallContactOf<L> o = wall_contact_of<L>(
        c, lanes<L>([&](int l) { return at(l).delta; }), lanes3<L>([&](int l) { return at(l).n; }),
        r, lanes3<L>([&](int l) { return p.velocity[sphere(l)]; }),
        lanes3<L>([&](int l) { return p.angular_velocity[sphere(l)]; }),
        lanes3<L>([&](int l) { return at(l).v_wall; }), xi, dt,
        lanes<L>([&](int l) { return pair(l).k_c; }));
    for (int l = 0; l < count; ++l) {
        const auto i = static_cast<std::size_t>(t[l].sphere);
        const Vec3 force = lane(o.force, l);
        ft.force[i] += force;
        ft.torque[i] += lane(o.torque, l);
        found.sphere.push_back(t[l].sphere);
        found.history.push_back(lane(xi, l));
        part.force_on_wall -= force;
        part.energy.potential += o.energy[l];
        part.energy.dissipation += o.dissipation[l];
        part.energy.work += o.work_power[l];
        ++part.contacts;
    }
}

/// Spheres [begin, end) against one wall; each sphere writes only its own force. The spheres in
/// contact take their history from `last` (the previous step's contacts, ascending) and leave
/// it, advanced, in `found`. The contacts are evaluated L::width at a time.
template <bool Bounded, class L>
[[gnu::always_inline]] inline PlanePartial plane_block_of(
    const PlaneWall& wall, const PlaneNow& at, const std::vector<HertzMindlinPair>& pairs,
    const Particles& p, ForceTorque& ft, const StepContext& ctx,
    const PlaneWallTerm::Touching& last, PlaneWallTerm::Touching& found, std::size_t begin,
    std::size_t end) {
    constexpr int W = L::width;
    PlanePartial part;
    found.clear();
    WallTouch touch[W];
    int count = 0;
    auto a = static_cast<std::size_t>(
        std::lower_bound(last.sphere.begin(), last.sphere.end(), static_cast<std::int32_t>(begin)) -
        last.sphere.begin());
    // Spheres eight at a time: first whether any of them can touch (|h| < r for a plate, h < r
    // for a plane), without a branch per sphere; most spheres of a pile are far from its walls.
    constexpr std::size_t chunk = 8;
    const Vec3* __restrict x = p.position.data();
    const double* __restrict radius = p.radius.data();
    // h = x . n - point . n, which rounds differently from (x - point) . n below: the screen
    // allows for that (1e-12 of the terms, far above their rounding), so that it never skips a
    // sphere the exact test would take.
    const double offset = at.point.dot(at.normal);
    auto can_touch = [&](std::size_t i) {
        const double x_n = x[i].dot(at.normal);
        const double h = x_n - offset;
        const double reach = radius[i] + 1e-12 * (std::abs(x_n) + std::abs(offset));
        return Bounded ? std::abs(h) < reach : h < reach;
    };
    for (std::size_t c0 = begin; c0 < end; c0 += chunk) {
        const std::size_t c1 = std::min(end, c0 + chunk);
        bool near = false;
        if (c1 - c0 == chunk) {
            // A whole chunk: a fixed count, which the compiler unrolls into straight code.
            for (std::size_t k = 0; k < chunk; ++k) near |= can_touch(c0 + k);
        } else {
            for (std::size_t i = c0; i < c1; ++i) near |= can_touch(i);
        }
        if (!near) continue;
        for (std::size_t i = c0; i < c1; ++i) {
            if (p.fixed[i]) continue;
            const double r = p.radius[i];
            const auto [delta, n] = plane_contact_point<Bounded>(wall, at, p.position[i], r);
            if (delta <= 0.0) continue;  // no contact, or it opened: no history
            const auto sphere = static_cast<std::int32_t>(i);
            while (a < last.sphere.size() && last.sphere[a] < sphere) ++a;
            const Vec3 history = a < last.sphere.size() && last.sphere[a] == sphere
                                     ? last.history[a]
                                     : Vec3(Vec3::Zero());
            const Vec3 v_wall =
                wall.motion.moving()
                    ? wall.motion.point_velocity(p.position[i] - (r - 0.5 * delta) * n, ctx.time)
                    : Vec3(Vec3::Zero());
            touch[count++] = {sphere, delta, n, v_wall, history};
            if (count == W) {
                touching_in_lanes<L>(pairs, p, ctx.dt, touch, count, ft, found, part);
                count = 0;
            }
        }
    }
    if (count > 0) touching_in_lanes<L>(pairs, p, ctx.dt, touch, count, ft, found, part);
    return part;
}

/// The block in the lanes this CPU runs fastest (in_fastest_lanes).
template <bool Bounded>
PlanePartial plane_block(const PlaneWall& wall, const PlaneNow& at,
                         const std::vector<HertzMindlinPair>& pairs, const Particles& p,
                         ForceTorque& ft, const StepContext& ctx,
                         const PlaneWallTerm::Touching& last, PlaneWallTerm::Touching& found,
                         std::size_t begin, std::size_t end) {
    return in_fastest_lanes([&]<class L>() FIBERDEM_LANES_LOOP {
        return plane_block_of<Bounded, L>(wall, at, pairs, p, ft, ctx, last, found, begin, end);
    });
}

}  // namespace

void PlaneWallTerm::prepare(const Particles& p, const StepContext& ctx) {
    const std::size_t blocks = block_count(p.size());
    now_.resize(walls_.size());
    block_.resize(walls_.size());
    sums_.resize(walls_.size());
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        // Where the wall is now.
        const PlaneWall& wall = walls_[w];
        const WallPose pose = wall_pose(wall.motion, ctx.time);
        PlaneNow& at = now_[w];
        at.point = pose.to_world(wall.point);
        at.normal = pose.direction_to_world(wall.normal);
        at.axis_u = pose.direction_to_world(wall.axis);
        at.axis_v = at.normal.cross(at.axis_u);
        block_[w].resize(blocks);
        sums_[w].prepare(p.size());
    }
}

TermEnergy PlaneWallTerm::compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) {
    prepare(p, ctx);
    // Each block against every wall in turn: a sphere gets its walls' forces in wall order.
    parallel_blocks(p.size(), [&](std::size_t begin, std::size_t end) {
        const std::size_t b = begin / parallel_block;
        for (std::size_t w = 0; w < walls_.size(); ++w) {
            const auto& last = touching_[w];
            auto& found = block_[w][b];
            sums_[w][b] = walls_[w].bounded()
                              ? plane_block<true>(walls_[w], now_[w], pairs_[w], p, ft, ctx, last,
                                                  found, begin, end)
                              : plane_block<false>(walls_[w], now_[w], pairs_[w], p, ft, ctx, last,
                                                   found, begin, end);
        }
    });
    return finish();
}

TermEnergy PlaneWallTerm::finish() {
    TermEnergy total;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        // The new contacts, joined in block order (ascending by sphere). The lists keep their
        // capacity: no allocation per step once the contacts stop growing.
        Touching& next = next_[w];
        next.clear();
        for (const Touching& b : block_[w]) {
            next.sphere.insert(next.sphere.end(), b.sphere.begin(), b.sphere.end());
            next.history.insert(next.history.end(), b.history.begin(), b.history.end());
        }
        std::swap(touching_[w], next);
        const PlanePartial sum = sums_[w].total();
        wall_force_[w] = sum.force_on_wall;
        wall_contacts_[w] = sum.contacts;
        total += sum.energy;
    }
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

void PlaneWallTerm::export_state(StateArchive& out, const std::string& prefix) const {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        const std::string at = prefix + std::to_string(w) + ".";
        out.put(at + "sphere", touching_[w].sphere);
        out.put(at + "history", touching_[w].history);
    }
}

void PlaneWallTerm::import_state(const StateArchive& in, const std::string& prefix) {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        const std::string at = prefix + std::to_string(w) + ".";
        Touching& t = touching_[w];
        t.sphere = in.get<std::int32_t>(at + "sphere");
        t.history = in.get<Vec3>(at + "history", t.sphere.size());
        // plane_block walks this list alongside the spheres: it must ascend.
        for (std::size_t k = 0; k < t.sphere.size(); ++k)
            if (t.sphere[k] < 0 || (k > 0 && t.sphere[k] <= t.sphere[k - 1]))
                throw StateError("state array \"" + at + "sphere\" is not ascending");
    }
}

}  // namespace fiberdem
