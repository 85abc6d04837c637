#include "app/build_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "app/fiber_source.hpp"
#include "app/run_limits.hpp"
#include "geometry/curve_file.hpp"
#include "geometry/mesh_file.hpp"
#include "geometry/mesh_query.hpp"
#include "geometry/overlap.hpp"
#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/contact/sphere_contact_term.hpp"
#include "lib/force/gravity.hpp"
#include "lib/force/viscous_damping.hpp"

namespace fiberdem::app {

namespace {

constexpr double inf_count = std::numeric_limits<double>::infinity();

std::string where(const Scene& scene, const FiberSpec& f) {
    return scene.file.string() + ": " + f.key;
}

std::string count_text(double n) {
    std::ostringstream s;
    s.precision(6);
    s << n;
    return s.str();
}

/// The material index of each name a curve or sphere file gives, or a SceneError naming the
/// line, the name and the scene's materials.
int material_of(const Scene& scene, const std::string& where, const std::string& name) {
    for (std::size_t k = 0; k < scene.materials.size(); ++k)
        if (scene.materials[k].name == name) return static_cast<int>(k);
    std::string defined;
    for (const MaterialSpec& m : scene.materials) defined += (defined.empty() ? "" : ", ") + m.name;
    throw SceneError(where + ": material '" + name +
                     "' is not a material of the scene; defined materials: " + defined);
}

// Adds one discretised chain as spheres of the group's radius and material (or the chain's own,
// per sphere); returns its record.
FiberRecord add_chain(Model& m, const geometry::SphereChain& chain, const FiberSpec& spec,
                      const FiberGroupSpec& group, const std::vector<int>& materials,
                      const Scene& scene, int fiber_id) {
    FiberRecord rec;
    rec.first = m.particles.size();
    rec.count = chain.centres.size();
    rec.closed = chain.closed;
    rec.spacing = chain.spacing;
    for (std::size_t k = 0; k < chain.centres.size(); ++k) {
        const int material = materials.empty() ? group.material : materials[k];
        const double r = chain.radii.empty() ? group.radius : chain.radii[k];
        const std::size_t i =
            m.particles.add(chain.centres[k], r, scene.materials[std::size_t(material)].density,
                            fiber_id, material);
        m.particles.orientation[i] = chain.frames[k];
        m.particles.velocity[i] =
            spec.velocity + (chain.velocities.empty() ? Vec3::Zero() : chain.velocities[k]);
        if (!chain.angular_velocities.empty())
            m.particles.angular_velocity[i] = chain.angular_velocities[k];
        const bool clamp = static_cast<int>(k) < spec.fixed_first ||
                           static_cast<int>(chain.centres.size() - k) <= spec.fixed_last;
        if (clamp) {
            m.particles.fixed[i] = 1;
            m.particles.velocity[i] = Vec3::Zero();
            m.particles.angular_velocity[i] = Vec3::Zero();
        }
    }
    return rec;
}

/// The loose spheres of one [[spheres]] source with their copies (random copies keep off
/// everything placed before them).
void add_loose_spheres(const Scene& scene, std::size_t source, double max_spheres,
                       const std::optional<double>& available, Model& m) {
    const SphereSpec& spec = scene.spheres[source];
    const std::string where = scene.file.string() + ": " + spec.key;
    std::vector<geometry::LooseSphere> rows;
    try {
        rows = geometry::read_sphere_file(spec.file);
    } catch (const geometry::GeometryError& e) {
        throw SceneError(where + ": " + e.what());
    }
    std::vector<Vec3> centres;
    std::vector<double> radii;
    std::vector<int> materials;
    for (const geometry::LooseSphere& row : rows) {
        const std::string at = spec.file.string() + ":" + std::to_string(row.line);
        if (!row.radius && !spec.radius) {
            throw SceneError(where + ": " + at + ": no radius: give radius [m] in the " + spec.key +
                             " table or a radius column in the file");
        }
        centres.push_back(row.x);
        radii.push_back(row.radius.value_or(spec.radius.value_or(0.0)));
        materials.push_back(row.material ? material_of(scene, where + ": " + at, *row.material)
                                         : spec.material);
    }
    const double n = static_cast<double>(m.particles.size()) +
                     static_cast<double>(rows.size()) * copy_count(spec.copies);
    if (n > max_spheres) {
        throw SceneError(check_memory(where + ": " + count_text(double(rows.size())) +
                                          " spheres x " + count_text(copy_count(spec.copies)) +
                                          " copies",
                                      estimate_memory(n, 0.0), available)
                             .value_or(where + ": too many spheres"));
    }
    const std::vector<geometry::RigidTransform> copies = copy_transforms(
        scene, spec.key, spec.copies, centres, radii, m.particles, m.mesh_walls, m.notes);
    LooseRecord rec;
    rec.first = m.particles.size();
    rec.source = static_cast<int>(source);
    for (const geometry::LooseSphere& row : rows) rec.lines.push_back(row.line);
    for (const geometry::RigidTransform& t : copies) {
        for (std::size_t k = 0; k < rows.size(); ++k) {
            const MaterialSpec& mat = scene.materials[std::size_t(materials[k])];
            const std::size_t i =
                m.particles.add(t.apply(rows[k].x), radii[k], mat.density, -1, materials[k]);
            m.particles.orientation[i] = t.rotation;
            m.particles.velocity[i] = t.rotation * rows[k].v;
            m.particles.angular_velocity[i] = t.rotation * rows[k].omega;
        }
    }
    rec.count = m.particles.size() - rec.first;
    m.loose.push_back(std::move(rec));
}

}  // namespace

Model build_model(const Scene& scene) {
    Model m;
    m.bending = scene.simulation.bending;
    m.damping = false;
    for (const MaterialSpec& mat : scene.materials) {
        m.fiber_materials.push_back(mat.fiber);
        m.contact_materials.push_back(mat.contact);
    }

    // Mesh walls first: random copies keep off them.
    for (const WallSpec& w : scene.walls) {
        if (w.type != WallSpec::Type::mesh) continue;
        TriangleMesh mesh;
        try {
            mesh = geometry::read_triangle_mesh(w.file, w.groups);
        } catch (const geometry::GeometryError& e) {
            throw SceneError(scene.file.string() + ": " + w.key + ": " + e.what());
        }
        geometry::apply(w.placement, mesh);
        if (w.flip_normals) geometry::flip_normals(mesh);
        m.mesh_walls.push_back(std::move(mesh));
        m.mesh_wall_material.push_back(w.material);
    }

    // What the machine can hold, as spheres (with their bonds): a source is refused from its
    // counts before its spheres or copies are allocated (app/run_limits.hpp).
    const std::optional<double> available = available_memory();
    const double max_spheres =
        available ? *available / (bytes_per_sphere + bytes_per_bond) : inf_count;
    for (std::size_t s = 0; s < scene.fibers.size(); ++s) {
        const FiberSpec& spec = scene.fibers[s];
        const double copies_n = copy_count(spec.copies);
        const double placed = static_cast<double>(m.particles.size());
        const auto refuse = [&](const std::string& what, double per_copy) {
            const double n = placed + per_copy * copies_n;
            const std::string message =
                check_memory(where(scene, spec) + ": " + what +
                                 (copies_n > 1 ? " x " + count_text(copies_n) + " copies" : ""),
                             estimate_memory(n, n), available)
                    .value_or(where(scene, spec) + ": too many spheres");
            throw SceneError(message);
        };
        // Curve file or gmsh file, by extension (app/fiber_source.hpp).
        std::vector<SourceFiber> fibers;
        try {
            fibers = read_fiber_source(spec, (max_spheres - placed) / copies_n);
        } catch (const geometry::SphereCountError& e) {
            refuse(e.what(), e.spheres);
        } catch (const geometry::GeometryError& e) {
            throw SceneError(where(scene, spec) + ": " + e.what());
        }
        double per_copy = 0.0;
        for (const SourceFiber& f : fibers) per_copy += static_cast<double>(f.chain.centres.size());
        if (placed + per_copy * copies_n > max_spheres)
            refuse(count_text(per_copy) + " spheres per copy", per_copy);
        m.memory = estimate_memory(placed + per_copy * copies_n, placed + per_copy * copies_n);
        // Per-sphere materials of curve files: names to indices, each checked.
        std::vector<std::vector<int>> materials(fibers.size());
        for (std::size_t k = 0; k < fibers.size(); ++k) {
            const geometry::SphereChain& chain = fibers[k].chain;
            for (std::size_t c = 0; c < chain.materials.size(); ++c) {
                std::ostringstream at;
                at << where(scene, spec) << ": " << spec.file.string();
                if (!chain.lines.empty()) at << ":" << chain.lines[c];
                materials[k].push_back(material_of(scene, at.str(), chain.materials[c]));
            }
        }
        for (std::size_t k = 0; k < fibers.size(); ++k) {
            const SourceFiber& f = fibers[k];
            const FiberGroupSpec group = group_properties(spec, f.group);
            std::vector<int> used = materials[k];
            if (used.empty()) used.push_back(group.material);
            for (const int material : used) {
                const FiberMaterial& fm = scene.materials[std::size_t(material)].fiber;
                if (fm.D_n > 0.0 || fm.D_t > 0.0) m.damping = true;
            }
            const geometry::SphereChain& chain = f.chain;
            std::ostringstream note;
            note.precision(6);
            if (chain.dropped_length > 0.0 && group.fit == geometry::Fit::spacing)
                note << f.label << ": " << chain.centres.size() << " spheres; the last "
                     << chain.dropped_length << " m of the curve (shorter than one spacing) "
                     << "is not covered";
            if (group.fit == geometry::Fit::length)
                note << f.label << ": " << chain.centres.size() << " spheres; spacing adjusted to "
                     << chain.spacing << " m to span the curve";
            if (!note.str().empty()) m.notes.push_back(note.str());
        }
        const std::vector<geometry::RigidTransform> copies =
            copy_transforms(scene, spec, fibers, m.particles, m.mesh_walls, m.notes);

        for (std::size_t c = 0; c < copies.size(); ++c) {
            for (std::size_t k = 0; k < fibers.size(); ++k) {
                const SourceFiber& f = fibers[k];
                const FiberGroupSpec group = group_properties(spec, f.group);
                geometry::SphereChain chain = f.chain;
                if (spec.copies.kind != CopiesSpec::Kind::none) geometry::apply(copies[c], chain);
                const int fiber_id = static_cast<int>(m.fibers.size());
                FiberRecord rec = add_chain(m, chain, spec, group, materials[k], scene, fiber_id);
                rec.source = static_cast<int>(s);
                rec.label = f.label;
                if (copies.size() > 1) rec.label += " (copy " + std::to_string(c + 1) + ")";
                FiberBondSpec bond_spec{rec.first, rec.count, rec.closed, group.max_distance_bond,
                                        group.keep_original_shape};
                bond_spec.s_max_factor = group.max_distance_bond_factor;
                if (auto err =
                        create_fiber_bonds(m.particles, m.fiber_materials, bond_spec, m.bonds))
                    throw SceneError(where(scene, spec) + ": " + rec.label + ": " + *err);
                m.fibers.push_back(rec);
            }
        }
    }
    // Loose spheres after the fibers: their random copies keep off the fibers.
    for (std::size_t s = 0; s < scene.spheres.size(); ++s)
        add_loose_spheres(scene, s, max_spheres, available, m);
    if (m.particles.size() == 0)
        throw SceneError(scene.file.string() + ": the scene has no spheres");

    // Inserted spheres must not overlap (bonded neighbours touch by design). For the check each
    // loose sphere is a fiber of its own.
    std::vector<std::int32_t> index_in_fiber(m.particles.size(), 0);
    std::vector<std::int32_t> body = m.particles.fiber_id;
    std::vector<std::pair<std::size_t, std::size_t>> ring_ends;
    for (const FiberRecord& f : m.fibers) {
        for (std::size_t k = 0; k < f.count; ++k)
            index_in_fiber[f.first + k] = static_cast<std::int32_t>(k);
        if (f.closed) ring_ends.emplace_back(f.first, f.first + f.count - 1);
    }
    for (std::size_t i = 0; i < body.size(); ++i)
        if (body[i] < 0) body[i] = static_cast<std::int32_t>(m.fibers.size() + i);
    if (auto o = geometry::find_first_overlap(m.particles.position, m.particles.radius, body,
                                              index_in_fiber, 1e-9, ring_ends)) {
        std::ostringstream msg;
        msg.precision(6);
        if (m.particles.fiber_id[o->a] < 0 || m.particles.fiber_id[o->b] < 0) {
            msg << scene.file.string()
                << ": inserted spheres overlap: " << sphere_name(scene, m, o->a) << " and "
                << sphere_name(scene, m, o->b) << " are " << o->distance
                << " m apart, less than the sum of their radii " << o->contact_distance
                << " m (move them apart or reduce the radius)";
            throw SceneError(msg.str());
        }
        if (m.particles.fiber_id[o->a] == m.particles.fiber_id[o->b]) {
            msg << scene.file.string() << ": fiber '" << m.fibers[m.particles.fiber_id[o->a]].label
                << "' touches itself: its spheres " << index_in_fiber[o->a] << " and "
                << index_in_fiber[o->b] << " (not neighbours) are " << o->distance
                << " m apart, less than the sum of their radii " << o->contact_distance
                << " m (the curve comes back within one sphere diameter of itself: reduce the "
                   "radius or change the curve)";
            throw SceneError(msg.str());
        }
        msg << scene.file.string() << ": inserted spheres overlap: sphere " << index_in_fiber[o->a]
            << " of fiber '" << m.fibers[m.particles.fiber_id[o->a]].label << "' and sphere "
            << index_in_fiber[o->b] << " of fiber '" << m.fibers[m.particles.fiber_id[o->b]].label
            << "' are " << o->distance << " m apart, less than the sum of their radii "
            << o->contact_distance << " m (move the fibers apart or reduce the radius)";
        throw SceneError(msg.str());
    }

    for (const WallSpec& w : scene.walls) {
        const WallMotion motion{w.velocity, w.angular_velocity,
                                w.rotation_centre.value_or(w.point)};
        if (w.type == WallSpec::Type::plane)
            m.walls.push_back(
                PlaneWall{w.point, w.normal, m.contact_materials[w.material], motion});
        if (w.type == WallSpec::Type::rectangle)
            m.walls.push_back(rectangle_wall(w.point, w.normal, w.axis, w.half_u, w.half_v,
                                             m.contact_materials[w.material], motion));
    }
    check_wall_overlaps(scene, m);
    m.memory = estimate_memory(static_cast<double>(m.particles.size()),
                               static_cast<double>(m.bonds.size()));
    m.particles.shrink_to_fit();
    m.bonds.shrink_to_fit();
    return m;
}

void check_wall_overlaps(const Scene& scene, Model& model) {
    const Particles& p = model.particles;
    std::size_t plane = 0, mesh = 0, touching = 0;
    double worst = 0.0;  // the largest overlap below the limit, / radius
    const auto fail = [&](std::size_t i, const WallSpec& w, const std::string& what) {
        std::ostringstream msg;
        msg.precision(6);
        msg << scene.file.string() << ": " << sphere_name(scene, model, i) << " (centre ["
            << p.position[i].x() << ", " << p.position[i].y() << ", " << p.position[i].z()
            << "] m, radius " << p.radius[i] << " m) " << what << " " << w.key
            << " at the start: move the sphere or the wall (a start overlap of at most "
            << 100.0 * wall_overlap_limit << " % of the radius is allowed)";
        throw SceneError(msg.str());
    };
    for (const WallSpec& w : scene.walls) {
        if (w.type == WallSpec::Type::mesh) {
            const geometry::MeshQuery query(model.mesh_walls[mesh++]);
            for (std::size_t i = 0; i < p.size(); ++i) {
                const double r = p.radius[i];
                if (query.closer_than(p.position[i], (1.0 - wall_overlap_limit) * r))
                    fail(i, w, "overlaps the mesh wall by more than 1 % of its radius:");
                if (query.closer_than(p.position[i], r)) {
                    ++touching;
                    worst = std::max(worst, wall_overlap_limit);
                }
            }
            continue;
        }
        const PlaneWall& wall = model.walls[plane++];
        for (std::size_t i = 0; i < p.size(); ++i) {
            const Vec3 d = p.position[i] - wall.point;
            const double h = d.dot(wall.normal);  // height above the plane [m]
            double distance = h;
            if (wall.bounded()) {
                const Vec3 v_axis = wall.normal.cross(wall.axis);
                const double u = std::clamp(d.dot(wall.axis), -wall.half_u, wall.half_u);
                const double v = std::clamp(d.dot(v_axis), -wall.half_v, wall.half_v);
                distance = (d - u * wall.axis - v * v_axis).norm();
            } else if (h < 0.0) {
                std::ostringstream what;
                what.precision(6);
                what << "has its centre " << -h << " m behind the plane of";
                fail(i, w, what.str());
            }
            const double overlap = (p.radius[i] - distance) / p.radius[i];
            if (overlap > wall_overlap_limit) {
                std::ostringstream what;
                what.precision(3);
                what << "overlaps by " << 100.0 * overlap << " % of its radius";
                fail(i, w, what.str());
            }
            if (overlap > 1e-6) {  // not the round-off of a placement
                ++touching;
                worst = std::max(worst, overlap);
            }
        }
    }
    if (touching > 0) {
        std::ostringstream note;
        note.precision(3);
        note << touching << " sphere(s) start overlapping a wall, by up to " << 100.0 * worst
             << " % of the radius (at most " << 100.0 * wall_overlap_limit
             << " % is allowed: a settled state)";
        model.notes.push_back(note.str());
    }
}

namespace {

// Centre of the bounding box of a mesh [m].
Vec3 mesh_centre(const TriangleMesh& mesh) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Vec3& v : mesh.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
    }
    return 0.5 * (lo + hi);
}

}  // namespace

