#include "lib/state/bonds.hpp"

#include <algorithm>
#include <cmath>

namespace fiberdem {

namespace {

bool close(double a, double b) {
    return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
}

bool same_kind(const BondCoefficients& a, const BondCoefficients& b) {
    return close(a.k_n, b.k_n) && close(a.k_t, b.k_t) && close(a.k_b, b.k_b) &&
           close(a.k_tw, b.k_tw) && close(a.d_n, b.d_n) && close(a.d_t, b.d_t) &&
           close(a.d_b, b.d_b) && close(a.d_tw, b.d_tw) && close(a.s_0, b.s_0) &&
           a.s_max == b.s_max && close(a.Y_star, b.Y_star) && close(a.G_star, b.G_star) &&
           close(a.r_star, b.r_star) && close(a.m_star, b.m_star) && close(a.I_star, b.I_star);
}

bool same_rest(const BondRest& a, const BondRest& b) {
    return a.a_i == b.a_i && a.a_j == b.a_j && a.q_rel0.coeffs() == b.q_rel0.coeffs() &&
           close(a.l_i, b.l_i) && close(a.l_j, b.l_j) && close(a.s_0, b.s_0) && close(a.f_i, b.f_i);
}

/// Index of an entry of `table` that `same` finds equal to x among the last few (appended
/// otherwise). Bonds come fiber by fiber, so a match is among the last entries added; looking no
/// further keeps insertion O(1) when every bond differs (curved fibers with exact chords).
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
    if (share_rest) {
        rest_of.push_back(
            shared_index(rests, rest_of.empty() ? none : rest_of.back(), r, same_rest));
    } else {
        rests.push_back(r);
        rest_of.push_back(static_cast<std::uint32_t>(rests.size() - 1));
    }
    i.push_back(a);
    j.push_back(b);
    intact.push_back(1);
    return i.size() - 1;
}

}  // namespace fiberdem
