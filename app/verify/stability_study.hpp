#pragma once
// Stability on stiff and extreme cases (DESIGN.md §7): with dt = "auto" (0.5 x the estimated
// critical step), one kicked fiber falling under gravity stays bounded in energy and finishes,
// over a grid of fiberStiffnessYM, radius, damping ratio, mass ratio inside the fiber and spacing.

#include <string>
#include <vector>

namespace fiberdem::app {

/// How the spheres of a stability cell are spaced.
enum class Spacing {
    overlapping,  ///< s_0 = (r_i + r_j) / 2, s_max = 1.1 s_0
    touching,     ///< s_0 = r_i + r_j, s_max = 1.1 s_0
    near_break,   ///< s_0 = r_i + r_j, s_max = 1.0005 s_0: the kick breaks bonds
};

std::string spacing_name(Spacing s);

/// dt = "auto" with the default simulation.dt_safety: 0.5 x the critical step.
inline constexpr double auto_dt_over_critical = 0.5;
/// Velocity Verlet conserves a modified energy: the measured energy of a mode swings up to
/// 1/(1 - (omega dt/2)^2) of its initial value, 4/3 at omega dt = 1 (dt = 0.5 x 2/omega). A cell
/// is bounded while its internal energy (centre-of-mass frame) over the initial one stays below.
inline constexpr double stability_energy_bound =
    1.0 / (1.0 - auto_dt_over_critical * auto_dt_over_critical);

struct StabilityGrid {
    std::vector<double> Y;           ///< fiberStiffnessYM [Pa]
    std::vector<double> r;           ///< radius of the heavy spheres [m]
    std::vector<double> D;           ///< D_n = D_t
    std::vector<double> mass_ratio;  ///< heavy / light sphere mass, alternating along the fiber
    std::vector<Spacing> spacing;
    long steps = 2000;
};

/// Every decade of Y in [1e5, 1e12] and r in [1e-6, 1e-1], D in {0, 0.01, 1, 10, 100}, mass ratio
/// {1, 1e2, 1e4}, all three spacings.
StabilityGrid full_stability_grid();

/// The corners: Y {1e5, 1e12}, r {1e-6, 1e-1}, D {0, 100}, mass ratio {1, 1e4}, touching and
/// near-break spacing.
StabilityGrid corner_stability_grid();

struct StabilityCell {
    double Y = 0.0, r = 0.0, D = 0.0, mass_ratio = 1.0;
    Spacing spacing = Spacing::touching;
    double dt = 0.0;        ///< dt = auto [s]
    long steps = 0;         ///< steps done
    bool finished = false;  ///< every planned step done without a divergence
    /// energy_ratio <= stability_energy_bound and no divergence found by the Simulation
    bool bounded = false;
    /// max_t E_int(t) / (E_int(0) + floor), E_int = kinetic energy in the centre-of-mass frame
    /// + elastic + dissipated: what uniform gravity cannot change
    double energy_ratio = 0.0;
    int bonds_broken = 0;
    std::string failure;  ///< the Simulation's divergence message, if any
};

/// One cell: a fiber of 8 spheres, heavy and light alternating (radius and density ratios
/// mass_ratio^(1/4) each), gently curved in 3-D, bonded in its own shape, bending on, every sphere
/// kicked (bond strain rate about 1e-3 per fastest period), gravity 9.81 m/s^2.
/// dt = dt_over_critical x the estimated critical step (0.5: dt = "auto" with the default
/// simulation.dt_safety).
StabilityCell stability_cell(double Y, double r, double D, double mass_ratio, Spacing spacing,
                             long steps, double dt_over_critical = auto_dt_over_critical);

std::vector<StabilityCell> stability_study(const StabilityGrid& grid);

/// Markdown maps: Y against r (cells bounded / cells), D against mass ratio, and the spacings.
std::string stability_map(const std::vector<StabilityCell>& cells);

}  // namespace fiberdem::app
