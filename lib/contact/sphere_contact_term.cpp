#include "lib/contact/sphere_contact_term.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>
#include <utility>

#include "lib/contact/hertz_time_step.hpp"
#include "lib/contact/sphere_pair.hpp"
#include "lib/cpu_dispatch.hpp"
#include "lib/parallel.hpp"
#include "lib/simd/lanes.hpp"

namespace fiberdem {

SphereContactTerm::Partial& SphereContactTerm::Partial::operator+=(const Partial& o) {
    energy += o.energy;
    contacts += o.contacts;
    max_overlap = std::max(max_overlap, o.max_overlap);
    return *this;
}

SphereContactTerm::SphereContactTerm(std::vector<ContactMaterial> materials, const Bonds* bonds,
                                     double skin, double v_impact)
    : materials_(std::move(materials)),
      pairs_(materials_),
      bonds_(bonds),
      v_impact_(v_impact),
      list_(skin) {
    assert(skin > 0.0);
}

std::string SphereContactTerm::describe() const {
    std::ostringstream s;
    s << "Verlet list (skin " << list_.skin() << " m, cell list), tangential history, Coulomb "
      << "friction" << (bonds_ != nullptr && bonds_->size() > 0 ? ", bonded pairs excluded" : "");
    return s.str();
}

void SphereContactTerm::rebuild(const Particles& p) {
    list_.build(p, bonded_exclusions(bonds_, p.size()));
    std::swap(history_, old_history_);
    list_.carry_over(old_history_, history_, Vec3(Vec3::Zero()));
    // The previous list is needed only for the carry-over: give its memory back (28 bytes per
    // pair) rather than hold two lists between rebuilds.
    old_history_ = std::vector<Vec3>();  // not `= {}`, which keeps the capacity
    list_.release_previous();
    // The row of every pair, so that the contact loop runs over the pairs in one flat loop: the
    // rows hold about one pair each, and a loop per row mispredicts its end most times.
    // A new vector: one sized to the new list, not the largest list so far.
    const std::vector<std::int32_t>& row_start = list_.row_start();
    std::vector<std::int32_t> row_of(list_.pair_count());
    for (std::size_t i = 0; i + 1 < row_start.size(); ++i)
        std::fill(row_of.begin() + row_start[i], row_of.begin() + row_start[i + 1],
                  static_cast<std::int32_t>(i));
    row_of_ = std::move(row_of);
    // Not yet known to the bound: the first watched drift measures it (the stored positions
    // are rounded, so it is not zero).
    reach_.assign(block_count(p.size()), std::numeric_limits<double>::infinity());
    allowed_ = std::sqrt(list_.allowed2());
    broken_at_build_ = bonds_ != nullptr ? bonds_->broken : 0;
}

namespace {

/// What the contact rows read and write besides the spheres.
struct ContactRows {
    const std::int32_t* row_start;
    const std::int32_t* row_of;  ///< the row (sphere i) of every pair
    const std::int32_t* partner;
    const HertzMindlinPairTable* pairs;
    Vec3* history;
};

/// A listed pair found touching: list index k, spheres i < j, and the centre difference d =
/// x_i - x_j with its square, as the scan computed them (the kernel must see the same overlap).
struct Touching {
    std::int32_t k, i, j;
    Vec3 d;
    double dist2;
};

/// What a touching pair gives its two spheres, and its energy bookkeeping.
struct PairOutcome {
    Vec3 force_on_i, torque_on_i, torque_on_j;
    double energy, dissipation, delta;
};

/// Sphere index_of(l) in lane l.
template <class L, class Index>
[[gnu::always_inline]] inline SphereOf<L> sphere_in_lanes(const Particles& p, Index index_of) {
    return SphereOf<L>{lanes3<L>([&](int l) { return p.velocity[index_of(l)]; }),
                       lanes3<L>([&](int l) { return p.angular_velocity[index_of(l)]; }),
                       lanes<L>([&](int l) { return p.radius[index_of(l)]; }),
                       lanes<L>([&](int l) { return p.mass[index_of(l)]; }),
                       lanes<L>([&](int l) { return p.fixed[index_of(l)] ? 1.0 : 0.0; })};
}

/// The pairs t[0 .. count) (count <= L::width) in the lanes of L: lane l is pair t[l]; lanes
/// past count repeat pair 0 and are dropped. Advances the pairs' histories in c.history.
template <class L>
[[gnu::always_inline]] inline void touching_in_lanes(const Particles& p, const ContactRows& c,
                                                     double dt, const Touching* t, int count,
                                                     PairOutcome* out) {
    using V = Eigen::Matrix<L, 3, 1>;
    auto pair = [&](int l) -> const Touching& { return t[l < count ? l : 0]; };
    auto coeff = [&](int l) -> const HertzMindlinPair& {
        return (*c.pairs)(p.material[pair(l).i], p.material[pair(l).j]);
    };
    const struct {
        L Y_star, G_star, beta, mu, k_c;
    } material_pair{lanes<L>([&](int l) { return coeff(l).Y_star; }),
                    lanes<L>([&](int l) { return coeff(l).G_star; }),
                    lanes<L>([&](int l) { return coeff(l).beta; }),
                    lanes<L>([&](int l) { return coeff(l).mu; }),
                    lanes<L>([&](int l) { return coeff(l).k_c; })};
    V xi = lanes3<L>([&](int l) { return c.history[pair(l).k]; });
    const SpherePairResultOf<L> r =
        sphere_pair<L>(material_pair, sphere_in_lanes<L>(p, [&](int l) { return pair(l).i; }),
                       sphere_in_lanes<L>(p, [&](int l) { return pair(l).j; }),
                       lanes3<L>([&](int l) { return pair(l).d; }),
                       lanes<L>([&](int l) { return pair(l).dist2; }), xi, dt);
    for (int l = 0; l < count; ++l) {
        c.history[t[l].k] = lane(xi, l);
        out[l] = {lane(r.force_on_i, l), lane(r.torque_on_i, l), lane(r.torque_on_j, l),
                  r.energy[l],           r.dissipation[l],       r.delta[l]};
    }
}

/// Rows [begin, end): every listed pair (i, j > i) of these rows, last pair first (rows
/// descending, partners descending within a row). The pairs found touching are evaluated
/// L::width at a time (touching_in_lanes), then added in that order: i's force and torque go
/// into ft once its row is done; j's go straight into ft when j < own_end (j belongs to this
/// range), else onto `deferred` (in the order made: descending i).
///
/// Sphere j thus receives, after the earlier terms: its own row's sum, then one term per pair
/// (i < j, j) in descending i, whatever the split into ranges (compute() adds the deferred
/// terms after the direct ones, in descending i too): the same additions in the same order, so
/// that every thread count gives the same bits. Every pair takes the same lanes'
/// arithmetic, whichever lane it falls in. The energy is summed in the loop's order.
template <class L>
[[gnu::always_inline]] inline SphereContactTerm::Partial contact_rows_of(
    const Particles& p, ForceTorque& ft, const ContactRows& c, double dt, std::size_t begin,
    std::size_t end, std::size_t own_end, std::vector<SphereContactTerm::Deferred>& deferred) {
    constexpr int W = L::width;
    SphereContactTerm::Partial part;
    Touching found[W];
    int count = 0;
    // The row whose sum is being formed; it goes into ft when the next row's first pair comes.
    std::size_t row = end;
    Vec3 force_row = Vec3::Zero(), torque_row = Vec3::Zero();
    auto end_row = [&]() {
        if (row == end) return;
        ft.force[row] += force_row;
        ft.torque[row] += torque_row;
    };
    auto add_found = [&]() {
        PairOutcome out[W];
        touching_in_lanes<L>(p, c, dt, found, count, out);
        for (int l = 0; l < count; ++l) {
            const auto i = static_cast<std::size_t>(found[l].i);
            if (i != row) {
                end_row();
                row = i;
                force_row = torque_row = Vec3::Zero();
            }
            const PairOutcome& o = out[l];
            force_row += o.force_on_i;
            torque_row += o.torque_on_i;
            const auto j = static_cast<std::size_t>(found[l].j);
            if (j < own_end) [[likely]] {
                ft.force[j] -= o.force_on_i;
                ft.torque[j] += o.torque_on_j;
            } else {
                deferred.push_back({found[l].j, -o.force_on_i, o.torque_on_j});
            }
            part.energy.potential += o.energy;
            part.energy.dissipation += o.dissipation;
            ++part.contacts;
            part.max_overlap = std::max(part.max_overlap, o.delta);
        }
        count = 0;
    };
    // The pairs of the rows in one loop, last pair first: rows descending, partners descending
    // within a row. A pair apart only zeroes a history left from its last contact; a pair in
    // contact is kept for the lanes, without a branch on which of the two it is (one pair in
    // ten touches: a branch would mispredict at every one).
    const Vec3* __restrict x = p.position.data();
    const double* __restrict radius = p.radius.data();
    const std::int32_t* __restrict row_of = c.row_of;
    const std::int32_t* __restrict partner = c.partner;
    Vec3* history = c.history;  // not __restrict: touching_in_lanes writes it too
    for (std::int32_t k = c.row_start[end]; k-- > c.row_start[begin];) {
        const std::int32_t i = row_of[k], j = partner[k];
        const Vec3 d = x[i] - x[j];  // from j to i
        const double r_sum = radius[i] + radius[j];
        const double dist2 = d.squaredNorm();
        const bool touching = dist2 < r_sum * r_sum;
        Vec3& xi = history[k];
        // The contact opened: its history is gone. Most listed pairs are apart and their
        // history zero already: a store would dirty its cache line for nothing.
        if (!touching && ((xi.x() != 0.0) | (xi.y() != 0.0) | (xi.z() != 0.0))) xi.setZero();
        found[count] = {k, i, j, d, dist2};
        count += touching ? 1 : 0;
        if (count == W) add_found();
    }
    if (count > 0) add_found();
    end_row();
    return part;
}

/// The rows in the lanes this CPU runs fastest (in_fastest_lanes).
SphereContactTerm::Partial contact_rows(const Particles& p, ForceTorque& ft, const ContactRows& c,
                                        double dt, std::size_t begin, std::size_t end,
                                        std::size_t own_end,
                                        std::vector<SphereContactTerm::Deferred>& deferred) {
    return in_fastest_lanes([&]<class L>() FIBERDEM_LANES_LOOP {
        return contact_rows_of<L>(p, ft, c, dt, begin, end, own_end, deferred);
    });
}

}  // namespace

void SphereContactTerm::timed_rebuild(const Particles& p) {
    const auto t0 = std::chrono::steady_clock::now();
    rebuild(p);
    rebuild_seconds_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool SphereContactTerm::bonds_changed() const {
    // A counter, not a scan of the bonds: this runs every step.
    return bonds_ != nullptr && bonds_->broken != broken_at_build_;
}

bool SphereContactTerm::list_stale(const Particles& p, const StepContext& ctx) {
    const std::size_t blocks = block_count(p.size());
    if (ctx.moved == nullptr || ctx.moved->size() != blocks || !list_.fits(p) ||
        reach_.size() != blocks) {
        // Spheres moved without a known drift have left the bounds behind: measure them again.
        std::fill(reach_.begin(), reach_.end(), std::numeric_limits<double>::infinity());
        return list_.stale(p);
    }
    // A bound on each block's largest distance from the build: the last one measured plus every
    // drift's largest step since (and their rounding). The pass that measures it (a distance per
    // sphere, where the positions at the build come from memory) runs only on the blocks whose
    // bound reaches the allowance: it decides as a pass over every sphere would, at the same
    // steps.
    bool measure = false;
    measure_.assign(blocks, 0);
    for (std::size_t b = 0; b < blocks; ++b) {
        double& reach = reach_[b];
        reach += (1.0 + 1e-9) * (*ctx.moved)[b] + list_.position_rounding();
        if (reach >= (1.0 - 1e-9) * allowed_) {
            measure_[b] = 1;
            measure = true;
        }
    }
    if (!measure) return false;
    parallel_blocks(p.size(), [&](std::size_t begin, std::size_t end) {
        const std::size_t b = begin / parallel_block;
        if (!measure_[b]) return;
        const double far2 = list_.farthest2(p, begin, end);
        measure_[b] = far2 > list_.allowed2() ? 2 : 0;
        reach_[b] = (1.0 + 1e-9) * std::sqrt(far2);
    });
    return std::find(measure_.begin(), measure_.end(), 2) != measure_.end();
}

TermEnergy SphereContactTerm::compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) {
    // Both tests run: the bounds must follow every drift.
    const bool stale = list_stale(p, ctx);
    if (bonds_changed() || stale) timed_rebuild(p);
    const std::size_t n = p.size();
    partial_.resize((n + rows_per_block - 1) / rows_per_block);
    deferred_.resize(range_count(n));
    const ContactRows rows{list_.row_start().data(), row_of_.data(), list_.partner().data(),
                           &pairs_, history_.data()};
    // Each range takes the rows of its own spheres, in blocks, last block first; pairs reaching
    // into a later range leave the partner's force for that range. Ranges are whole blocks of
    // parallel_block spheres, so that no block of rows straddles two. The blocks' partial sums
    // are added in block order.
    static_assert(parallel_block % rows_per_block == 0);
    parallel_ranges(n, [&](const Range& r) {
        std::vector<Deferred>& out = deferred_[r.index];
        out.clear();
        for (std::size_t b = (r.end + rows_per_block - 1) / rows_per_block;
             b-- > r.begin / rows_per_block;) {
            const std::size_t begin = b * rows_per_block;
            partial_[b] = contact_rows(p, ft, rows, ctx.dt, begin,
                                       std::min(r.end, begin + rows_per_block), r.end, out);
        }
    });
    if (deferred_.size() > 1)
        parallel_ranges(n, [&](const Range& r) {
            // What earlier ranges left for this one, in descending i: the latest range first.
            for (std::size_t u = r.index; u-- > 0;)
                for (const Deferred& d : deferred_[u]) {
                    const auto j = static_cast<std::size_t>(d.sphere);
                    if (j < r.begin || j >= r.end) continue;
                    ft.force[j] += d.force;
                    ft.torque[j] += d.torque;
                }
        });
    SphereContactTerm::Partial sum;
    for (const SphereContactTerm::Partial& x : partial_) sum += x;
    contacts_ = sum.contacts;
    max_overlap_ = sum.max_overlap;
    return sum.energy;
}

void SphereContactTerm::export_state(StateArchive& out, const std::string& prefix) const {
    list_.export_state(out, prefix + "list.");
    out.put(prefix + "history", history_);
    out.put_value<std::uint64_t>(prefix + "broken_at_build", broken_at_build_);
}

void SphereContactTerm::import_state(const StateArchive& in, const std::string& prefix) {
    list_.import_state(in, prefix + "list.");
    history_ = in.get<Vec3>(prefix + "history", list_.pair_count());
    old_history_ = std::vector<Vec3>();
    broken_at_build_ = in.get_value<std::uint64_t>(prefix + "broken_at_build");
    // What rebuild() derives from the list; the bounds are measured anew.
    const std::vector<std::int32_t>& row_start = list_.row_start();
    row_of_.assign(list_.pair_count(), 0);
    for (std::size_t i = 0; i + 1 < row_start.size(); ++i)
        std::fill(row_of_.begin() + row_start[i], row_of_.begin() + row_start[i + 1],
                  static_cast<std::int32_t>(i));
    reach_.assign(block_count(row_start.size() - 1), std::numeric_limits<double>::infinity());
    allowed_ = std::sqrt(list_.allowed2());
}

std::vector<TimeStepLimit> SphereContactTerm::time_step_limits(const Particles& p) const {
    // Every pair of distinct sphere kinds (material, radius, mass) that can meet.
    std::vector<std::tuple<std::int32_t, double, double>> kinds;
    for (std::size_t i = 0; i < p.size(); ++i)
        kinds.emplace_back(p.material[i], p.radius[i], p.mass[i]);
    std::sort(kinds.begin(), kinds.end());
    kinds.erase(std::unique(kinds.begin(), kinds.end()), kinds.end());
    if (kinds.size() > 64) {
        // Many kinds: per material the smallest radius and mass bound the limits from below.
        std::vector<std::tuple<std::int32_t, double, double>> worst;
        for (const auto& [mat, r, m] : kinds) {
            if (worst.empty() || std::get<0>(worst.back()) != mat) {
                worst.emplace_back(mat, r, m);
            } else {
                std::get<1>(worst.back()) = std::min(std::get<1>(worst.back()), r);
                std::get<2>(worst.back()) = std::min(std::get<2>(worst.back()), m);
            }
        }
        kinds = worst;
    }
    std::vector<TimeStepLimit> best;
    for (std::size_t a = 0; a < kinds.size(); ++a)
        for (std::size_t b = a; b < kinds.size(); ++b) {
            const auto& [mat_a, r_a, m_a] = kinds[a];
            const auto& [mat_b, r_b, m_b] = kinds[b];
            const auto c = HertzMindlinCoefficients::from(pairs_(mat_a, mat_b), r_a, r_b, m_a, m_b);
            keep_smallest(best, hertz_time_step_limits(name(), c, v_impact_));
        }
    return best;
}

}  // namespace fiberdem
