#include "lib/wall/mesh_wall.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <sstream>

#include "lib/contact/hertz_time_step.hpp"
#include "lib/wall/triangle_closest_point.hpp"
#include "lib/wall/wall_contact.hpp"

namespace fiberdem {

namespace {

// A sphere touches few features at once (three in the corner of a box); more are ignored.
constexpr int max_features = 16;

// Two contacts whose closest points are closer than this fraction of the radius are one (the
// same point found through two triangles by round-off).
constexpr double same_point = 1e-9;

// An unmatched new contact takes over the history of an unmatched old one of the same sphere
// when their normals are this close (a sphere rolling across an edge onto the next face).
constexpr double history_transfer_cos = 0.9;

using Found = MeshContactPoint;

TriangleClosest closest(const TriangleMesh& m, std::int32_t t, const Vec3& x) {
    const auto& tri = m.triangles[t];
    return closest_point_on_triangle(x, m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]]);
}

std::int32_t feature_of(const MeshTopology& topo, const TriangleMesh& m, std::int32_t t,
                        TriangleRegion region) {
    const auto& tri = m.triangles[t];
    const auto& e = topo.triangle_edges[t];
    switch (region) {
        case TriangleRegion::face:
            return topo.face_feature(t);
        case TriangleRegion::vertex_a:
            return topo.vertex_feature(tri[0]);
        case TriangleRegion::vertex_b:
            return topo.vertex_feature(tri[1]);
        case TriangleRegion::vertex_c:
            return topo.vertex_feature(tri[2]);
        case TriangleRegion::edge_ab:
            return topo.edge_feature(e[0]);
        case TriangleRegion::edge_bc:
            return topo.edge_feature(e[1]);
        case TriangleRegion::edge_ca:
            return topo.edge_feature(e[2]);
    }
    return -1;
}

// Every triangle in [first, last) of `list` has its closest point to x on `feature`.
bool all_agree(const MeshTopology& topo, const TriangleMesh& m, const std::int32_t* first,
               const std::int32_t* last, std::int32_t feature, const Vec3& x) {
    for (const std::int32_t* t = first; t != last; ++t)
        if (feature_of(topo, m, *t, closest(m, *t, x).region) != feature) return false;
    return true;
}

}  // namespace

MeshWallTerm::MeshWallTerm(std::vector<MeshWall> walls,
                           std::vector<ContactMaterial> sphere_materials, double v_impact)
    : sphere_materials_(std::move(sphere_materials)),
      v_impact_(v_impact),
      wall_force_(walls.size(), Vec3::Zero()) {
    for (MeshWall& def : walls) {
        Wall w;
        for ([[maybe_unused]] const auto& tri : def.mesh.triangles) {
            for (int k = 0; k < 3; ++k)
                assert(tri[k] >= 0 && static_cast<std::size_t>(tri[k]) < def.mesh.vertices.size());
            assert(tri[0] != tri[1] && tri[1] != tri[2] && tri[2] != tri[0]);
        }
        w.topology = build_topology(def.mesh);
        for (std::size_t t = 0; t < def.mesh.triangles.size(); ++t)
            w.face_normal.push_back(triangle_normal(def.mesh, t));
        w.pairs = wall_pairs(def.material, sphere_materials_);
        w.def = std::move(def);
        walls_.push_back(std::move(w));
    }
}

std::string MeshWallTerm::describe() const {
    std::size_t triangles = 0, moving = 0;
    for (const Wall& w : walls_) {
        triangles += w.def.mesh.triangles.size();
        moving += w.def.motion.moving() ? 1 : 0;
    }
    std::ostringstream s;
    s << walls_.size() << " mesh" << (walls_.size() == 1 ? "" : "es") << " (" << triangles
      << " triangles, " << moving << " moving), face/edge/vertex contact, grid search, "
      << "tangential history, Coulomb friction";
    return s.str();
}

TermEnergy MeshWallTerm::compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) {
    TermEnergy total;
    for (std::size_t w = 0; w < walls_.size(); ++w) total += compute_wall(walls_[w], w, p, ft, ctx);
    return total;
}

