#pragma once
// Verlet neighbour list of sphere pairs from a cell list (DESIGN.md §4): every pair i < j whose
// surfaces are closer than the skin, built in O(N) and kept until some sphere has moved more
// than half the skin, so that no contact can be missed in between.

#include <cstdint>
#include <string>
#include <vector>

#include "lib/contact/pair_exclusions.hpp"
#include "lib/state/particles.hpp"
#include "lib/state/state_archive.hpp"

namespace fiberdem {

/// Half list in CSR form: the partners j > i of sphere i are partner[row_start[i] ..
/// row_start[i+1]), ascending. Pairs of two fixed spheres and excluded pairs are left out.
class NeighborList {
  public:
    explicit NeighborList(double skin) : skin_(skin) {}

    /// True before the first build, when the sphere count changed, or when some sphere has moved
    /// more than skin/2 since the last build (less the rounding of the stored positions, at most
    /// 2^-24 of the spheres' box: 1e-5 of the skin for a box 1,000 skins wide). Cost: one squared
    /// distance per sphere.
    bool stale(const Particles& p) const;
    /// The parts of stale(): whether the list was built for these spheres at all, and whether
    /// one of the spheres [begin, end) has moved more than skin/2 since (fits(p) must hold).
    bool fits(const Particles& p) const { return builds_ > 0 && x_at_build_.size() == p.size(); }
    bool moved_far(const Particles& p, std::size_t begin, std::size_t end) const {
        return farthest2(p, begin, end) > allowed2_;
    }
    /// The largest squared distance [m^2] a sphere of [begin, end) is from where the last build
    /// saw it (to the rounding of the stored positions), and the largest allowed.
    double farthest2(const Particles& p, std::size_t begin, std::size_t end) const;
    double allowed2() const { return allowed2_; }
    /// How much a drift step may move a sphere beyond the step it computes: the rounding of
    /// the new position (a few units in the last place of the largest coordinate at the build).
    double position_rounding() const { return position_rounding_; }

    /// Rebuilds the list: pairs with |x_i - x_j| < r_i + r_j + skin. Cells are at least
    /// 2 r_max + skin wide; spheres are binned by a counting sort (O(N)), each scans its 27
    /// neighbouring cells. Keeps the previous list for carry_over.
    void build(const Particles& p, const PairExclusions& exclusions);

    /// Values of the previous list's pairs moved onto the current list (a merge of the sorted
    /// rows, O(pairs)); pairs new to the list get `fresh`.
    template <class T>
    void carry_over(const std::vector<T>& old_values, std::vector<T>& new_values,
                    const T& fresh) const {
        new_values.assign(partner_.size(), fresh);
        if (old_row_start_.empty()) return;
        const std::size_t rows = std::min(old_row_start_.size(), row_start_.size()) - 1;
        for (std::size_t i = 0; i < rows; ++i) {
            std::int32_t a = old_row_start_[i];
            const std::int32_t a_end = old_row_start_[i + 1];
            for (std::int32_t k = row_start_[i]; k < row_start_[i + 1]; ++k) {
                while (a < a_end && old_partner_[a] < partner_[k]) ++a;
                if (a < a_end && old_partner_[a] == partner_[k]) new_values[k] = old_values[a];
            }
        }
    }

    /// Frees the previous list once carry_over is done with it. (A new empty vector, not `= {}`,
    /// which assigns an empty initializer list and keeps the capacity.)
    void release_previous() {
        old_row_start_ = std::vector<std::int32_t>();
        old_partner_ = std::vector<std::int32_t>();
    }

    /// Bytes the list holds (capacities, not sizes): between builds, once release_previous has
    /// run, only the current list and the positions at its build.
    std::size_t held_bytes() const {
        return sizeof(std::int32_t) * (row_start_.capacity() + partner_.capacity() +
                                       old_row_start_.capacity() + old_partner_.capacity()) +
               sizeof(Eigen::Vector3f) * x_at_build_.capacity();
    }

    /// The list as it stands (its pairs, the positions at its build and what the stale check
    /// derives from them), as named arrays under `prefix`; import_state restores it exactly, so
    /// that the rebuilds come at the same steps with the same pairs. The previous list must be
    /// released. Throws StateError on a mismatched archive.
    void export_state(StateArchive& out, const std::string& prefix) const;
    void import_state(const StateArchive& in, const std::string& prefix);

    double skin() const { return skin_; }
    std::size_t pair_count() const { return partner_.size(); }
    std::size_t builds() const { return builds_; }
    const std::vector<std::int32_t>& row_start() const { return row_start_; }
    const std::vector<std::int32_t>& partner() const { return partner_; }
    double cell_size() const { return cell_size_; }

  private:
    double skin_;
    std::size_t builds_ = 0;
    double cell_size_ = 0.0;
    // Positions at the last build, as single-precision offsets from the corner of the spheres'
    // box (12 bytes per sphere, not 24); the move allowed is skin/2 less their rounding.
    std::vector<Eigen::Vector3f> x_at_build_;
    Vec3 origin_ = Vec3::Zero();
    double allowed2_ = 0.0;           ///< largest squared move that keeps the list valid [m^2]
    double position_rounding_ = 0.0;  ///< [m], see position_rounding()
    std::vector<std::int32_t> row_start_, partner_;
    std::vector<std::int32_t> old_row_start_, old_partner_;
};

}  // namespace fiberdem
