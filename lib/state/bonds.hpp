#pragma once
// Structure-of-arrays bond state (DESIGN.md §1): the two spheres, rest state, coefficients and
// intact flag of every bond.

#include <cstdint>
#include <vector>

#include "lib/bond/bond_coefficients.hpp"
#include "lib/bond/cohesion_fiber_bond.hpp"

namespace fiberdem {

struct Bonds {
    std::vector<std::int32_t> i;
    std::vector<std::int32_t> j;
    std::vector<BondRest> rest;
    std::vector<BondCoefficients> coeff;
    std::vector<std::uint8_t> intact;  ///< 0 once broken; never restored

    std::size_t size() const { return i.size(); }
    std::size_t count_intact() const {
        std::size_t n = 0;
        for (auto f : intact) n += f;
        return n;
    }
};

/// Per-bond quantities for output, computed at output times only.
struct BondObservables {
    std::vector<std::int32_t> bond;  ///< index into Bonds of each intact bond listed
    std::vector<double> normal_force;
    std::vector<double> shear_force;
    std::vector<double> bending_moment;
    std::vector<double> twist_moment;
    std::vector<double> strain;
    std::vector<double> energy;
};

}  // namespace fiberdem