int MeshWallTerm::contact_points(const Wall& w, const Vec3& x, double r,
                                 std::span<const std::int32_t> candidates, Found* found) {
    const TriangleMesh& mesh = w.def.mesh;
    const MeshTopology& topo = w.topology;
    const double r2 = r * r;
    // Closest point of every triangle within reach; keep the valid features once.
    int n_found = 0;
    Found nearest{-1, -1, Vec3::Zero(), std::numeric_limits<double>::infinity()};
    for (const std::int32_t t : candidates) {
        const Vec3& a = mesh.vertices[mesh.triangles[t][0]];
        if (std::abs((x - a).dot(w.face_normal[t])) >= r) continue;
        const TriangleClosest cp = closest(mesh, t, x);
        const double dist2 = (x - cp.q).squaredNorm();
        if (dist2 >= r2) continue;
        const std::int32_t feature = feature_of(topo, mesh, t, cp.region);
        if (dist2 < nearest.dist2) nearest = Found{feature, t, cp.q, dist2};
        if (cp.region != TriangleRegion::face) {
            // An edge or vertex counts once, from its owner, and only when every triangle
            // that shares it agrees that it holds the closest point.
            const bool is_vertex = feature >= topo.vertex_feature(0);
            const std::int32_t id =
                is_vertex ? feature - topo.vertex_feature(0) : feature - topo.edge_feature(0);
            const std::int32_t owner = is_vertex ? topo.vertex_owner(id) : topo.edge_owner(id);
            if (owner != t) continue;
            const auto& start = is_vertex ? topo.vertex_triangle_start : topo.edge_triangle_start;
            const auto& list = is_vertex ? topo.vertex_triangles : topo.edge_triangles;
            if (!all_agree(topo, mesh, list.data() + start[id], list.data() + start[id + 1],
                           feature, x))
                continue;
        }
        // The same point reached through two triangles (a tie on a shared edge) is one.
        bool duplicate = false;
        for (int k = 0; k < n_found; ++k)
            duplicate |= (found[k].q - cp.q).squaredNorm() <= sqr(same_point * r);
        if (!duplicate && n_found < max_features) found[n_found++] = Found{feature, t, cp.q, dist2};
    }
    // Round-off at a feature boundary can reject every candidate: keep the nearest then.
    if (n_found == 0 && nearest.triangle >= 0) found[n_found++] = nearest;
    return n_found;
}

std::vector<MeshContactPoint> MeshWallTerm::contact_points(std::size_t w, const Vec3& x,
                                                           double r) const {
    std::vector<std::int32_t> every(walls_[w].def.mesh.triangles.size());
    for (std::size_t t = 0; t < every.size(); ++t) every[t] = static_cast<std::int32_t>(t);
    std::array<Found, max_features> found;
    const int n = contact_points(walls_[w], x, r, every, found.data());
    return std::vector<MeshContactPoint>(found.begin(), found.begin() + n);
}

