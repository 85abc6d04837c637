#pragma once
// W consecutive bonds' inputs as lanes (lib/simd/lanes.hpp): lane k is bond b + k. The bond loop
// evaluates runs of bonds this way; the lanes test checks it against the scalar kernel.

#include <cstddef>
#include <cstdint>

#include "lib/bond/cohesion_fiber_bond.hpp"
#include "lib/simd/lanes.hpp"
#include "lib/state/bonds.hpp"
#include "lib/state/particles.hpp"

namespace fiberdem {

/// The two spheres of bonds b ... b + L::width - 1.
template <class L>
[[gnu::always_inline]] inline BondEndsOf<L> ends_in_lanes(const Particles& p, const Bonds& bonds,
                                                          std::size_t b) {
    const std::int32_t* i = &bonds.i[b];
    const std::int32_t* j = &bonds.j[b];
    return {lanes3<L>([&](int k) { return p.position[i[k]]; }),
            lanes3<L>([&](int k) { return p.position[j[k]]; }),
            lanes3<L>([&](int k) { return p.velocity[i[k]]; }),
            lanes3<L>([&](int k) { return p.velocity[j[k]]; }),
            lanes3<L>([&](int k) { return p.angular_velocity[i[k]]; }),
            lanes3<L>([&](int k) { return p.angular_velocity[j[k]]; }),
            lanes_q<L>([&](int k) { return p.orientation[i[k]]; }),
            lanes_q<L>([&](int k) { return p.orientation[j[k]]; })};
}

/// The rest states of bonds b ... b + L::width - 1, as Bonds::rest composes each. Plastic: the
/// bonds' own rest rotations (Bonds::q_rel).
template <class L, bool Plastic = false>
[[gnu::always_inline]] inline BondRestOf<L> rest_in_lanes(const Bonds& bonds, std::size_t b) {
    auto shape = [&](int k) -> const BondShape& {
        return bonds.shapes[bonds.shape_of[b + static_cast<std::size_t>(k)]];
    };
    const L s_0 = lanes<L>([&](int k) { return bonds.s_0[b + static_cast<std::size_t>(k)]; });
    const L f_i = lanes<L>([&](int k) { return shape(k).f_i; });
    const L f_j = lanes<L>([&](int k) { return shape(k).f_j; });
    return {lanes3<L>([&](int k) { return shape(k).a_i; }),
            lanes3<L>([&](int k) { return shape(k).a_j; }),
            lanes_q<L>([&](int k) {
                if constexpr (Plastic) return bonds.q_rel[b + static_cast<std::size_t>(k)];
                return shape(k).q_rel0;
            }),
            f_i * s_0,
            f_j * s_0,
            s_0,
            f_i,
            f_j};
}

/// The coefficient scales of bonds b ... b + L::width - 1: one set in every lane when the bonds
/// share it, each bond's own otherwise (the same values either way).
template <class L>
[[gnu::always_inline]] inline BondScalesOf<L> scales_in_lanes(const Bonds& bonds, std::size_t b,
                                                              bool one_kind) {
    if (one_kind) {
        const BondScales& c = bonds.coeff(b).scales;
        return {L(c.Y_A), L(c.G_A), L(c.Y_I), L(c.G_J), L(c.C_n), L(c.C_t), L(c.C_b), L(c.C_tw)};
    }
    auto c = [&](int k) -> const BondScales& {
        return bonds.coeff(b + static_cast<std::size_t>(k)).scales;
    };
    return {lanes<L>([&](int k) { return c(k).Y_A; }), lanes<L>([&](int k) { return c(k).G_A; }),
            lanes<L>([&](int k) { return c(k).Y_I; }), lanes<L>([&](int k) { return c(k).G_J; }),
            lanes<L>([&](int k) { return c(k).C_n; }), lanes<L>([&](int k) { return c(k).C_t; }),
            lanes<L>([&](int k) { return c(k).C_b; }), lanes<L>([&](int k) { return c(k).C_tw; })};
}

}  // namespace fiberdem
