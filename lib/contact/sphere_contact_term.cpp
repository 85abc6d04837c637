#include "lib/contact/sphere_contact_term.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <sstream>
#include <tuple>

#include "lib/contact/hertz_time_step.hpp"
#include "lib/cpu_dispatch.hpp"
#include "lib/parallel.hpp"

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
    broken_at_build_ = bonds_ != nullptr ? bonds_->broken : 0;
}

namespace {

/// What the contact rows read and write besides the spheres.
struct ContactRows {
    const std::int32_t* row_start;
    const std::int32_t* partner;
    const HertzMindlinPairTable* pairs;
    Vec3* history;
};

/// Rows [begin, end), last row first: every listed pair (i, j > i) of these rows. i's force and
/// torque go into ft once its row is done; j's go straight into ft when j < own_end (j belongs
/// to this thread), else onto `deferred` (in the order made: descending i).
///
/// Sphere j thus receives, after the bonds and gravity: its own row's sum, then one term per
/// pair (i < j, j) in descending i, whatever the split into threads (compute() adds the
/// deferred terms after the direct ones, in descending i too): the same additions in the same
/// order, so that every thread count gives the same bits. The energy is summed in row order.
FIBERDEM_HOT_LOOP SphereContactTerm::Partial contact_rows(
    const Particles& p, ForceTorque& ft, const ContactRows& c, double dt, std::size_t begin,
    std::size_t end, std::size_t own_end, std::vector<SphereContactTerm::Deferred>& deferred) {
    SphereContactTerm::Partial part;
    for (std::size_t i = end; i-- > begin;) {
        const Vec3 x_i = p.position[i];
        const double r_i = p.radius[i];
        Vec3 force_i = Vec3::Zero();
        Vec3 torque_i = Vec3::Zero();
        for (std::int32_t k = c.row_start[i]; k < c.row_start[i + 1]; ++k) {
            const std::int32_t j = c.partner[k];
            const Vec3 d = x_i - p.position[j];  // from j to i
            const double r_sum = r_i + p.radius[j];
            const double dist2 = d.squaredNorm();
            if (dist2 >= r_sum * r_sum) {
                // The contact opened: its history is gone. Most listed pairs are apart and
                // their history zero already: a store would dirty its cache line for nothing.
                Vec3& xi = c.history[k];
                if (xi.x() != 0.0 || xi.y() != 0.0 || xi.z() != 0.0) xi.setZero();
                continue;
            }
            const double dist = std::sqrt(dist2);
            const double delta = r_sum - dist;
            const Vec3 n_ji = (1.0 / dist) * d;  // one division, not three
            // Both contact points at the middle of the overlap: arm_i = -(r_i - delta/2) n,
            // arm_j = +(r_j - delta/2) n, the same point seen from both centres, so that the
            // torques conserve angular momentum exactly.
            const Vec3 arm_i = -(r_i - 0.5 * delta) * n_ji;
            const Vec3 arm_j = (p.radius[j] - 0.5 * delta) * n_ji;
            const Vec3 v_rel = p.velocity[i] + p.angular_velocity[i].cross(arm_i) - p.velocity[j] -
                               p.angular_velocity[j].cross(arm_j);
            const HertzMindlinPair& pair = (*c.pairs)(p.material[i], p.material[j]);
            // R* = r_i r_j / (r_i + r_j) and m* = m_i m_j / (m_i + m_j) from one division; a
            // fixed sphere counts as infinitely heavy (two fixed spheres are never listed).
            const double m_i = p.mass[i], m_j = p.mass[j];
            const double m_sum = m_i + m_j;
            const double q = 1.0 / (r_sum * m_sum);
            double m_star = m_i * m_j * r_sum * q;
            if (p.fixed[i] | p.fixed[j]) [[unlikely]]
                m_star = p.fixed[i] ? m_j : m_i;
            const HertzMindlinCoefficients coeff{
                pair.Y_star, pair.G_star, r_i * p.radius[j] * m_sum * q,
                m_star,      pair.beta,   pair.mu};
            const ContactResult r = hertz_mindlin(
                coeff, ContactKinematics{delta, n_ji, v_rel, d, dist2}, c.history[k], dt);
            force_i += r.force_on_a;
            torque_i += arm_i.cross(r.force_on_a);
            const Vec3 torque_j = r.force_on_a.cross(arm_j);
            const auto jj = static_cast<std::size_t>(j);
            if (jj < own_end) [[likely]] {
                ft.force[jj] -= r.force_on_a;
                ft.torque[jj] += torque_j;
            } else {
                deferred.push_back({j, -r.force_on_a, torque_j});
            }
            part.energy.potential += r.energy;
            part.energy.dissipation += r.dissipation;
            ++part.contacts;
            part.max_overlap = std::max(part.max_overlap, delta);
        }
        ft.force[i] += force_i;
        ft.torque[i] += torque_i;
    }
    return part;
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

void SphereContactTerm::before_drift(const Particles& p) {
    drift_watched_ = list_.fits(p);
    moved_far_.assign(drift_watched_ ? block_count(p.size()) : 0, 0);
}

void SphereContactTerm::after_drift(const Particles& p, std::size_t begin, std::size_t end) {
    if (drift_watched_) moved_far_[begin / parallel_block] = list_.moved_far(p, begin, end);
}

void SphereContactTerm::prepare(const Particles& p, const StepContext&) {
    // After a watched drift the blocks' flags say it; otherwise (the first step, a direct
    // compute) one pass over the spheres.
    const bool stale = drift_watched_
                           ? std::find(moved_far_.begin(), moved_far_.end(), 1) != moved_far_.end()
                           : list_.stale(p);
    drift_watched_ = false;
    if (bonds_changed() || stale) timed_rebuild(p);
    // Every block is written by the thread whose range holds it (ranges are whole blocks).
    partial_.resize((p.size() + rows_per_block - 1) / rows_per_block);
    deferred_.resize(static_cast<std::size_t>(std::max(1, thread_count())));
}

void SphereContactTerm::compute_team(const Particles& p, ForceTorque& ft, const StepContext& ctx,
                                     const Team& team) {
    const std::size_t n = p.size();
    const ContactRows rows{list_.row_start().data(), list_.partner().data(), &pairs_,
                           history_.data()};
    // Thread t takes the rows of its own range of spheres (team_range, the split of every
    // loop in lib/parallel.hpp), so that its spheres stay in its core's cache. Pairs reaching into
    // a later range leave the partner's force for its owner, who adds it after the barrier.
    // Rows in blocks, last block first; the blocks' partial sums are added in block order.
    const auto [first, last] = team.range(n);
    std::vector<Deferred>& out = deferred_[team.index];
    out.clear();
    for (std::size_t b = (last + rows_per_block - 1) / rows_per_block;
         b-- > first / rows_per_block;) {
        const std::size_t begin = b * rows_per_block;
        partial_[b] = contact_rows(p, ft, rows, ctx.dt, begin,
                                   std::min(last, begin + rows_per_block), last, out);
    }
    if (team.size == 1) return;
    team.barrier();
    // The terms left for this range, in descending i: the latest range first.
    for (std::size_t u = team.index; u-- > 0;)
        for (const Deferred& d : deferred_[u]) {
            const auto j = static_cast<std::size_t>(d.sphere);
            if (j < first || j >= last) continue;
            ft.force[j] += d.force;
            ft.torque[j] += d.torque;
        }
}

TermEnergy SphereContactTerm::finish() {
    SphereContactTerm::Partial sum;
    for (const SphereContactTerm::Partial& x : partial_) sum += x;
    contacts_ = sum.contacts;
    max_overlap_ = sum.max_overlap;
    return sum.energy;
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
