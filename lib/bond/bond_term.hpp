#pragma once
// The loop over bonds: gathers the two ends, calls evaluate, scatters forces and torques.

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "lib/bond/bond_schedule.hpp"
#include "lib/force/force_term.hpp"
#include "lib/parallel.hpp"
#include "lib/state/bonds.hpp"

namespace fiberdem {

/// What the ranges of the bond loop leave for after it: the bond energy per block of
/// parallel_block spheres (a bond counts in the block of its lower sphere), added in block
/// order, and per range the bonds that broke (s > s_max), marked only after the loop, so that
/// every range reads the same intact flags during it, and its count of scalar evaluations.
struct BondPartials {
    BlockSums<TermEnergy> energy;  ///< total(): the energy, in block order
    std::vector<std::vector<BondBreak>> broken;
    /// per range: the new rest rotations of the plastic bonds that yielded
    std::vector<std::vector<std::pair<std::uint32_t, Quat>>> yielded;
    std::vector<std::uint64_t> scalar;  ///< per range: bonds evaluated outside the lanes
    double dt = 0.0;    ///< the step that led to this state [s], for the energy of a break
    double time = 0.0;  ///< of this state [s], for the record of a break

    /// Before the loop: zeroes the sums for `spheres` spheres and `ranges` ranges.
    void prepare(std::size_t spheres, std::size_t ranges);
    /// After the loop: marks the bonds that broke in it, counts them by cause, appends them to
    /// Bonds::breaks in range order, moves the rest rotations of the bonds that yielded, and adds
    /// the scalar evaluations to Bonds::scalar_evaluations.
    void apply_breaks(Bonds& bonds);
};

/// One range of spheres: the bonds that touch its spheres (schedule, made for this split),
/// with only its own spheres' forces added into ft. Reads the bonds only. Cost per bond: one
/// evaluate (about 250 flops with bending and damping), 2 gathers, 2 scatters; twice for the
/// few bonds across two ranges. Strength: the bonds' coefficient sets may carry beam strengths
/// (BondCoefficients::has_strength), checked on every bond. Plastic (with Bending): the bonds
/// have their own rest rotations (Bonds::make_plastic), which yielding moves after the loop.
template <bool Bending, bool Damping, bool Strength = false, bool Plastic = false>
void accumulate_bond_forces_range(const Particles& p, const Bonds& bonds,
                                  const BondSchedule& schedule, BondPartials& out, ForceTorque& ft,
                                  const Range& range);

/// Adds every intact bond's forces into ft and marks the bonds that break as broken, on the
/// threads of lib/parallel.hpp (the term's compute, tests). Returns the energy.
template <bool Bending, bool Damping, bool Strength = false, bool Plastic = false>
TermEnergy accumulate_bond_forces(const Particles& p, Bonds& bonds, ForceTorque& ft,
                                  double time = 0.0);

/// The bonds the loop evaluates at once in lanes on this CPU (4, or 8 with AVX-512): all but the
/// last bonds.size() % this many bonds take the lanes.
int bond_lane_width();

/// The cohesion fiber bond term for the given variant; holds (not owns) the bonds. strength:
/// check the beam strengths too (some coefficient set has_strength); plastic: cap the moments at
/// the yield moments (some set is_plastic; needs bending), which makes the bonds plastic
/// (Bonds::make_plastic).
std::unique_ptr<ForceTerm> make_bond_term(Bonds& bonds, bool bending, bool damping,
                                          bool strength = false, bool plastic = false);

/// Per-bond forces, moments and strain of the intact bonds, for output.
BondObservables observe_bonds(const Particles& p, const Bonds& bonds, bool bending);

/// Gershgorin bounds of the bond network's highest translational and rotational frequencies
/// and damping, per sphere, turned into critical steps (DESIGN.md §5).
std::vector<TimeStepLimit> bond_time_step_limits(const Particles& p, const Bonds& bonds,
                                                 bool bending);

}  // namespace fiberdem
