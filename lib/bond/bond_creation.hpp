#pragma once
// Bond creation at insertion (DESIGN.md §3.1): consecutive spheres of one fiber are bonded when
// their centre distance is below maxDistanceBond, with zero force and torque (on) or with the
// straight fiber as rest shape (off).

#include <optional>
#include <string>
#include <vector>

#include "lib/state/bonds.hpp"
#include "lib/state/particles.hpp"

namespace fiberdem {

struct FiberBondSpec {
    std::size_t first = 0;             ///< index of the fiber's first sphere
    std::size_t count = 0;             ///< spheres of the fiber, stored consecutively
    bool closed = false;               ///< ring: bond the last sphere to the first
    double s_max = 0.0;                ///< maxDistanceBond [m]
    bool keep_original_shape = false;  ///< on: rest = inserted shape; off: rest = straight
    /// > 0: each bond's maxDistanceBond is this factor times its own rest length (s_max unused),
    /// for chains whose spacing varies (spheres of varying radius that touch).
    double s_max_factor = 0.0;
};

/// Creates the bonds of one fiber. The spheres' orientations must already be the fiber's
/// rotation-minimising frames (body x = tangent) when keep_original_shape is off. Returns an
/// error text, and creates nothing, when a bond's s_max <= the distance of its two spheres (no
/// bond would form) or >= the distance of either sphere to the sphere beyond the other
/// (next-but-one: bonds would skip one).
std::optional<std::string> create_fiber_bonds(const Particles& p,
                                              const std::vector<FiberMaterial>& materials,
                                              const FiberBondSpec& spec, Bonds& bonds);

}  // namespace fiberdem