std::vector<WallMotion> mesh_wall_motions(const Scene& scene, const Model& model) {
    std::vector<WallMotion> motions;
    for (const WallSpec& w : scene.walls) {
        if (w.type != WallSpec::Type::mesh) continue;
        const TriangleMesh& mesh = model.mesh_walls[motions.size()];
        motions.push_back(WallMotion{w.velocity, w.angular_velocity,
                                     w.rotation_centre.value_or(mesh_centre(mesh))});
    }
    return motions;
}

std::vector<MeshWall> mesh_walls(const Scene& scene, const Model& model) {
    const std::vector<WallMotion> motions = mesh_wall_motions(scene, model);
    std::vector<MeshWall> walls;
    for (std::size_t k = 0; k < motions.size(); ++k)
        walls.push_back(MeshWall{model.mesh_walls[k],
                                 model.contact_materials[model.mesh_wall_material[k]], motions[k]});
    return walls;
}

std::string sphere_name(const Scene& scene, const Model& model, std::size_t i) {
    const std::int32_t fiber = model.particles.fiber_id[i];
    if (fiber >= 0) {
        const FiberRecord& f = model.fibers[static_cast<std::size_t>(fiber)];
        return "sphere " + std::to_string(i - f.first) + " of fiber '" + f.label + "'";
    }
    for (const LooseRecord& r : model.loose) {
        if (i < r.first || i >= r.first + r.count) continue;
        const SphereSpec& spec = scene.spheres[std::size_t(r.source)];
        const std::size_t row = (i - r.first) % r.lines.size();
        const std::size_t copy = (i - r.first) / r.lines.size();
        std::string name = "sphere " + std::to_string(i - r.first) + " of " + spec.key + " (" +
                           spec.file.string() + ":" + std::to_string(r.lines[row]);
        if (spec.copies.kind != CopiesSpec::Kind::none)
            name += ", copy " + std::to_string(copy + 1);
        return name + ")";
    }
    return "sphere " + std::to_string(i);
}

