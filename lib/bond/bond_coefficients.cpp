#include "lib/bond/bond_coefficients.hpp"

#include <algorithm>
#include <cmath>

#include "lib/math.hpp"

namespace fiberdem {

BondCoefficients BondCoefficients::from_materials(const BondSphere& i, const BondSphere& j,
                                                  double s_max) {
    const FiberMaterial& a = i.material;
    const FiberMaterial& b = j.material;
    BondCoefficients c{};
    // The seed prints (1 - nu_j) in the second term; that would make forces depend on the
    // numbering of the spheres. The symmetric form is used (DESIGN.md §3.1).
    c.Y_star = 1.0 / ((1.0 - sqr(a.nu)) / a.Y + (1.0 - sqr(b.nu)) / b.Y);
    c.G_star =
        1.0 / (2.0 * (2.0 - a.nu) * (1.0 + a.nu) / a.Y + 2.0 * (2.0 - b.nu) * (1.0 + b.nu) / b.Y);
    c.r_star = i.r * j.r / (i.r + j.r);
    c.m_star = i.m * j.m / (i.m + j.m);
    c.I_star = i.I * j.I / (i.I + j.I);
    c.A = pi * sqr(c.r_star);
    c.I_area = pi * sqr(sqr(c.r_star)) / 4.0;
    const double J_area = 2.0 * c.I_area;
    c.s_max = s_max;
    // The weaker material governs, whichever sphere is called i.
    c.tensile_strength = std::min(a.sigma_t, b.sigma_t);
    c.shear_strength = std::min(a.tau_s, b.tau_s);
    const double sigma_y = std::min(a.sigma_y, b.sigma_y);
    const double r3 = c.r_star * c.r_star * c.r_star;
    c.M_p = 4.0 / 3.0 * sigma_y * r3;
    c.T_p = 2.0 * pi / 3.0 * (sigma_y / std::sqrt(3.0)) * r3;

    // k = K / s_0 for K = Y* A, G* A, Y* I, G* J.
    BondScales& k = c.scales;
    k.Y_A = c.Y_star * c.A;
    k.G_A = c.G_star * c.A;
    k.Y_I = c.Y_star * c.I_area;
    k.G_J = c.G_star * J_area;

    // The pair damping ratio of the seed: D = d / (2 sqrt(k m*)), so d = 2 D sqrt(K m*) /
    // sqrt(s_0). Damping ratios may differ between the two materials; the mean is used so that
    // the coefficient stays symmetric.
    const double D_n = 0.5 * (a.D_n + b.D_n);
    const double D_t = 0.5 * (a.D_t + b.D_t);
    k.C_n = 2.0 * D_n * std::sqrt(k.Y_A * c.m_star);
    k.C_t = 2.0 * D_t * std::sqrt(k.G_A * c.m_star);
    k.C_b = 2.0 * D_t * std::sqrt(k.Y_I * c.I_star);
    k.C_tw = 2.0 * D_t * std::sqrt(k.G_J * c.I_star);
    return c;
}

}  // namespace fiberdem
