#include "app/verify/stability_study.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <sstream>

#include "app/verify/case_support.hpp"
#include "app/verify/small_systems.hpp"
#include "lib/force/gravity.hpp"

namespace fiberdem::app {

namespace {

constexpr std::size_t cell_spheres = 8;
constexpr double g = 9.81;  // [m/s^2]

}  // namespace

std::string spacing_name(Spacing s) {
    switch (s) {
        case Spacing::overlapping:
            return "overlapping";
        case Spacing::touching:
            return "touching";
        default:
            return "s_max = 1.0005 s_0";
    }
}

StabilityGrid full_stability_grid() {
    StabilityGrid grid;
    for (int e = 5; e <= 12; ++e) grid.Y.push_back(std::pow(10.0, e));
    for (int e = -6; e <= -1; ++e) grid.r.push_back(std::pow(10.0, e));
    grid.D = {0.0, 0.01, 1.0, 10.0, 100.0};
    grid.mass_ratio = {1.0, 1e2, 1e4};
    grid.spacing = {Spacing::overlapping, Spacing::touching, Spacing::near_break};
    return grid;
}

StabilityGrid corner_stability_grid() {
    StabilityGrid grid;
    grid.Y = {1e5, 1e12};
    grid.r = {1e-6, 1e-1};
    grid.D = {0.0, 100.0};
    grid.mass_ratio = {1.0, 1e4};
    grid.spacing = {Spacing::touching, Spacing::near_break};
    return grid;
}

StabilityCell stability_cell(double Y, double r, double D, double mass_ratio, Spacing spacing,
                             long steps, double dt_over_critical) {
    StabilityCell cell;
    cell.Y = Y;
    cell.r = r;
    cell.D = D;
    cell.mass_ratio = mass_ratio;
    cell.spacing = spacing;
    const double f = std::pow(mass_ratio, 0.25);
    const double rho = 1000.0;
    const double r_light = r / f;
    const double s_0 = (spacing == Spacing::overlapping ? 0.5 : 1.0) * (r + r_light);
    const double s_max = (spacing == Spacing::near_break ? 1.0005 : 1.1) * s_0;

    // A gently curved 3-D centreline with chords of exactly s_0.
    std::vector<SphereSpec> spheres;
    Vec3 x = Vec3::Zero();
    for (std::size_t k = 0; k < cell_spheres; ++k) {
        const bool heavy = k % 2 == 0;
        spheres.push_back({x, heavy ? r : r_light, heavy ? rho * f : rho, 0});
        const double t = static_cast<double>(k);
        x += s_0 * Vec3(1.0, 0.15 * std::sin(0.9 * t), 0.15 * std::cos(0.7 * t)).normalized();
    }
    BondedSystem s = bonded_fiber(spheres, {FiberMaterial{Y, 0.3, D, D}}, s_max, true);
    auto make_terms = [&] {
        auto terms = bond_terms(s);
        terms.push_back(std::make_unique<GravityTerm>(Vec3(0.0, 0.0, -g)));
        return terms;
    };
    cell.dt = dt_over_critical * critical_step(s.p, make_terms());

    // Kick: random velocities of 1e-3 s_0 omega_axial, spins of the same surface speed.
    const double speed = 1e-3 * s_0 * std::sqrt(s.bonds.stiffness(0).k_n / s.bonds.coeff(0).m_star);
    std::mt19937_64 gen(5);
    std::normal_distribution<double> n;
    for (std::size_t i = 0; i < s.p.size(); ++i) {
        s.p.velocity[i] = speed * Vec3(n(gen), n(gen), n(gen)).normalized();
        s.p.angular_velocity[i] = speed / s.p.radius[i] * Vec3(n(gen), n(gen), n(gen)).normalized();
    }
    const double floor = energy_floor(s, g);
    const std::size_t intact_0 = s.bonds.count_intact();

    Simulation sim(s.p, make_terms(), cell.dt, floor);
    // Uniform gravity does no work on the motion relative to the centre of mass (and Verlet
    // integrates a constant acceleration exactly), so the internal energy, kinetic energy in the
    // centre-of-mass frame + elastic + dissipated, is the conserved budget: unlike the total, it
    // is not swamped by the work of a long fall.
    double M = 0.0;
    for (const double m : s.p.mass) M += m;
    auto internal = [&] {
        Vec3 P = Vec3::Zero();
        for (std::size_t i = 0; i < s.p.size(); ++i) P += s.p.mass[i] * s.p.velocity[i];
        const EnergyBalance& e = sim.energy();
        return e.kinetic - 0.5 * P.squaredNorm() / M + e.elastic + e.dissipated;
    };
    const double E_0 = internal();
    cell.bounded = true;
    for (long k = 0; k < steps; ++k) {
        sim.step();
        const double ratio = internal() / (E_0 + floor);
        if (!std::isfinite(ratio) || ratio > stability_energy_bound) cell.bounded = false;
        if (std::isfinite(ratio))
            cell.energy_ratio = std::max(cell.energy_ratio, ratio);
        else
            cell.energy_ratio = std::numeric_limits<double>::infinity();
        if (sim.divergence()) {
            cell.failure = *sim.divergence();
            cell.bounded = false;
            break;
        }
    }
    cell.steps = static_cast<long>(sim.steps());
    cell.finished = cell.steps == steps && !sim.divergence();
    cell.bonds_broken = static_cast<int>(intact_0 - s.bonds.count_intact());
    return cell;
}

std::vector<StabilityCell> stability_study(const StabilityGrid& grid) {
    std::vector<StabilityCell> cells;
    for (const double Y : grid.Y)
        for (const double r : grid.r)
            for (const double D : grid.D)
                for (const double mu : grid.mass_ratio)
                    for (const Spacing sp : grid.spacing)
                        cells.push_back(stability_cell(Y, r, D, mu, sp, grid.steps));
    return cells;
}

namespace {

struct Tally {
    int ok = 0, total = 0;
    double worst = 0.0;
    void add(const StabilityCell& c) {
        ++total;
        ok += (c.bounded && c.finished) ? 1 : 0;
        worst = std::max(worst, c.energy_ratio);
    }
    std::string text() const {
        std::string s = std::to_string(ok) + "/" + std::to_string(total);
        return ok == total ? "ok " + s + ", E <= " + fmt_g(worst, 3) : "**FAIL " + s + "**";
    }
};

template <class Key>
std::string table(const std::vector<StabilityCell>& cells, const std::string& corner,
                  std::function<Key(const StabilityCell&)> row,
                  std::function<Key(const StabilityCell&)> col,
                  std::function<std::string(Key)> row_name,
                  std::function<std::string(Key)> col_name) {
    std::map<Key, std::map<Key, Tally>> t;
    std::map<Key, bool> cols;
    for (const auto& c : cells) {
        t[row(c)][col(c)].add(c);
        cols[col(c)] = true;
    }
    std::ostringstream s;
    s << "| " << corner << " |";
    for (const auto& [k, _] : cols) s << " " << col_name(k) << " |";
    s << "\n|---|";
    for (std::size_t k = 0; k < cols.size(); ++k) s << "---|";
    s << "\n";
    for (const auto& [rk, line] : t) {
        s << "| " << row_name(rk) << " |";
        for (const auto& [ck, _] : cols) {
            auto it = line.find(ck);
            s << " " << (it == line.end() ? "" : it->second.text()) << " |";
        }
        s << "\n";
    }
    return s.str();
}

}  // namespace

std::string stability_map(const std::vector<StabilityCell>& cells) {
    std::ostringstream s;
    auto sci = [](double x) { return fmt_g(x, 2); };
    int ok = 0;
    double worst = 0.0;
    long steps = 0;
    int broken = 0;
    for (const auto& c : cells) {
        ok += (c.bounded && c.finished) ? 1 : 0;
        worst = std::max(worst, c.energy_ratio);
        steps += c.steps;
        broken += c.bonds_broken;
    }
    s << "Cells bounded and finished: " << ok << " of " << cells.size()
      << "; largest internal energy (kinetic in the centre-of-mass frame + elastic + "
         "dissipated) over its initial value: "
      << fmt_g(worst, 4) << " (bounded: <= 4/3, Verlet's energy swing at dt = 0.5 dt_c); " << steps
      << " steps in all; " << broken << " bonds broken (near-break spacing).\n\n";
    s << "Each entry: cells bounded / cells over the other parameters, and the largest energy "
         "ratio among them.\n\n";
    s << table<double>(
        cells, "Y [Pa] \\ r [m]", [](const StabilityCell& c) { return c.Y; },
        [](const StabilityCell& c) { return c.r; }, sci, sci);
    s << "\n";
    s << table<double>(
        cells, "D \\ mass ratio", [](const StabilityCell& c) { return c.D; },
        [](const StabilityCell& c) { return c.mass_ratio; }, sci, sci);
    s << "\n";
    s << table<int>(
        cells, "spacing", [](const StabilityCell& c) { return static_cast<int>(c.spacing); },
        [](const StabilityCell&) { return 0; },
        [](int k) { return spacing_name(static_cast<Spacing>(k)); },
        [](int) { return std::string("all cells"); });
    return s.str();
}

}  // namespace fiberdem::app
