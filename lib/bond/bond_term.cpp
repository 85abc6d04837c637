#include "lib/bond/bond_term.hpp"

#include <algorithm>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "lib/bond/bond_lanes.hpp"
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

/// The spheres [first, first + count) of one range: the only ones whose forces it adds.
struct OwnSpheres {
    std::uint32_t first = 0, count = 0;
    bool holds(std::int32_t sphere) const {
        return static_cast<std::uint32_t>(sphere) - first < count;  // unsigned: one compare
    }
};

/// One bond's result, as far as it concerns the range's own spheres: their forces and
/// torques; the energy and a break when the lower sphere is its own (the bond's owner).
class BondSink {
  public:
    BondSink(const Particles& p, const Bonds& bonds, bool bending, ForceTorque& ft, OwnSpheres own,
             BondPartials& out, std::size_t range)
        : p_(p),
          bonds_(bonds),
          bending_(bending),
          ft_(ft),
          own_(own),
          out_(out),
          broken_(out.broken[range]),
          yielded_(out.yielded[range]),
          scalar_out_(out.scalar[range]) {}
    BondSink(const BondSink&) = delete;
    ~BondSink() {
        store();
        scalar_out_ += scalar_;
    }

    [[gnu::always_inline]] void add(std::size_t b, const Vec3& force_on_j, const Vec3& torque_on_i,
                                    const Vec3& torque_on_j, double energy, double dissipation) {
        const std::int32_t i = bonds_.i[b], j = bonds_.j[b];
        if (own_.holds(i)) {
            ft_.force[i] -= force_on_j;
            ft_.torque[i] += torque_on_i;
        }
        if (own_.holds(j)) {
            ft_.force[j] += force_on_j;
            ft_.torque[j] += torque_on_j;
        }
        const std::int32_t lo = i < j ? i : j;
        if (!own_.holds(lo)) return;
        TermEnergy& sum = block_sum(lo);
        sum.potential += energy;
        sum.dissipation += dissipation;
    }
    void count_scalar() { ++scalar_; }
    /// A bond that breaks (beyond s_max, or by its strength): marked after the loop, and the
    /// energy it held booked as released (rare: the scalar kernel, whatever the lanes). Verlet's
    /// half kicks applied its force up to the middle of the step that ends here: it held the
    /// mean of its energy in this state and in the last one (x - v dt, turned back by omega dt),
    /// to O(dt^2).
    void breaks(std::size_t b, BreakCause cause) {
        const std::int32_t lo = std::min(bonds_.i[b], bonds_.j[b]);
        if (!own_.holds(lo)) return;
        BondCoefficients c = bonds_.coeff(b);
        c.s_max = std::numeric_limits<double>::infinity();
        const BondEnds now = gather(p_, bonds_.i[b], bonds_.j[b]);
        BondEnds last = now;
        const double dt = out_.dt;
        last.x_i -= dt * now.v_i;
        last.x_j -= dt * now.v_j;
        last.q_i = quat_from_rotation_vector(-dt * now.omega_i) * now.q_i;
        last.q_j = quat_from_rotation_vector(-dt * now.omega_j) * now.q_j;
        const auto energy = [&](const BondEnds& e) {
            return bending_ ? evaluate<true, false, false>(c, bonds_.rest(b), e).energy
                            : evaluate<false, false, false>(c, bonds_.rest(b), e).energy;
        };
        const double released = 0.5 * (energy(now) + energy(last));
        block_sum(lo).released += released;
        const double f_i = bonds_.rest(b).f_i;
        broken_.push_back(BondBreak{out_.time, static_cast<std::uint32_t>(b), cause,
                                    now.x_i + f_i * (now.x_j - now.x_i), released});
    }

    /// A plastic bond that yielded in this evaluation: its new rest rotation (set after the
    /// loop) and the work of the flow.
    void yields(std::size_t b, const Quat& q_rel0, double work) {
        const std::int32_t lo = std::min(bonds_.i[b], bonds_.j[b]);
        if (!own_.holds(lo)) return;
        yielded_.emplace_back(static_cast<std::uint32_t>(b), q_rel0);
        block_sum(lo).plastic += work;
    }

