#include "lib/state/bonds.hpp"

#include <functional>

namespace fiberdem {

namespace {

bool same_kind(const BondCoefficients& a, const BondCoefficients& b) {
    const BondScales &x = a.scales, &y = b.scales;
    return x.Y_A == y.Y_A && x.G_A == y.G_A && x.Y_I == y.Y_I && x.G_J == y.G_J && x.C_n == y.C_n &&
           x.C_t == y.C_t && x.C_b == y.C_b && x.C_tw == y.C_tw && a.s_max == b.s_max &&
           a.Y_star == b.Y_star && a.G_star == b.G_star && a.r_star == b.r_star &&
           a.m_star == b.m_star && a.I_star == b.I_star && a.A == b.A && a.I_area == b.I_area &&
           a.tensile_strength == b.tensile_strength && a.shear_strength == b.shear_strength &&
           a.M_p == b.M_p && a.T_p == b.T_p;
}

/// Index of an entry of `table` that `same` finds equal to x among the last few (appended
/// otherwise). Bonds come fiber by fiber, so a match is among the last entries added; looking no
/// further keeps insertion O(1) when every entry differs (measured rest shapes).
template <class T, class Same>
std::uint32_t shared_index(std::vector<T>& table, std::uint32_t last, const T& x, Same&& same) {
    if (last < table.size() && same(table[last], x)) return last;
    const std::size_t from = table.size() > 8 ? table.size() - 8 : 0;
    for (std::size_t m = from; m < table.size(); ++m)
        if (same(table[m], x)) return static_cast<std::uint32_t>(m);
    table.push_back(x);
    return static_cast<std::uint32_t>(table.size() - 1);
}

}  // namespace

std::size_t Bonds::add(std::int32_t a, std::int32_t b, const BondRest& r, const BondCoefficients& c,
                       bool share_rest) {
    const auto none = static_cast<std::uint32_t>(-1);
    kind.push_back(shared_index(kinds, kind.empty() ? none : kind.back(), c, same_kind));
    const BondShape h{r.a_i, r.a_j, r.q_rel0, r.f_i, r.f_j};
    if (share_rest) {
        shape_of.push_back(shared_index(shapes, shape_of.empty() ? none : shape_of.back(), h,
                                        std::equal_to<BondShape>{}));
    } else {
        shapes.push_back(h);
        shape_of.push_back(static_cast<std::uint32_t>(shapes.size() - 1));
    }
    s_0.push_back(r.s_0);
    i.push_back(a);
    j.push_back(b);
    intact.push_back(1);
    return i.size() - 1;
}

}  // namespace fiberdem
