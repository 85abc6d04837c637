#pragma once
// Structure-of-arrays bond state (DESIGN.md §1): the two spheres, rest length, rest shape,
// coefficients and intact flag of every bond. The rest length is every bond's own; the rest shape
// and the coefficients are shared: bonds between spheres of the same material pair and radii point
// into one small table of coefficient sets (a fiber of one material has a single entry), and the
// bonds of straight fibers (keep_original_shape off) of one pair of radii into one rest shape.
// That keeps the hot loop's working set to the sphere indices and the rest lengths, and the bond
// loop's lanes (lib/bond/bond_term.cpp) take every bond, whatever its rest length.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "lib/bond/bond_coefficients.hpp"
#include "lib/bond/cohesion_fiber_bond.hpp"

namespace fiberdem {

/// A bond's rest state apart from its rest length (BondRest without s_0 and the levers).
struct BondShape {
    Vec3 a_i, a_j;  ///< attachment directions in the body frames of i and j
    Quat q_rel0;    ///< body_i_from_body_j at rest
    double f_i;     ///< r_i / (r_i + r_j)
    double f_j;     ///< r_j / (r_i + r_j)

    bool operator==(const BondShape& o) const {
        return a_i == o.a_i && a_j == o.a_j && q_rel0.coeffs() == o.q_rel0.coeffs() &&
               f_i == o.f_i && f_j == o.f_j;
    }
};

/// One bond that broke, as the bond term found it.
struct BondBreak {
    double time = 0.0;  ///< of the state in which it was found broken [s]
    std::uint32_t bond = 0;
    BreakCause cause = BreakCause::stretch;
    Vec3 position = Vec3::Zero();  ///< the centre-line contact point x_i + f_i (x_j - x_i) [m]
    double energy = 0.0;           ///< the elastic energy it held, released [J]
};

struct Bonds {
    std::vector<std::int32_t> i;
    std::vector<std::int32_t> j;
    std::vector<double> s_0;              ///< rest length of each bond [m]
    std::vector<std::uint32_t> shape_of;  ///< index into shapes
    std::vector<BondShape> shapes;        ///< rest shapes (straight fibers share one)
    std::vector<std::uint32_t> kind;      ///< index into kinds
    std::vector<BondCoefficients> kinds;  ///< coefficient sets, one per material pair and radii
    std::vector<std::uint8_t> intact;     ///< 0 once broken; never restored
    std::size_t broken = 0;               ///< bonds broken so far (mark_broken counts them)
    /// Of those, how many by each cause (BreakCause), counted by the bond term.
    std::array<std::uint64_t, break_causes> broken_by{};
    /// Plastic bonds only (make_plastic): each bond's own rest relative rotation, which plastic
    /// flow moves; empty otherwise (the shapes' q_rel0 hold).
    std::vector<Quat> q_rel;
    /// The breaks since the output last took them (take_breaks), in the order found.
    std::vector<BondBreak> breaks;
    /// Bond evaluations outside the lanes so far (the bond term counts them): the last
    /// bonds.size() % W bonds, W the lane width, per evaluation of the term.
    std::uint64_t scalar_evaluations = 0;

    /// Breaks bond b for good. Safe from several threads at once (bonds break seldom).
    void mark_broken(std::size_t b) {
        intact[b] = 0;
        std::atomic_ref<std::size_t>(broken).fetch_add(1, std::memory_order_relaxed);
    }

    std::size_t size() const { return i.size(); }

    /// Gives every bond its own rest relative rotation (q_rel), from its shape, so that plastic
    /// flow can move it.
    void make_plastic() {
        q_rel.resize(size());
        for (std::size_t b = 0; b < size(); ++b) q_rel[b] = shapes[shape_of[b]].q_rel0;
    }

    /// The breaks recorded since the last call; the record is left empty.
    std::vector<BondBreak> take_breaks() { return std::exchange(breaks, {}); }

    /// Gives back the arrays' growth reserve once the bonds are all added (as
    /// Particles::shrink_to_fit).
    void shrink_to_fit() {
        i.shrink_to_fit();
        j.shrink_to_fit();
        s_0.shrink_to_fit();
        shape_of.shrink_to_fit();
        shapes.shrink_to_fit();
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

    /// Stiffness and damping of bond b (its coefficient set at its rest length).
    BondStiffness stiffness(std::size_t b) const { return coeff(b).at(s_0[b]); }

    /// The rest state of bond b: its shape with the levers l = f s_0 of its rest length.
    BondRest rest(std::size_t b) const {
        const BondShape& h = shapes[shape_of[b]];
        const double s = s_0[b];
        return BondRest{h.a_i, h.a_j, q_rel.empty() ? h.q_rel0 : q_rel[b], h.f_i * s, h.f_j * s, s,
                        h.f_i, h.f_j};
    }

    /// Appends an intact bond with rest state r (whose levers must be f s_0, as
    /// rest_from_current and rest_straight make them). Equal coefficient sets share one entry.
    /// share_rest: the rest shape is a model choice, not a measured shape (keep_original_shape
    /// off), and equal shapes may be shared in the same way; a measured rest shape (on) is always
    /// the bond's own.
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
