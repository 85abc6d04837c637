#include "lib/bond/bond_term.hpp"

#include <algorithm>
#include <sstream>

#include "lib/cpu_dispatch.hpp"
#include "lib/parallel.hpp"
#include "lib/simd/lanes.hpp"

namespace fiberdem {

namespace {

[[gnu::always_inline]] inline BondEnds gather(const Particles& p, std::int32_t i, std::int32_t j) {
    return BondEnds{p.position[i],    p.position[j],         p.velocity[i],
                    p.velocity[j],    p.angular_velocity[i], p.angular_velocity[j],
                    p.orientation[i], p.orientation[j]};
}

/// One bond's forces into the two spheres.
[[gnu::always_inline]] inline void scatter(ForceTorque& ft, std::int32_t i, std::int32_t j,
                                           const Vec3& force_on_j, const Vec3& torque_on_i,
                                           const Vec3& torque_on_j) {
    ft.force[j] += force_on_j;
    ft.force[i] -= force_on_j;
    ft.torque[i] += torque_on_i;
    ft.torque[j] += torque_on_j;
}

/// Bonds [begin, end) in order, forces added straight into ft. Runs of four intact bonds of one
/// kind are evaluated together in Lanes (one SIMD instruction per four bonds' operation); the
/// forces are still added bond by bond, in bond order, so the sums do not depend on the grouping
/// beyond the fixed lane arithmetic.
template <bool Bending, bool Damping>
FIBERDEM_HOT_LOOP TermEnergy bond_chunk(const Particles& p, Bonds& bonds, ForceTorque& ft,
                                        std::size_t begin, std::size_t end) {
    TermEnergy total;
    auto one = [&](std::size_t b) {
        if (!bonds.intact[b]) return;
        const std::int32_t i = bonds.i[b];
        const std::int32_t j = bonds.j[b];
        const BondResult r =
            evaluate<Bending, Damping, false>(bonds.coeff(b), bonds.rest(b), gather(p, i, j));
        if (r.broken) {
            bonds.mark_broken(b);
            return;
        }
        scatter(ft, i, j, r.force_on_j, r.torque_on_i, r.torque_on_j);
        total.potential += r.energy;
        total.dissipation += r.dissipation;
    };
    constexpr int W = Lanes::width;
    std::size_t b = begin;
    for (; b + W <= end; b += W) {
        bool same = true;
        for (int k = 0; k < W; ++k)
            same = same && bonds.intact[b + k] && bonds.kind[b + k] == bonds.kind[b];
        if (!same) {
            for (int k = 0; k < W; ++k) one(b + k);
            continue;
        }
        const std::int32_t* i = &bonds.i[b];
        const std::int32_t* j = &bonds.j[b];
        const BondEndsOf<Lanes> e{lanes3([&](int k) { return p.position[i[k]]; }),
                                  lanes3([&](int k) { return p.position[j[k]]; }),
                                  lanes3([&](int k) { return p.velocity[i[k]]; }),
                                  lanes3([&](int k) { return p.velocity[j[k]]; }),
                                  lanes3([&](int k) { return p.angular_velocity[i[k]]; }),
                                  lanes3([&](int k) { return p.angular_velocity[j[k]]; }),
                                  lanes_q([&](int k) { return p.orientation[i[k]]; }),
                                  lanes_q([&](int k) { return p.orientation[j[k]]; })};
        const BondRestOf<Lanes> rest{lanes3([&](int k) { return bonds.rest(b + k).a_i; }),
                                     lanes3([&](int k) { return bonds.rest(b + k).a_j; }),
                                     lanes_q([&](int k) { return bonds.rest(b + k).q_rel0; }),
                                     lanes([&](int k) { return bonds.rest(b + k).l_i; }),
                                     lanes([&](int k) { return bonds.rest(b + k).l_j; }),
                                     lanes([&](int k) { return bonds.rest(b + k).s_0; }),
                                     lanes([&](int k) { return bonds.rest(b + k).f_i; })};
        const BondCoefficients& c = bonds.coeff(b);
        const BondResultOf<Lanes> r = evaluate<Bending, Damping, false>(c, rest, e);
        for (int k = 0; k < W; ++k) {
            if (r.length[k] > c.s_max) {
                bonds.mark_broken(b + k);
                continue;
            }
            scatter(ft, bonds.i[b + k], bonds.j[b + k], lane(r.force_on_j, k),
                    lane(r.torque_on_i, k), lane(r.torque_on_j, k));
            total.potential += r.energy[k];
            total.dissipation += r.dissipation[k];
        }
    }
    for (; b < end; ++b) one(b);
    return total;
}

/// The chunks' energies in chunk order, not thread order: independent of the thread count.
TermEnergy chunk_total(const std::vector<TermEnergy>& partial) {
    TermEnergy total;
    for (const TermEnergy& e : partial) total += e;
    return total;
}

template <bool Bending, bool Damping>
class CohesionFiberBondTerm final : public TeamForceTerm {
  public:
    explicit CohesionFiberBondTerm(Bonds& bonds)
        : bonds_(bonds), schedule_(BondSchedule::of(bonds)), partial_(schedule_.chunks) {}