  private:
    /// The running sum of the block of sphere `lo`: it stays in a register while the block's
    /// bonds follow one another, the same sum, bond by bond in bond order, as adding into
    /// out.energy each time.
    TermEnergy& block_sum(std::int32_t lo) {
        const std::size_t k = static_cast<std::size_t>(lo) / parallel_block;
        if (k != block_) {
            store();
            block_ = k;
            sum_ = out_.energy[k];
        }
        return sum_;
    }
    void store() {
        if (block_ != none) out_.energy[block_] = sum_;
    }
    static constexpr std::size_t none = ~std::size_t{0};
    const Particles& p_;
    const Bonds& bonds_;
    bool bending_;
    ForceTorque& ft_;
    OwnSpheres own_;
    BondPartials& out_;
    std::vector<BondBreak>& broken_;
    std::vector<std::pair<std::uint32_t, Quat>>& yielded_;
    std::uint64_t& scalar_out_;
    std::size_t block_ = none;
    TermEnergy sum_;
    std::uint64_t scalar_ = 0;
};

/// The groups [g_begin, g_end) of BondSchedule::group bonds, in order, each as runs of L::width
/// bonds. Every run of L::width bonds is evaluated in L (one SIMD instruction per run's
/// operation), whatever the bonds' rest lengths, shapes and coefficient sets, and a lane whose
/// bond is broken is dropped; only the last bonds.size() % L::width bonds take the scalar kernel.
/// Which, depends on the bond's index only, so that every thread that evaluates a bond gets the
/// same bits. The results go bond by bond, in bond order, to the sink. Bonds are only read: one
/// that breaks is reported to the sink and marked after the loop (BondPartials::apply_breaks).
template <bool Bending, bool Damping, bool Strength, bool Plastic, class L>
[[gnu::always_inline]] inline void bond_groups_of(const Particles& p, const Bonds& bonds,
                                                  std::size_t g_begin, std::size_t g_end,
                                                  BondSink& sink) {
    // Strength: whether the elastic loads of bond b reach its strengths, and how.
    auto too_strong = [&](std::size_t b, double tension, double shear, double bending,
                          double twist) {
        if constexpr (Strength) {
            const int cause = strength_break(bonds.coeff(b), tension, shear, bending, twist);
            if (cause >= 0) sink.breaks(b, static_cast<BreakCause>(cause));
            return cause >= 0;
        } else {
            return false;
        }
    };
    auto one = [&](std::size_t b) {
        if (!bonds.intact[b]) return;
        sink.count_scalar();
        const BondResult r = evaluate<Bending, Damping, false, double, Strength, Plastic>(
            bonds.coeff(b), bonds.rest(b), gather(p, bonds.i[b], bonds.j[b]));
        if (r.broken) return sink.breaks(b, BreakCause::stretch);
        if (too_strong(b, r.tension, r.shear, r.bending, r.twist)) return;
        sink.add(b, r.force_on_j, r.torque_on_i, r.torque_on_j, r.energy, r.dissipation);
        if constexpr (Plastic)
            if (r.plastic > 0.0) sink.yields(b, r.q_rel0, r.plastic);
    };
    constexpr std::size_t W = L::width;
    static_assert(BondSchedule::group % W == 0);
    const std::size_t n = bonds.size();
    for (std::size_t b = g_begin * BondSchedule::group; b < g_end * BondSchedule::group; b += W) {
        if (b + W > n) {
            for (std::size_t k = b; k < n; ++k) one(k);
            continue;
        }
        bool one_kind = true;
        for (std::size_t k = 1; k < W; ++k) one_kind &= bonds.kind[b + k] == bonds.kind[b];
        const BondRestOf<L> rest = rest_in_lanes<L, Plastic>(bonds, b);
        BondYieldOf<L> yield{};
        if constexpr (Plastic)
            yield = {lanes<L>([&](int k) { return bonds.coeff(b + std::size_t(k)).M_p; }),
                     lanes<L>([&](int k) { return bonds.coeff(b + std::size_t(k)).T_p; })};
        const BondResultOf<L> r = evaluate<Bending, Damping, false, L, Strength, Plastic>(
            scales_in_lanes<L>(bonds, b, one_kind).at(rest.s_0), 0.0, rest,
            ends_in_lanes<L>(p, bonds, b), &yield);
        for (std::size_t k = 0; k < W; ++k) {
            if (!bonds.intact[b + k]) continue;
            const int lane_k = static_cast<int>(k);
            if (r.length[lane_k] > bonds.coeff(b + k).s_max) {
                sink.breaks(b + k, BreakCause::stretch);
                continue;
            }
            if (too_strong(b + k, r.tension[lane_k], r.shear[lane_k], r.bending[lane_k],
                           r.twist[lane_k]))
                continue;
            sink.add(b + k, lane(r.force_on_j, lane_k), lane(r.torque_on_i, lane_k),
                     lane(r.torque_on_j, lane_k), r.energy[lane_k], r.dissipation[lane_k]);
            if constexpr (Plastic)
                if (r.plastic[lane_k] > 0.0)
                    sink.yields(b + k,
                                Quat(r.q_rel0.w()[lane_k], r.q_rel0.x()[lane_k],
                                     r.q_rel0.y()[lane_k], r.q_rel0.z()[lane_k]),
                                r.plastic[lane_k]);
        }
    }
}

