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
    old_history_ = {};
    list_.release_previous();
    broken_at_build_ = bonds_ != nullptr ? bonds_->broken : 0;
    // The second pass's tables (53 bytes per pair) are made when a step runs on several threads.
    partner_start_ = {};
    partner_slot_ = {};
    partner_force_ = {};
    partner_torque_ = {};
    touching_ = {};
    transposed_ = false;
}

void SphereContactTerm::transpose(std::size_t n) {
    // For every sphere j, the pair slots where it is the partner, in descending row order (a
    // counting sort), for the second pass of compute().
    const auto& row_start = list_.row_start();
    const auto& partner = list_.partner();
    partner_start_.assign(n + 1, 0);
    for (const std::int32_t j : partner) ++partner_start_[static_cast<std::size_t>(j) + 1];
    for (std::size_t k = 0; k < n; ++k) partner_start_[k + 1] += partner_start_[k];
    partner_slot_.resize(partner.size());
    std::vector<std::int32_t> fill(partner_start_.begin(), partner_start_.end() - 1);
    for (std::size_t i = n; i-- > 0;)
        for (std::int32_t k = row_start[i]; k < row_start[i + 1]; ++k)
            partner_slot_[static_cast<std::size_t>(fill[static_cast<std::size_t>(partner[k])]++)] =
                k;
    partner_force_.resize(partner.size());
    partner_torque_.resize(partner.size());
    touching_.assign(partner.size(), 0);
    transposed_ = true;
}

namespace {

/// What the contact rows read and write besides the spheres.
struct ContactRows {
    const std::int32_t* row_start;
    const std::int32_t* partner;
    const HertzMindlinPairTable* pairs;
    Vec3* history;
    Vec3* partner_force;   ///< force on the partner j of each slot (Scatter = false)
    Vec3* partner_torque;  ///< torque on j
    std::uint8_t* touching;
};

/// Rows [begin, end), last row first: every listed pair (i, j > i) of these rows. i's force and
/// torque go into ft once its row is done. Scatter (one thread): j's go straight into ft as well;
/// otherwise (several threads) they are left in the pair's slot for the second pass.
///
/// Either way sphere j receives, after the bonds and gravity: its own row's sum, then one term
/// per pair (i < j, j) in descending i, in the same order and with the same values, so that the
/// two ways give bitwise the same forces; the energy is summed in the same row order too.
template <bool Scatter>
FIBERDEM_HOT_LOOP SphereContactTerm::Partial contact_rows(const Particles& p, ForceTorque& ft,
                                                          const ContactRows& c, double dt,
                                                          std::size_t begin, std::size_t end) {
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
                c.history[k] = Vec3::Zero();  // the contact opened: its history is gone
                if constexpr (!Scatter) c.touching[k] = 0;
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
            const ContactResult r =
                hertz_mindlin(coeff, ContactKinematics{delta, n_ji, v_rel}, c.history[k], dt);
            force_i += r.force_on_a;
            torque_i += arm_i.cross(r.force_on_a);
            if constexpr (Scatter) {
                ft.force[static_cast<std::size_t>(j)] -= r.force_on_a;
                ft.torque[static_cast<std::size_t>(j)] += r.force_on_a.cross(arm_j);
            } else {
                c.partner_force[k] = -r.force_on_a;
                c.partner_torque[k] = r.force_on_a.cross(arm_j);
                c.touching[k] = 1;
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

TermEnergy SphereContactTerm::compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) {
    const std::size_t n = p.size();
    // A broken bond turns its pair into a contact pair: rebuild so that the list has it.
    // (A counter, not a scan of the bonds: this runs every step.)
    const bool bonds_changed = bonds_ != nullptr && bonds_->broken != broken_at_build_;
    if (bonds_changed || list_.stale(p)) {
        const auto t0 = std::chrono::steady_clock::now();
        rebuild(p);
        rebuild_seconds_ +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    // Rows in blocks, last block first; the blocks' partial sums are added in block order.
    constexpr std::size_t rows_per_block = 128;
    const std::size_t blocks = (n + rows_per_block - 1) / rows_per_block;
    partial_.assign(blocks, SphereContactTerm::Partial{});
    const bool threads = n >= default_grain && thread_count() > 1;
    if (threads && !transposed_) transpose(n);
    const ContactRows rows{list_.row_start().data(), list_.partner().data(), &pairs_,
                           history_.data(),          partner_force_.data(),  partner_torque_.data(),
                           touching_.data()};
    auto block_rows = [&](std::size_t b) {
        const std::size_t begin = b * rows_per_block;
        return std::pair{begin, std::min(n, begin + rows_per_block)};
    };
    if (!threads) {
        // One thread: the partners' forces go straight into the spheres, no second pass.
        for (std::size_t b = blocks; b-- > 0;) {
            const auto [begin, end] = block_rows(b);
            partial_[b] = contact_rows<true>(p, ft, rows, ctx.dt, begin, end);
        }
    } else {
        // Pass 1 over the rows, pass 2 over the spheres, in one team of threads. (Rows shared
        // out by their listed pairs, or taken dynamically, measured no faster: the contacts term
        // is bound by reading the partners' state, not by uneven work.)
#pragma omp parallel
        {
#pragma omp for schedule(static)
            for (std::ptrdiff_t b = 0; b < static_cast<std::ptrdiff_t>(blocks); ++b) {
                const auto [begin, end] = block_rows(static_cast<std::size_t>(b));
                partial_[static_cast<std::size_t>(b)] =
                    contact_rows<false>(p, ft, rows, ctx.dt, begin, end);
            }
            // Every sphere adds what its pairs as partner left, in descending row order.
#pragma omp for schedule(static)
            for (std::ptrdiff_t jj = 0; jj < static_cast<std::ptrdiff_t>(n); ++jj) {
                const auto j = static_cast<std::size_t>(jj);
                for (std::int32_t s = partner_start_[j]; s < partner_start_[j + 1]; ++s) {
                    const auto k =
                        static_cast<std::size_t>(partner_slot_[static_cast<std::size_t>(s)]);
                    if (!touching_[k]) continue;
                    ft.force[j] += partner_force_[k];
                    ft.torque[j] += partner_torque_[k];
                }
            }
        }
    }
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
