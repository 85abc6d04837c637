#include "app/fiber_source.hpp"

#include <algorithm>
#include <sstream>

#include "geometry/curve_file.hpp"
#include "geometry/gmsh_source.hpp"
#include "geometry/mesh_file.hpp"
#include "geometry/mesh_query.hpp"

namespace fiberdem::app {

namespace {

std::string format_vec(const Vec3& x) {
    std::ostringstream s;
    s.precision(6);
    s << "[" << x.x() << ", " << x.y() << ", " << x.z() << "]";
    return s.str();
}

}  // namespace

FiberGroupSpec group_properties(const FiberSpec& spec, std::size_t g) {
    if (g < spec.groups.size()) return spec.groups[g];
    FiberGroupSpec p;
    p.key = spec.key;
    p.material = spec.material;
    p.radius = spec.radius;
    p.spacing = spec.spacing;
    p.max_distance_bond = spec.max_distance_bond;
    p.max_distance_bond_factor = spec.max_distance_bond_factor;
    p.keep_original_shape = spec.keep_original_shape;
    p.fit = spec.fit;
    return p;
}

double copy_count(const CopiesSpec& copies) {
    switch (copies.kind) {
        case CopiesSpec::Kind::lattice:
            return static_cast<double>(copies.lattice[0]) * copies.lattice[1] * copies.lattice[2];
        case CopiesSpec::Kind::random:
            return static_cast<double>(copies.count);
        case CopiesSpec::Kind::none:
            break;
    }
    return 1.0;
}

std::vector<SourceFiber> read_fiber_source(const FiberSpec& spec, double max_spheres) {
    std::vector<SourceFiber> fibers;
    if (geometry::is_gmsh_file(spec.file)) {
        std::vector<geometry::GmshGroupRequest> requests;
        for (const FiberGroupSpec& g : spec.groups)
            requests.push_back({g.name, g.spacing, g.fit, max_spheres});
        for (auto& f : geometry::read_gmsh_fibers(spec.file, requests, spec.placement.scale)) {
            fibers.push_back(SourceFiber{std::move(f.chain), f.request, std::move(f.label)});
        }
    } else {
        std::vector<geometry::Centreline> curves = geometry::read_curve_file(spec.file);
        // The count before discretising: each chord of s_0 takes at least s_0 of the polyline;
        // touching spheres are at least twice the smallest radius apart.
        double spheres = 0.0;
        for (geometry::Centreline& curve : curves) {
            for (Vec3& x : curve.points) x *= spec.placement.scale;
            double length = 0.0;
            for (std::size_t k = 1; k < curve.points.size(); ++k)
                length += (curve.points[k] - curve.points[k - 1]).norm();
            double s_0 = spec.spacing;
            if (spec.touching) {
                s_0 = 2.0 * (curve.radii.empty()
                                 ? spec.radius
                                 : *std::min_element(curve.radii.begin(), curve.radii.end()));
            }
            spheres += length / s_0 + 1.0;
        }
        if (spheres > max_spheres) {
            std::ostringstream what;
            what << spec.file.string() << " at spacing ";
            if (spec.touching)
                what << "\"touching\"";
            else
                what << spec.spacing << " m";
            throw geometry::SphereCountError(what.str(), spheres);
        }
        for (geometry::Centreline& curve : curves) {
            SourceFiber f;
            f.chain = spec.touching ? geometry::discretise_touching(curve, spec.radius)
                                    : geometry::discretise(curve, spec.spacing, spec.fit);
            f.label = curve.label;
            fibers.push_back(std::move(f));
        }
    }
    // Rotation and translation are rigid: applied to the chains, exactly as to the curves.
    const geometry::RigidTransform rigid{spec.placement.rotation, spec.placement.translation};
    if (rigid.rotation.coeffs() != Quat::Identity().coeffs() || rigid.translation != Vec3::Zero()) {
        for (SourceFiber& f : fibers) geometry::apply(rigid, f.chain);
    }
    return fibers;
}

std::vector<geometry::RigidTransform> copy_transforms(const Scene& scene, const FiberSpec& spec,
                                                      const std::vector<SourceFiber>& fibers,
                                                      const Particles& placed,
                                                      const std::vector<TriangleMesh>& mesh_walls,
                                                      std::vector<std::string>& notes) {
    // Random copies: the body is every sphere of the source.
    std::vector<Vec3> centres;
    std::vector<double> radii;
    if (spec.copies.kind == CopiesSpec::Kind::random) {
        for (const SourceFiber& f : fibers) {
            const double r = group_properties(spec, f.group).radius;
            centres.insert(centres.end(), f.chain.centres.begin(), f.chain.centres.end());
            if (f.chain.radii.empty())
                radii.insert(radii.end(), f.chain.centres.size(), r);
            else
                radii.insert(radii.end(), f.chain.radii.begin(), f.chain.radii.end());
        }
    }
    return copy_transforms(scene, spec.key, spec.copies, centres, radii, placed, mesh_walls, notes);
}

std::vector<geometry::RigidTransform> copy_transforms(
    const Scene& scene, const std::string& key, const CopiesSpec& c,
    const std::vector<Vec3>& centres, const std::vector<double>& radii, const Particles& placed,
    const std::vector<TriangleMesh>& mesh_walls, std::vector<std::string>& notes) {
    const std::string where = scene.file.string() + ": " + key + ".copies";
    if (c.kind == CopiesSpec::Kind::none) return {geometry::RigidTransform{}};
    if (c.kind == CopiesSpec::Kind::lattice) {
        return geometry::lattice_copies(
            c.lattice, {Vec3(c.step.x(), 0, 0), Vec3(0, c.step.y(), 0), Vec3(0, 0, c.step.z())});
    }

    geometry::InsertionRegion region;
    if (c.mesh.empty()) {
        region.lo = c.box_lo;
        region.hi = c.box_hi;
        region.description =
            "the box " + format_vec(c.box_lo) + " .. " + format_vec(c.box_hi) + " m";
    } else {
        geometry::OrientationReport report;
        TriangleMesh mesh;
        try {
            mesh = geometry::read_triangle_mesh(c.mesh, {}, &report);
        } catch (const geometry::GeometryError& e) {
            throw SceneError(where + ".mesh: " + e.what());
        }
        if (report.closed_components != report.components) {
            throw SceneError(where + ".mesh: " + c.mesh.string() + " is not a closed surface (" +
                             std::to_string(report.components - report.closed_components) +
                             " of its " + std::to_string(report.components) +
                             " pieces have open edges): random copies need an inside");
        }
        region.mesh = std::make_shared<geometry::MeshQuery>(std::move(mesh));
        region.description = "the closed surface " + c.mesh.string();
    }

    // Everything already in the scene is in the way.
    double r_max = *std::max_element(radii.begin(), radii.end());
    for (const double r : placed.radius) r_max = std::max(r_max, r);
    geometry::SphereGrid grid(2.0 * r_max);
    for (std::size_t i = 0; i < placed.size(); ++i)
        grid.insert(placed.position[i], placed.radius[i]);
    geometry::Obstacles obstacles;
    obstacles.spheres = &grid;
    for (const WallSpec& w : scene.walls) {
        if (w.type == WallSpec::Type::plane) obstacles.planes.push_back({w.point, w.normal});
        if (w.type == WallSpec::Type::rectangle) {
            // A two-sided plate: keep r away from its two triangles.
            const Vec3 u = w.half_u * w.axis, v = w.half_v * w.normal.cross(w.axis);
            TriangleMesh plate;
            plate.vertices = {w.point - u - v, w.point + u - v, w.point + u + v, w.point - u + v};
            plate.triangles = {{0, 1, 2}, {0, 2, 3}};
            obstacles.meshes.push_back(std::make_shared<geometry::MeshQuery>(std::move(plate)));
        }
    }
    for (const TriangleMesh& m : mesh_walls)
        obstacles.meshes.push_back(std::make_shared<geometry::MeshQuery>(m));

    const geometry::RandomInsertion result = geometry::insert_random(
        centres, radii, region, {c.count, c.seed, c.max_attempts}, obstacles);
    if (!result.stopped.empty()) {
        if (!c.allow_fewer) {
            throw SceneError(where + ": " + result.stopped +
                             " (or set allow_fewer = true to keep the copies placed)");
        }
        notes.push_back(key + ".copies: " + result.stopped);
    } else {
        notes.push_back(key + ".copies: " + std::to_string(c.count) + " random copies in " +
                        region.description + ", " + std::to_string(result.attempts) +
                        " tries (seed " + std::to_string(c.seed) + ")");
    }
    return result.transforms;
}

}  // namespace fiberdem::app
