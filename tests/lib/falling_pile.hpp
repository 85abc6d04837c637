#pragma once
// The falling pile of the thread-team and state tests: 60 straight fibers of 20 spheres in 6
// crossed layers a few micrometres apart, falling at 0.5 m/s +- 20 % onto a floor at z = 0,
// each sphere jostled by up to 0.05 m/s, so that bonds stretched past s_max = 1.02 s_0 break.

#include <catch2/catch.hpp>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/state/bonds.hpp"
#include "lib/state/particles.hpp"
#include "tests/lib/test_support.hpp"

namespace fiberdem::test {

struct FallingPile {
    static constexpr double r = 0.5e-3, s_0 = 1.0e-3;  // [m]
    Particles p;
    Bonds bonds;

    /// sideways [m/s]: a velocity along x added to every sphere (towards a side wall).
    explicit FallingPile(double sideways = 0.0) {
        Random rng(3);
        const std::vector<FiberMaterial> fm{FiberMaterial{1e7, 0.3, 0.5, 0.5}};
        for (int f = 0; f < 60; ++f) {
            const int layer = f / 10, row = f % 10;
            const double z = r + 0.01e-3 + layer * (2.0 * r + 0.02e-3);
            const double fall = -0.5 * (1.0 + 0.2 * rng.uniform(-1.0, 1.0));
            const std::size_t first = p.size();
            for (int k = 0; k < 20; ++k) {
                const double along = (k - 9.5) * s_0, across = (row - 4.5) * 1.5e-3;
                const Vec3 x = layer % 2 == 0 ? Vec3(along, across, z) : Vec3(across, along, z);
                p.add(x, r, 1000.0, f, 0);
                p.velocity.back() = Vec3(sideways, 0.0, fall) + rng.vector(0.05);
            }
            REQUIRE_FALSE(create_fiber_bonds(p, fm, {first, 20, false, 1.02 * s_0, false}, bonds));
        }
    }
};

}  // namespace fiberdem::test
