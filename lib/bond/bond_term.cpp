#include "lib/bond/bond_term.hpp"

#include <sstream>

namespace fiberdem {

namespace {

BondEnds gather(const Particles& p, std::int32_t i, std::int32_t j) {
    return BondEnds{p.position[i],    p.position[j],         p.velocity[i],
                    p.velocity[j],    p.angular_velocity[i], p.angular_velocity[j],
                    p.orientation[i], p.orientation[j]};
}

template <bool Bending, bool Damping>
class CohesionFiberBondTerm final : public ForceTerm {
  public:
    explicit CohesionFiberBondTerm(Bonds& bonds) : bonds_(bonds) {}

    std::string name() const override { return "cohesion fiber bonds"; }

    std::string describe() const override {
        std::ostringstream s;
        s << bonds_.size() << " bonds: normal + shear" << (Bending ? " + bending + twist" : "")
          << (Damping ? ", damped" : ", undamped");
        return s.str();
    }

    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext&) override {
        return accumulate_bond_forces<Bending, Damping>(p, bonds_, ft);
    }

    std::vector<TimeStepLimit> time_step_limits(const Particles& p) const override {
        return bond_time_step_limits(p, bonds_, Bending);
    }

  private:
    Bonds& bonds_;
};

}  // namespace

template <bool Bending, bool Damping>
TermEnergy accumulate_bond_forces(const Particles& p, Bonds& bonds, ForceTorque& ft) {
    TermEnergy total;
    const std::size_t n = bonds.size();
    for (std::size_t b = 0; b < n; ++b) {
        if (!bonds.intact[b]) continue;
        const std::int32_t i = bonds.i[b];
        const std::int32_t j = bonds.j[b];
        const BondResult r =
            evaluate<Bending, Damping, false>(bonds.coeff[b], bonds.rest[b], gather(p, i, j));
        if (r.broken) {
            bonds.intact[b] = 0;
            continue;
        }
        ft.force[j] += r.force_on_j;
        ft.force[i] -= r.force_on_j;
        ft.torque[i] += r.torque_on_i;
        ft.torque[j] += r.torque_on_j;
        total.potential += r.energy;
        total.dissipation += r.dissipation;
    }
    return total;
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
    for (std::size_t b = 0; b < bonds.size(); ++b) {
        if (!bonds.intact[b]) continue;
        const BondEnds e = gather(p, bonds.i[b], bonds.j[b]);
        const BondResult r = bending ? evaluate<true, true>(bonds.coeff[b], bonds.rest[b], e)
                                     : evaluate<false, true>(bonds.coeff[b], bonds.rest[b], e);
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
