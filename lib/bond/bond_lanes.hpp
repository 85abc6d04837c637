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

/// The rest states of bonds b ... b + L::width - 1.
template <class L>
[[gnu::always_inline]] inline BondRestOf<L> rest_in_lanes(const Bonds& bonds, std::size_t b) {
    auto rest = [&](int k) -> const BondRest& {
        return bonds.rest(b + static_cast<std::size_t>(k));
    };
    return {lanes3<L>([&](int k) { return rest(k).a_i; }),
            lanes3<L>([&](int k) { return rest(k).a_j; }),
            lanes_q<L>([&](int k) { return rest(k).q_rel0; }),
            lanes<L>([&](int k) { return rest(k).l_i; }),
            lanes<L>([&](int k) { return rest(k).l_j; }),
            lanes<L>([&](int k) { return rest(k).s_0; }),
            lanes<L>([&](int k) { return rest(k).f_i; })};
}

}  // namespace fiberdem
