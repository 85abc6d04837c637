#include "app/build_model.hpp"

#include <cmath>
#include <sstream>

#include "geometry/curve_file.hpp"
#include "geometry/overlap.hpp"
#include "lib/bond/bond_creation.hpp"
#include "lib/bond/bond_term.hpp"
#include "lib/force/gravity.hpp"
#include "lib/force/viscous_damping.hpp"

namespace fiberdem::app {

namespace {

std::string where(const Scene& scene, const FiberSpec& f) {
    return scene.file.string() + ": " + f.key;
}

// Adds one discretised chain as spheres; returns its record.
FiberRecord add_chain(Model& m, const geometry::SphereChain& chain, const FiberSpec& spec,
                      const MaterialSpec& mat, int fiber_id) {
    FiberRecord rec;
    rec.first = m.particles.size();
    rec.count = chain.centres.size();
    rec.closed = chain.closed;
    rec.spacing = chain.spacing;
    for (std::size_t k = 0; k < chain.centres.size(); ++k) {
        const std::size_t i =
            m.particles.add(chain.centres[k], spec.radius, mat.density, fiber_id, spec.material);
        m.particles.orientation[i] = chain.frames[k];
        m.particles.velocity[i] =
            spec.velocity + (chain.velocities.empty() ? Vec3::Zero() : chain.velocities[k]);
        const bool clamp = static_cast<int>(k) < spec.fixed_first ||
                           static_cast<int>(chain.centres.size() - k) <= spec.fixed_last;
        if (clamp) {
            m.particles.fixed[i] = 1;
            m.particles.velocity[i] = Vec3::Zero();
        }
    }
    return rec;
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

    for (std::size_t s = 0; s < scene.fibers.size(); ++s) {
        const FiberSpec& spec = scene.fibers[s];
        const MaterialSpec& mat = scene.materials[spec.material];
        if (mat.fiber.D_n > 0.0 || mat.fiber.D_t > 0.0) m.damping = true;
        std::vector<geometry::Centreline> curves;
        try {
            curves = geometry::read_curve_file(spec.file);
        } catch (const geometry::GeometryError& e) {
            throw SceneError(where(scene, spec) + ": " + e.what());
        }
        for (const geometry::Centreline& curve : curves) {
            geometry::SphereChain chain;
            try {
                chain = geometry::discretise(curve, spec.spacing, spec.fit);
            } catch (const geometry::GeometryError& e) {
                throw SceneError(where(scene, spec) + ": " + e.what());
            }
            const int fiber_id = static_cast<int>(m.fibers.size());
            FiberRecord rec = add_chain(m, chain, spec, mat, fiber_id);
            rec.source = static_cast<int>(s);
            rec.label = curve.label;
            std::ostringstream note;
            note.precision(6);
            if (chain.dropped_length > 0.0 && spec.fit == geometry::Fit::spacing)
                note << curve.label << ": " << rec.count << " spheres; the last "
                     << chain.dropped_length << " m of the curve (shorter than one spacing) "
                     << "is not covered";
            if (spec.fit == geometry::Fit::length)
                note << curve.label << ": " << rec.count << " spheres; spacing adjusted to "
                     << chain.spacing << " m to span the curve";
            if (!note.str().empty()) m.notes.push_back(note.str());

            const FiberBondSpec bond_spec{rec.first, rec.count, rec.closed, spec.max_distance_bond,
                                          spec.keep_original_shape};
            if (auto err = create_fiber_bonds(m.particles, m.fiber_materials, bond_spec, m.bonds))
                throw SceneError(where(scene, spec) + ": " + curve.label + ": " + *err);
            m.fibers.push_back(rec);
        }
    }
    if (m.particles.size() == 0)
        throw SceneError(scene.file.string() + ": the scene has no spheres");

    // Inserted spheres must not overlap (bonded neighbours touch by design).
    std::vector<std::int32_t> index_in_fiber(m.particles.size());
    std::vector<std::pair<std::size_t, std::size_t>> ring_ends;
    for (const FiberRecord& f : m.fibers) {
        for (std::size_t k = 0; k < f.count; ++k)
            index_in_fiber[f.first + k] = static_cast<std::int32_t>(k);
        if (f.closed) ring_ends.emplace_back(f.first, f.first + f.count - 1);
    }
    if (auto o =
            geometry::find_first_overlap(m.particles.position, m.particles.radius,
                                         m.particles.fiber_id, index_in_fiber, 1e-9, ring_ends)) {
        std::ostringstream msg;
        msg.precision(6);
        msg << scene.file.string() << ": inserted spheres overlap: sphere " << index_in_fiber[o->a]
            << " of fiber '" << m.fibers[m.particles.fiber_id[o->a]].label << "' and sphere "
            << index_in_fiber[o->b] << " of fiber '" << m.fibers[m.particles.fiber_id[o->b]].label
            << "' are " << o->distance << " m apart, less than the sum of their radii "
            << o->contact_distance << " m (move the fibers apart or reduce the radius)";
        throw SceneError(msg.str());
    }

    for (const WallSpec& w : scene.walls)
        m.walls.push_back(PlaneWall{w.point, w.normal, m.contact_materials[w.material]});
    return m;
}

std::vector<std::unique_ptr<ForceTerm>> assemble_terms(const Scene& scene, Model& model) {
    std::vector<std::unique_ptr<ForceTerm>> terms;
    if (model.bonds.size() > 0)
        terms.push_back(make_bond_term(model.bonds, model.bending, model.damping));
    if (scene.simulation.gravity.squaredNorm() > 0.0)
        terms.push_back(std::make_unique<GravityTerm>(scene.simulation.gravity));
    if (scene.simulation.viscous_damping > 0.0)
        terms.push_back(std::make_unique<ViscousDampingTerm>(scene.simulation.viscous_damping));
    if (!model.walls.empty()) {
        // Expected impact speed: the fastest initial speed plus a free fall across the scene.
        const Box box = bounding_box(model.particles);
        double v0 = 0.0;
        for (const Vec3& v : model.particles.velocity) v0 = std::max(v0, v.norm());
        const double fall = (box.hi - box.lo).norm();
        const double v_impact =
            std::max(v0 + std::sqrt(2.0 * scene.simulation.gravity.norm() * fall), 1e-3);
        terms.push_back(
            std::make_unique<PlaneWallTerm>(model.walls, model.contact_materials, v_impact));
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
        scale += model.bonds.coeff[b].k_n * sqr(model.bonds.coeff[b].s_0);
    const Box box = bounding_box(model.particles);
    const double L = (box.hi - box.lo).norm();
    for (std::size_t i = 0; i < model.particles.size(); ++i)
        scale += model.particles.mass[i] *
                 (scene.simulation.gravity.norm() * L + model.particles.velocity[i].squaredNorm());
    return 1e-10 * scale;
}

}  // namespace fiberdem::app