std::optional<std::string> sphere_contacts_needed(const Scene& scene, const Model& model) {
    switch (scene.contacts.sphere_sphere) {
        case ContactsSpec::Mode::on:
            return "contacts.sphere_sphere = on";
        case ContactsSpec::Mode::off:
            return std::nullopt;
        case ContactsSpec::Mode::automatic:
            break;
    }
    std::size_t loose = 0;
    for (const LooseRecord& r : model.loose) loose += r.count;
    if (loose > 0 && (model.particles.size() >= 2 || !scene.walls.empty()))
        return std::to_string(loose) + " loose spheres";
    if (model.fibers.size() >= 2) return std::to_string(model.fibers.size()) + " fibers";
    if (model.fibers.empty()) return std::nullopt;
    const FiberRecord& f = model.fibers.front();
    const bool walls = !scene.walls.empty();
    // Two spheres are bonded neighbours; they meet as a contact pair only once the bond broke,
    // and only a wall can bring them back together.
    if (f.count <= 2)
        return walls ? std::optional<std::string>("a 2-sphere fiber with walls") : std::nullopt;
    if (walls) return "one fiber and walls (a wall can fold a fiber onto itself)";
    if (f.closed) return "one fiber, a ring";
    // Straight: every centre on the line through the first and last within 1e-9 of its length.
    const Particles& p = model.particles;
    const Vec3 a = p.position[f.first], b = p.position[f.first + f.count - 1];
    const double L = (b - a).norm();
    const Vec3 t = (b - a) / L;
    for (std::size_t k = f.first; k < f.first + f.count; ++k) {
        const Vec3 d = p.position[k] - a;
        if ((d - d.dot(t) * t).norm() > 1e-9 * L) return "one curved fiber (it can touch itself)";
    }
    // Moving rigidly: every free sphere with the same initial velocity (a clamped sphere is at
    // rest; a clamped straight fiber under uniform gravity bends in one plane, without folding).
    std::optional<Vec3> v;
    for (std::size_t k = f.first; k < f.first + f.count; ++k) {
        if (p.fixed[k]) continue;
        if (!v) v = p.velocity[k];
        if ((p.velocity[k] - *v).norm() > 1e-12 * std::max(v->norm(), 1e-300))
            return "one fiber with non-uniform initial velocities (it can fold)";
    }
    return std::nullopt;
}

