#include "app/verify/small_systems.hpp"

#include <limits>
#include <sstream>
#include <stdexcept>

#include "lib/bond/bond_term.hpp"
#include "lib/simulation.hpp"

namespace fiberdem::app {

BondedSystem bonded_fiber(const std::vector<SphereSpec>& spheres,
                          std::vector<FiberMaterial> materials, double s_max, bool bending,
                          double s_max_factor) {
    BondedSystem s;
    s.materials = std::move(materials);
    s.bending = bending;
    for (const SphereSpec& k : spheres) {
        const std::size_t i = s.p.add(k.x, k.r, k.rho, 0, k.material);
        s.p.fixed[i] = k.fixed ? 1 : 0;
        s.p.orientation[i] = k.orientation;
    }
    const FiberBondSpec spec{0, s.p.size(), false, s_max, true, s_max_factor};
    if (auto error = create_fiber_bonds(s.p, s.materials, spec, s.bonds))
        throw std::logic_error("verification system: " + *error);
    for (const FiberMaterial& m : s.materials) s.damping = s.damping || m.D_n > 0.0 || m.D_t > 0.0;
    return s;
}

BondedSystem straight_chain(std::size_t n, double r, double rho, double s_0, const FiberMaterial& m,
                            bool bending) {
    std::vector<SphereSpec> spheres;
    for (std::size_t k = 0; k < n; ++k)
        spheres.push_back({Vec3(s_0 * static_cast<double>(k), 0.0, 0.0), r, rho, 0});
    return bonded_fiber(spheres, {m}, 1.5 * s_0, bending);
}

std::vector<std::unique_ptr<ForceTerm>> bond_terms(BondedSystem& s) {
    std::vector<std::unique_ptr<ForceTerm>> terms;
    terms.push_back(make_bond_term(s.bonds, s.bending, s.damping));
    return terms;
}

double critical_step(const Particles& p, const std::vector<std::unique_ptr<ForceTerm>>& terms) {
    std::vector<TimeStepLimit> limits;
    for (const auto& t : terms) {
        auto l = t->time_step_limits(p);
        limits.insert(limits.end(), l.begin(), l.end());
    }
    const auto gov = governing_limit(limits);
    return gov ? gov->dt : std::numeric_limits<double>::infinity();
}

double energy_floor(const BondedSystem& s, double g) {
    double scale = 0.0;
    for (std::size_t b = 0; b < s.bonds.size(); ++b)
        scale += s.bonds.stiffness(b).k_n * sqr(s.bonds.rest(b).s_0);
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    for (const Vec3& x : s.p.position) {
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
    }
    const double L = s.p.size() > 0 ? (hi - lo).norm() : 0.0;
    for (std::size_t i = 0; i < s.p.size(); ++i)
        scale += s.p.mass[i] * (g * L + s.p.velocity[i].squaredNorm());
    return 1e-10 * scale;
}

std::string PointLoadTerm::describe() const {
    std::ostringstream s;
    s << "F = [" << force_.transpose() << "] N on sphere " << sphere_;
    return s.str();
}

TermEnergy PointLoadTerm::compute(const Particles& p, ForceTorque& ft, const StepContext&) {
    ft.force[sphere_] += force_;
    TermEnergy e;
    e.external = -force_.dot(p.position[sphere_]);
    return e;
}

}  // namespace fiberdem::app
