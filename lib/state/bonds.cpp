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

}  // namespace

std::size_t Bonds::add(std::int32_t a, std::int32_t b, const BondRest& r,
                       const BondCoefficients& c) {
    // Bonds come fiber by fiber, so a match is among the last kinds added; looking no further
    // keeps insertion O(1) when every bond is different (curved fibers with exact chords).
    std::uint32_t k = static_cast<std::uint32_t>(kinds.size());
    if (!kind.empty() && same_kind(kinds[kind.back()], c)) {
        k = kind.back();
    } else {
        const std::size_t from = kinds.size() > 8 ? kinds.size() - 8 : 0;
        for (std::size_t m = from; m < kinds.size(); ++m)
            if (same_kind(kinds[m], c)) {
                k = static_cast<std::uint32_t>(m);
                break;
            }
    }
    if (k == kinds.size()) kinds.push_back(c);
    i.push_back(a);
    j.push_back(b);
    rest.push_back(r);
    kind.push_back(k);
    intact.push_back(1);
    return i.size() - 1;
}

}  // namespace fiberdem