bool bond_strengths(const Model& model) {
    return std::any_of(model.bonds.kinds.begin(), model.bonds.kinds.end(),
                       [](const BondCoefficients& c) { return c.has_strength(); });
}

bool plastic_bonds(const Model& model) {
    return std::any_of(model.bonds.kinds.begin(), model.bonds.kinds.end(),
                       [](const BondCoefficients& c) { return c.is_plastic(); });
}

std::vector<std::unique_ptr<ForceTerm>> assemble_terms(const Scene& scene, Model& model) {
    std::vector<std::unique_ptr<ForceTerm>> terms;
    if (model.bonds.size() > 0)
        terms.push_back(make_bond_term(model.bonds, model.bending, model.damping,
                                       bond_strengths(model), plastic_bonds(model)));
    if (scene.simulation.gravity.squaredNorm() > 0.0)
        terms.push_back(std::make_unique<GravityTerm>(scene.simulation.gravity));
    if (scene.simulation.viscous_damping > 0.0)
        terms.push_back(std::make_unique<ViscousDampingTerm>(scene.simulation.viscous_damping));
    // Expected impact speed: the fastest initial speed plus a free fall across the scene (the
    // spheres and the mesh walls) plus the fastest wall.
    Box box = bounding_box(model.particles);
    for (const TriangleMesh& mesh : model.mesh_walls)
        for (const Vec3& x : mesh.vertices) {
            box.lo = box.lo.cwiseMin(x);
            box.hi = box.hi.cwiseMax(x);
        }
    double v0 = 0.0;
    for (const Vec3& v : model.particles.velocity) v0 = std::max(v0, v.norm());
    const double extent = (box.hi - box.lo).norm();
    double v_wall = 0.0;
    for (const WallSpec& w : scene.walls)
        v_wall = std::max(v_wall, w.velocity.norm() + w.angular_velocity.norm() * extent);
    const double v_impact =
        std::max(v0 + std::sqrt(2.0 * scene.simulation.gravity.norm() * extent) + v_wall, 1e-3);

    if (!model.walls.empty())
        terms.push_back(
            std::make_unique<PlaneWallTerm>(model.walls, model.contact_materials, v_impact));
    if (!model.mesh_walls.empty())
        terms.push_back(std::make_unique<MeshWallTerm>(mesh_walls(scene, model),
                                                       model.contact_materials, v_impact));
    // The order of the terms is the order of every sphere's sum: the regression files and
    // earlier runs' checkpoints hold the bits of this one.
    if (const auto why = sphere_contacts_needed(scene, model)) {
        double r_max = 0.0;
        for (const double r : model.particles.radius) r_max = std::max(r_max, r);
        const double skin = scene.contacts.skin.value_or(0.5 * r_max);
        // Two spheres can meet at twice the fastest speed.
        terms.push_back(std::make_unique<SphereContactTerm>(model.contact_materials, &model.bonds,
                                                            skin, v_impact + v0));
        model.notes.push_back("sphere-sphere contacts built: " + *why);
    } else {
        model.notes.push_back(
            "sphere-sphere contacts not built: no two unbonded spheres can meet (one straight "
            "fiber moving rigidly, no walls; or [contacts] sphere_sphere = off)");
    }
    return terms;
}

Box bounding_box(const Particles& p) {
    Box b{Vec3::Constant(std::numeric_limits<double>::infinity()),
          Vec3::Constant(-std::numeric_limits<double>::infinity())};
    for (std::size_t i = 0; i < p.size(); ++i) {
        b.lo = b.lo.cwiseMin(p.position[i] - Vec3::Constant(p.radius[i]));
        b.hi = b.hi.cwiseMax(p.position[i] + Vec3::Constant(p.radius[i]));
    }
    return b;
}

double energy_floor(const Scene& scene, const Model& model) {
    double scale = 0.0;
    for (std::size_t b = 0; b < model.bonds.size(); ++b)
        scale += model.bonds.stiffness(b).k_n * sqr(model.bonds.s_0[b]);
    const Box box = bounding_box(model.particles);
    const double L = (box.hi - box.lo).norm();
    for (std::size_t i = 0; i < model.particles.size(); ++i)
        scale += model.particles.mass[i] *
                 (scene.simulation.gravity.norm() * L + model.particles.velocity[i].squaredNorm());
    return 1e-10 * scale;
}

}  // namespace fiberdem::app
