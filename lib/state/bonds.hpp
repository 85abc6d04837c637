#pragma once
// Structure-of-arrays bond state (DESIGN.md §1): the two spheres, rest state, coefficients and
// intact flag of every bond. Coefficients are shared: bonds between spheres of the same kinds
// point into one small table (a fiber of one material has a single entry), which keeps the hot
// loop's working set to the rest state and the sphere indices.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "lib/bond/bond_coefficients.hpp"
#include "lib/bond/cohesion_fiber_bond.hpp"

namespace fiberdem {

struct Bonds {
    std::vector<std::int32_t> i;
    std::vector<std::int32_t> j;
    std::vector<std::uint32_t> rest_of;   ///< index into rests
    std::vector<BondRest> rests;          ///< rest states (straight fibers share one)
    std::vector<std::uint32_t> kind;      ///< index into kinds
    std::vector<BondCoefficients> kinds;  ///< distinct coefficient sets
    std::vector<std::uint8_t> intact;     ///< 0 once broken; never restored
    std::size_t broken = 0;               ///< bonds broken so far (mark_broken counts them)

    /// Breaks bond b for good. Safe from several threads at once (bonds break seldom).
    void mark_broken(std::size_t b) {
        intact[b] = 0;
        std::atomic_ref<std::size_t>(broken).fetch_add(1, std::memory_order_relaxed);
    }

    std::size_t size() const { return i.size(); }

    /// Gives back the arrays' growth reserve once the bonds are all added (as
    /// Particles::shrink_to_fit).
    void shrink_to_fit() {
        i.shrink_to_fit();
        j.shrink_to_fit();
        rest_of.shrink_to_fit();
        rests.shrink_to_fit();
        kind.shrink_to_fit();
        kinds.shrink_to_fit();
        intact.shrink_to_fit();
    }
    std::size_t count_intact() const {
        std::size_t n = 0;
        for (auto f : intact) n += f;
        return n;
    }
    const BondCoefficients& coeff(std::size_t b) const { return kinds[kind[b]]; }

    const BondRest& rest(std::size_t b) const { return rests[rest_of[b]]; }

    /// Appends an intact bond. Coefficients that agree with an existing entry to 1e-12 (the
    /// round-off of rest lengths computed from coordinates) share it. share_rest: the rest state
    /// is a model choice, not a measured shape (keep_original_shape off), and may be shared in
    /// the same way; a measured rest state (on) is always the bond's own, so that the bond starts
    /// with exactly zero force.
    std::size_t add(std::int32_t a, std::int32_t b, const BondRest& r, const BondCoefficients& c,
                    bool share_rest = false);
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
