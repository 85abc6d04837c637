#include "lib/bond/bond_creation.hpp"

#include <sstream>

namespace fiberdem {

namespace {

BondSphere bond_sphere(const Particles& p, const std::vector<FiberMaterial>& materials,
                       std::size_t i) {
    return BondSphere{p.radius[i], p.mass[i], p.inertia[i], materials[p.material[i]]};
}

}  // namespace

std::optional<std::string> create_fiber_bonds(const Particles& p,
                                              const std::vector<FiberMaterial>& materials,
                                              const FiberBondSpec& spec, Bonds& bonds) {
    const std::size_t n = spec.count;
    if (n < 2 || (spec.closed && n < 3)) {
        std::ostringstream m;
        m << (spec.closed ? "a ring needs at least 3 spheres" : "a fiber needs at least 2 spheres")
          << ", this one has " << n;
        return m.str();
    }
    const std::size_t pairs = spec.closed ? n : n - 1;
    auto at = [&](std::size_t k) { return spec.first + (k % n); };

    // Each bond's maxDistanceBond: the spec's, or the factor times its rest length.
    const auto distance = [&](std::size_t a, std::size_t b) {
        return (p.position[at(b)] - p.position[at(a)]).norm();
    };
    const auto s_max_of = [&](std::size_t k) {
        return spec.s_max_factor > 0.0 ? spec.s_max_factor * distance(k, k + 1) : spec.s_max;
    };
    const auto stated = [&](std::ostringstream& m, std::size_t k) {
        m << "maxDistanceBond = " << s_max_of(k) << " m";
        if (spec.s_max_factor > 0.0)
            m << " (maxDistanceBondFactor " << spec.s_max_factor << " x the rest length of spheres "
              << k % n << " and " << (k + 1) % n << ")";
    };

    // Validate first, so that a bad fiber creates nothing.
    for (std::size_t k = 0; k < pairs; ++k) {
        const double s = distance(k, k + 1);
        if (s_max_of(k) <= s) {
            std::ostringstream m;
            m.precision(6);
            stated(m, k);
            m << " <= the distance " << s << " m of spheres " << k << " and " << (k + 1) % n
              << ": no bond would form (maxDistanceBond must exceed the spacing)";
            return m.str();
        }
    }
    const std::size_t skips = spec.closed ? (n > 2 ? n : 0) : (n >= 2 ? n - 2 : 0);
    for (std::size_t k = 0; k < skips; ++k) {
        const double s2 = distance(k, k + 2);
        // Both bonds that span spheres k .. k + 2 must stay below their distance.
        for (const std::size_t b : {k, k + 1}) {
            if (s_max_of(b) < s2) continue;
            std::ostringstream m;
            m.precision(6);
            stated(m, b);
            m << " >= the distance " << s2 << " m of spheres " << k << " and " << (k + 2) % n
              << " (next-but-one): bonds would skip a sphere";
            return m.str();
        }
    }

    for (std::size_t k = 0; k < pairs; ++k) {
        const std::size_t i = at(k);
        const std::size_t j = at(k + 1);
        const BondEnds ends{p.position[i],    p.position[j],         p.velocity[i],
                            p.velocity[j],    p.angular_velocity[i], p.angular_velocity[j],
                            p.orientation[i], p.orientation[j]};
        const double s_0 = (p.position[j] - p.position[i]).norm();
        bonds.add(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j),
                  spec.keep_original_shape ? rest_from_current(ends, p.radius[i], p.radius[j])
                                           : rest_straight(s_0, p.radius[i], p.radius[j]),
                  BondCoefficients::from_materials(bond_sphere(p, materials, i),
                                                   bond_sphere(p, materials, j), s_max_of(k)),
                  !spec.keep_original_shape);
    }
    return std::nullopt;
}

}  // namespace fiberdem