    std::string name() const override { return "cohesion fiber bonds"; }
    bool centre_of_mass_neutral() const override { return true; }

    std::string describe() const override {
        std::ostringstream s;
        s << bonds_.size() << " bonds: normal + shear" << (Bending ? " + bending + twist" : "")
          << (Damping ? ", damped" : ", undamped");
        return s.str();
    }

    void prepare(const Particles&, const StepContext&) override {
        partial_.resize(schedule_.chunks);
    }
    void compute_team(const Particles& p, ForceTorque& ft, const StepContext&,
                      const Team& team) override {
        accumulate_bond_forces_team<Bending, Damping>(p, bonds_, schedule_, partial_, ft, team);
    }
    TermEnergy finish() override { return chunk_total(partial_); }
    bool writes_others_spheres() const override { return true; }

    std::vector<TimeStepLimit> time_step_limits(const Particles& p) const override {
        return bond_time_step_limits(p, bonds_, Bending);
    }

  private:
    Bonds& bonds_;
    BondSchedule schedule_;
    std::vector<TermEnergy> partial_;
};

}  // namespace

template <bool Bending, bool Damping>
void accumulate_bond_forces_team(const Particles& p, Bonds& bonds, const BondSchedule& schedule,
                                 std::vector<TermEnergy>& partial, ForceTorque& ft,
                                 const Team& team) {
    const std::size_t n = bonds.size();
    // A chunk's bonds write spheres of other threads too: the colours run one after the other.
    for (const std::vector<std::uint32_t>& chunks : schedule.colours) {
        const auto [first, last] = team_blocks(chunks.size(), team.index, team.size);
        for (std::size_t k = first; k < last; ++k) {
            const std::size_t c = chunks[k];
            const std::size_t begin = c * BondSchedule::chunk_size;
            partial[c] = bond_chunk<Bending, Damping>(
                p, bonds, ft, begin, std::min(n, begin + BondSchedule::chunk_size));
        }
        team.barrier();
    }
}

template <bool Bending, bool Damping>
TermEnergy accumulate_bond_forces(const Particles& p, Bonds& bonds, const BondSchedule& schedule,
                                  std::vector<TermEnergy>& partial, ForceTorque& ft) {
    partial.resize(schedule.chunks);
    run_team(bonds.size(), [&](const Team& team) {
        accumulate_bond_forces_team<Bending, Damping>(p, bonds, schedule, partial, ft, team);
    });
    return chunk_total(partial);
}

template <bool Bending, bool Damping>
TermEnergy accumulate_bond_forces(const Particles& p, Bonds& bonds, ForceTorque& ft) {
    std::vector<TermEnergy> partial;
    return accumulate_bond_forces<Bending, Damping>(p, bonds, BondSchedule::of(bonds), partial, ft);
}

template TermEnergy accumulate_bond_forces<false, false>(const Particles&, Bonds&, ForceTorque&);
template TermEnergy accumulate_bond_forces<false, true>(const Particles&, Bonds&, ForceTorque&);
template TermEnergy accumulate_bond_forces<true, false>(const Particles&, Bonds&, ForceTorque&);
template TermEnergy accumulate_bond_forces<true, true>(const Particles&, Bonds&, ForceTorque&);

std::unique_ptr<ForceTerm> make_bond_term(Bonds& bonds, bool bending, bool damping) {
    if (bending && damping) return std::make_unique<CohesionFiberBondTerm<true, true>>(bonds);
    if (bending) return std::make_unique<CohesionFiberBondTerm<true, false>>(bonds);
    if (damping) return std::make_unique<CohesionFiberBondTerm<false, true>>(bonds);
    return std::make_unique<CohesionFiberBondTerm<false, false>>(bonds);
}

BondObservables observe_bonds(const Particles& p, const Bonds& bonds, bool bending) {
    BondObservables o;
    // Exactly sized: these arrays exist during an output step, on top of the whole state.
    const std::size_t n = bonds.size() - bonds.broken;
    for (auto* v : {&o.normal_force, &o.shear_force, &o.bending_moment, &o.twist_moment, &o.strain,
                    &o.energy})
        v->reserve(n);
    o.bond.reserve(n);
    for (std::size_t b = 0; b < bonds.size(); ++b) {
        if (!bonds.intact[b]) continue;
        const BondEnds e = gather(p, bonds.i[b], bonds.j[b]);
        const BondResult r = bending ? evaluate<true, true>(bonds.coeff(b), bonds.rest(b), e)
                                     : evaluate<false, true>(bonds.coeff(b), bonds.rest(b), e);
        o.bond.push_back(static_cast<std::int32_t>(b));
        o.normal_force.push_back(r.normal_force);
        o.shear_force.push_back(r.shear_force);
        o.bending_moment.push_back(r.bending_moment);
        o.twist_moment.push_back(r.twist_moment);
        o.strain.push_back(r.strain);
        o.energy.push_back(r.energy);
    }
    return o;
}

}  // namespace fiberdem