/// The groups [g_begin, g_end) in the lanes this CPU runs fastest (in_fastest_lanes).
template <bool Bending, bool Damping, bool Strength, bool Plastic>
void bond_groups(const Particles& p, const Bonds& bonds, std::size_t g_begin, std::size_t g_end,
                 BondSink& sink) {
    in_fastest_lanes([&]<class L>() FIBERDEM_LANES_LOOP {
        bond_groups_of<Bending, Damping, Strength, Plastic, L>(p, bonds, g_begin, g_end, sink);
    });
}

template <bool Bending, bool Damping, bool Strength, bool Plastic>
class CohesionFiberBondTerm final : public ForceTerm, public TermState {
  public:
    explicit CohesionFiberBondTerm(Bonds& bonds) : bonds_(bonds) {
        if constexpr (Plastic) bonds_.make_plastic();
    }

    std::string name() const override { return "cohesion fiber bonds"; }
    bool centre_of_mass_neutral() const override { return true; }

    std::string describe() const override {
        std::ostringstream s;
        s << bonds_.size() << " bonds: normal + shear" << (Bending ? " + bending + twist" : "")
          << (Damping ? ", damped" : ", undamped")
          << (Strength ? ", breaking at their tensile and shear strengths" : "")
          << (Plastic ? ", plastic in bending and twist" : "");
        return s.str();
    }

    /// The schedule is made once per split and kept: the bonds never change their spheres.
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override {
        const std::size_t ranges = range_count(p.size());
        if (!schedule_.fits(p.size(), ranges))
            schedule_ = BondSchedule::of(bonds_, p.size(), ranges);
        partials_.prepare(p.size(), ranges);
        partials_.dt = ctx.dt;
        partials_.time = ctx.time;
        parallel_ranges(p.size(), [&](const Range& r) {
            accumulate_bond_forces_range<Bending, Damping, Strength, Plastic>(p, bonds_, schedule_,
                                                                              partials_, ft, r);
        });
        partials_.apply_breaks(bonds_);
        return partials_.energy.total();
    }

    std::vector<TimeStepLimit> time_step_limits(const Particles& p) const override {
        return bond_time_step_limits(p, bonds_, Bending);
    }

    // The intact flags and the count of breaks (by cause, with strengths); the rest states never
    // change in a run.
    TermState* state() override { return this; }
    void export_state(StateArchive& out, const std::string& prefix) const override {
        out.put(prefix + "intact", bonds_.intact);
        out.put_value<std::uint64_t>(prefix + "broken", bonds_.broken);
        if constexpr (Strength)
            out.put(prefix + "broken_by_cause",
                    std::vector<std::uint64_t>(bonds_.broken_by.begin(), bonds_.broken_by.end()));
        if constexpr (Plastic) out.put(prefix + "rest_rotation", bonds_.q_rel);
    }
    void import_state(const StateArchive& in, const std::string& prefix) override {
        bonds_.intact = in.get<std::uint8_t>(prefix + "intact", bonds_.size());
        bonds_.broken = in.get_value<std::uint64_t>(prefix + "broken");
        if (bonds_.broken != bonds_.size() - bonds_.count_intact())
            throw StateError("state array \"" + prefix + "broken\" does not count the bonds " +
                             "that \"" + prefix + "intact\" marks broken");
        bonds_.broken_by = {};
        if constexpr (Strength) {
            const auto by = in.get<std::uint64_t>(prefix + "broken_by_cause", break_causes);
            std::copy(by.begin(), by.end(), bonds_.broken_by.begin());
        } else {
            bonds_.broken_by[static_cast<int>(BreakCause::stretch)] = bonds_.broken;
        }
        if constexpr (Plastic) bonds_.q_rel = in.get<Quat>(prefix + "rest_rotation", bonds_.size());
        bonds_.breaks.clear();  // those of the evaluation before the import
    }

  private:
    Bonds& bonds_;
    BondSchedule schedule_;
    BondPartials partials_;
};

}  // namespace

void BondPartials::prepare(std::size_t spheres, std::size_t ranges) {
    energy.reset(spheres);
    broken.resize(std::max<std::size_t>(ranges, 1));
    for (auto& b : broken) b.clear();
    yielded.resize(broken.size());
    for (auto& y : yielded) y.clear();
    scalar.assign(broken.size(), 0);
}