TermEnergy MeshWallTerm::compute_wall(Wall& w, std::size_t index, const Particles& p,
                                      ForceTorque& ft, const StepContext& ctx) {
    const TriangleMesh& mesh = w.def.mesh;
    if (w.reach == 0.0) {
        // The grid lists every triangle within the largest radius of a cell.
        double r_max = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) r_max = std::max(r_max, p.radius[i]);
        w.reach = r_max;
        w.grid = TriangleGrid(mesh, r_max);
    }
    const bool moving = w.def.motion.moving();
    const WallPose pose = wall_pose(w.def.motion, ctx.time);

    std::swap(w.contacts, w.previous);
    w.contacts.clear();
    std::size_t k_prev = 0;  // first old contact of the current sphere
    TermEnergy total;
    Vec3 force_on_wall = Vec3::Zero();
    std::array<Found, max_features> found;

    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.fixed[i]) continue;
        const Vec3 x = moving ? pose.to_body(p.position[i]) : p.position[i];
        const auto candidates = w.grid.candidates(x);
        if (candidates.empty()) continue;
        const double r = p.radius[i];

        // 1. The contact points: a closest point per feature touched.
        const int n_found = contact_points(w, x, r, candidates, found.data());
        if (n_found == 0) continue;

        // 2. The old contacts of this sphere, for their histories.
        while (k_prev < w.previous.size() &&
               w.previous[k_prev].sphere < static_cast<std::int32_t>(i))
            ++k_prev;
        std::size_t k_end = k_prev;
        while (k_end < w.previous.size() &&
               w.previous[k_end].sphere == static_cast<std::int32_t>(i))
            ++k_end;
        std::uint32_t old_taken = 0;  // bit k: previous[k_prev + k] is matched

        std::array<Vec3, max_features> normal;
        std::array<int, max_features> match;
        for (int f = 0; f < n_found; ++f) {
            const double dist = std::sqrt(found[f].dist2);
            const Vec3 n_body =
                dist > 0.0 ? Vec3((x - found[f].q) / dist) : w.face_normal[found[f].triangle];
            normal[f] = moving ? pose.direction_to_world(n_body) : n_body;
            match[f] = -1;
            for (std::size_t k = k_prev; k < k_end && k - k_prev < 32; ++k)
                if (w.previous[k].feature == found[f].feature) {
                    match[f] = static_cast<int>(k - k_prev);
                    old_taken |= 1u << match[f];
                }
        }
        for (int f = 0; f < n_found; ++f) {
            if (match[f] >= 0) continue;
            double best = history_transfer_cos;
            for (std::size_t k = k_prev; k < k_end && k - k_prev < 32; ++k) {
                const int bit = static_cast<int>(k - k_prev);
                if (old_taken & (1u << bit)) continue;
                const double c = w.previous[k].n.dot(normal[f]);
                if (c > best) {
                    best = c;
                    match[f] = bit;
                }
            }
            if (match[f] >= 0) old_taken |= 1u << match[f];
        }

        // 3. Forces.
        for (int f = 0; f < n_found; ++f) {
            Vec3 xi = match[f] >= 0 ? w.previous[k_prev + match[f]].xi : Vec3::Zero();
            const double delta = r - std::sqrt(found[f].dist2);
            const WallContactOutcome o =
                wall_contact(w.pairs[p.material[i]], p, i, delta, normal[f], w.def.motion, ctx.time,
                             xi, ctx.dt, ft);
            w.contacts.push_back(
                MeshContact{static_cast<std::int32_t>(i), found[f].feature, xi, normal[f]});
            force_on_wall -= o.force_on_sphere;
            total.potential += o.energy;
            total.dissipation += o.dissipation;
            total.work += o.work_power;
        }
    }
    wall_force_[index] = force_on_wall;
    return total;
}

std::vector<TimeStepLimit> MeshWallTerm::time_step_limits(const Particles& p) const {
    constexpr double inf = std::numeric_limits<double>::infinity();
    std::vector<TimeStepLimit> best;
    for (const Wall& w : walls_) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.fixed[i]) continue;
            const auto c = HertzMindlinCoefficients::from(w.pairs[p.material[i]], p.radius[i], inf,
                                                          p.mass[i], inf);
            keep_smallest(best, hertz_time_step_limits(name(), c, v_impact_));
        }
    }
    return best;
}

void MeshWallTerm::export_state(StateArchive& out, const std::string& prefix) const {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        const std::string at = prefix + std::to_string(w) + ".";
        const std::vector<MeshContact>& c = walls_[w].contacts;
        std::vector<std::int32_t> sphere(c.size()), feature(c.size());
        std::vector<Vec3> xi(c.size()), n(c.size());
        for (std::size_t k = 0; k < c.size(); ++k) {
            sphere[k] = c[k].sphere;
            feature[k] = c[k].feature;
            xi[k] = c[k].xi;
            n[k] = c[k].n;
        }
        out.put(at + "sphere", sphere);
        out.put(at + "feature", feature);
        out.put(at + "history", xi);
        out.put(at + "normal", n);
    }
}

void MeshWallTerm::import_state(const StateArchive& in, const std::string& prefix) {
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        const std::string at = prefix + std::to_string(w) + ".";
        const std::vector<std::int32_t> sphere = in.get<std::int32_t>(at + "sphere");
        const std::size_t count = sphere.size();
        const std::vector<std::int32_t> feature = in.get<std::int32_t>(at + "feature", count);
        const std::vector<Vec3> xi = in.get<Vec3>(at + "history", count);
        const std::vector<Vec3> n = in.get<Vec3>(at + "normal", count);
        std::vector<MeshContact>& c = walls_[w].contacts;
        c.resize(count);
        for (std::size_t k = 0; k < count; ++k) {
            // compute_wall matches the old contacts sphere by sphere, in ascending order.
            if (sphere[k] < 0 || (k > 0 && sphere[k] < sphere[k - 1]))
                throw StateError("state array \"" + at + "sphere\" is not ascending");
            c[k] = MeshContact{sphere[k], feature[k], xi[k], n[k]};
        }
        walls_[w].previous.clear();
    }
}

}  // namespace fiberdem
