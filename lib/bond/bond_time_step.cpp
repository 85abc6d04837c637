// Critical time step of the bond network (DESIGN.md §5).
//
// The linearised bond network has stiffness K and damping C in the coordinates (x, theta) of
// every sphere. The highest eigenvalue of M^-1/2 K M^-1/2 is bounded by its largest block row
// sum (block Gershgorin, 2-norms of the 3x3 blocks); the same bound on M^-1/2 C M^-1/2 gives c.
// Translational and rotational rows are kept apart so that the report says which governs. The
// shear spring couples x and theta through the levers l_i, l_j: that coupled shear-rotation mode
// is usually faster than the axial one. The step is that of a damped oscillator with omega and
// zeta = c / (2 omega) under this integrator, damped_critical_step (lib/force/force_term.hpp);
// `fiberdem verify` checks it against the bisected stable step for D = 0 ... 100.

#include <algorithm>
#include <cmath>
#include <limits>

#include "lib/bond/bond_term.hpp"

namespace fiberdem {

namespace {

struct Rows {
    std::vector<double> trans_k, rot_k, trans_d, rot_d;
    explicit Rows(std::size_t n) : trans_k(n, 0.0), rot_k(n, 0.0), trans_d(n, 0.0), rot_d(n, 0.0) {}
};

// Adds the rows of sphere a for one bond to sphere b (free_b: b moves).
// k_ax, k_sh: axial and shear spring; k_rot: rotational spring; l_a, l_b: levers.
void add_rows(double k_ax, double k_sh, double k_rot, double m_a, double m_b, double I_a,
              double I_b, double l_a, double l_b, bool free_b, double& trans, double& rot) {
    const double k_tr = std::max(k_ax, k_sh);
    trans += k_tr / m_a + k_sh * l_a / std::sqrt(m_a * I_a);
    rot += (k_sh * l_a * l_a + k_rot) / I_a + k_sh * l_a / std::sqrt(I_a * m_a);
    if (free_b) {
        trans += k_tr / std::sqrt(m_a * m_b) + k_sh * l_b / std::sqrt(m_a * I_b);
        rot +=
            k_sh * l_a / std::sqrt(I_a * m_b) + (k_sh * l_a * l_b + k_rot) / std::sqrt(I_a * I_b);
    }
}

}  // namespace

std::vector<TimeStepLimit> bond_time_step_limits(const Particles& p, const Bonds& bonds,
                                                 bool bending) {
    Rows rows(p.size());
    for (std::size_t b = 0; b < bonds.size(); ++b) {
        if (!bonds.intact[b]) continue;
        const auto i = bonds.i[b];
        const auto j = bonds.j[b];
        const BondStiffness c = bonds.stiffness(b);
        const BondRest r = bonds.rest(b);
        const double k_rot = bending ? std::max(c.k_b, c.k_tw) : 0.0;
        const double d_rot = bending ? std::max(c.d_b, c.d_tw) : 0.0;
        const bool free_i = !p.fixed[i];
        const bool free_j = !p.fixed[j];
        if (free_i) {
            add_rows(c.k_n, c.k_t, k_rot, p.mass[i], p.mass[j], p.inertia[i], p.inertia[j], r.l_i,
                     r.l_j, free_j, rows.trans_k[i], rows.rot_k[i]);
            add_rows(c.d_n, c.d_t, d_rot, p.mass[i], p.mass[j], p.inertia[i], p.inertia[j], r.l_i,
                     r.l_j, free_j, rows.trans_d[i], rows.rot_d[i]);
        }
        if (free_j) {
            add_rows(c.k_n, c.k_t, k_rot, p.mass[j], p.mass[i], p.inertia[j], p.inertia[i], r.l_j,
                     r.l_i, free_i, rows.trans_k[j], rows.rot_k[j]);
            add_rows(c.d_n, c.d_t, d_rot, p.mass[j], p.mass[i], p.inertia[j], p.inertia[i], r.l_j,
                     r.l_i, free_i, rows.trans_d[j], rows.rot_d[j]);
        }
    }

    TimeStepLimit best;
    best.term = "cohesion fiber bonds";
    best.dt = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double omega2 = std::max(rows.trans_k[i], rows.rot_k[i]);
        if (omega2 <= 0.0) continue;
        const double omega = std::sqrt(omega2);
        const double c = std::max(rows.trans_d[i], rows.rot_d[i]);
        const double zeta = c / (2.0 * omega);
        const double dt = damped_critical_step(omega, zeta);
        if (dt < best.dt) {
            best.dt = dt;
            best.omega = omega;
            best.zeta = zeta;
            best.mode = rows.rot_k[i] > rows.trans_k[i] ? "shear-rotation/bending" : "axial";
        }
    }
    if (!std::isfinite(best.dt)) return {};
    return {best};
}

}  // namespace fiberdem