void BondPartials::apply_breaks(Bonds& bonds) {
    for (auto& list : broken) {
        for (const BondBreak& b : list) {
            bonds.mark_broken(b.bond);
            ++bonds.broken_by[static_cast<int>(b.cause)];
            bonds.breaks.push_back(b);
        }
        list.clear();
    }
    for (auto& list : yielded) {
        for (const auto& [b, q] : list) bonds.q_rel[b] = q;
        list.clear();
    }
    for (std::uint64_t& n : scalar) {
        bonds.scalar_evaluations += n;
        n = 0;
    }
}

template <bool Bending, bool Damping, bool Strength, bool Plastic>
void accumulate_bond_forces_range(const Particles& p, const Bonds& bonds,
                                  const BondSchedule& schedule, BondPartials& out, ForceTorque& ft,
                                  const Range& range) {
    BondSink sink(p, bonds, Bending, ft,
                  OwnSpheres{static_cast<std::uint32_t>(range.begin),
                             static_cast<std::uint32_t>(range.end - range.begin)},
                  out, range.index);
    for (const auto& [g_begin, g_end] : schedule.runs[range.index])
        bond_groups<Bending, Damping, Strength, Plastic>(p, bonds, g_begin, g_end, sink);
}

template <bool Bending, bool Damping, bool Strength, bool Plastic>
TermEnergy accumulate_bond_forces(const Particles& p, Bonds& bonds, ForceTorque& ft, double time) {
    const std::size_t ranges = range_count(p.size());
    const BondSchedule schedule = BondSchedule::of(bonds, p.size(), ranges);
    BondPartials out;
    out.prepare(p.size(), ranges);
    out.time = time;
    parallel_ranges(p.size(), [&](const Range& r) {
        accumulate_bond_forces_range<Bending, Damping, Strength, Plastic>(p, bonds, schedule, out,
                                                                          ft, r);
    });
    out.apply_breaks(bonds);
    return out.energy.total();
}

#define FIBERDEM_BOND_VARIANT(B, D, S, P)                                                          \
    template TermEnergy accumulate_bond_forces<B, D, S, P>(const Particles&, Bonds&, ForceTorque&, \
                                                           double);
FIBERDEM_BOND_VARIANT(false, false, false, false)
FIBERDEM_BOND_VARIANT(false, true, false, false)
FIBERDEM_BOND_VARIANT(true, false, false, false)
FIBERDEM_BOND_VARIANT(true, true, false, false)
FIBERDEM_BOND_VARIANT(false, false, true, false)
FIBERDEM_BOND_VARIANT(false, true, true, false)
FIBERDEM_BOND_VARIANT(true, false, true, false)
FIBERDEM_BOND_VARIANT(true, true, true, false)
FIBERDEM_BOND_VARIANT(true, false, false, true)
FIBERDEM_BOND_VARIANT(true, true, false, true)
FIBERDEM_BOND_VARIANT(true, false, true, true)
FIBERDEM_BOND_VARIANT(true, true, true, true)
#undef FIBERDEM_BOND_VARIANT

int bond_lane_width() {
    return in_fastest_lanes([]<class L>() FIBERDEM_LANES_LOOP { return L::width; });
}

namespace {

template <bool Strength>
std::unique_ptr<ForceTerm> bond_term_of(Bonds& bonds, bool bending, bool damping, bool plastic) {
    using std::make_unique;
    if (plastic && damping)
        return make_unique<CohesionFiberBondTerm<true, true, Strength, true>>(bonds);
    if (plastic) return make_unique<CohesionFiberBondTerm<true, false, Strength, true>>(bonds);
    if (bending && damping)
        return make_unique<CohesionFiberBondTerm<true, true, Strength, false>>(bonds);
    if (bending) return make_unique<CohesionFiberBondTerm<true, false, Strength, false>>(bonds);
    if (damping) return make_unique<CohesionFiberBondTerm<false, true, Strength, false>>(bonds);
    return make_unique<CohesionFiberBondTerm<false, false, Strength, false>>(bonds);
}

}  // namespace

std::unique_ptr<ForceTerm> make_bond_term(Bonds& bonds, bool bending, bool damping, bool strength,
                                          bool plastic) {
    if (plastic && !bending)
        throw std::invalid_argument("plastic bonds need bending and twisting resistance");
    return strength ? bond_term_of<true>(bonds, bending, damping, plastic)
                    : bond_term_of<false>(bonds, bending, damping, plastic);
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
