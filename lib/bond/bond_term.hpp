#pragma once
// The loop over bonds: gathers the two ends, calls evaluate, scatters forces and torques.

#include <memory>

#include "lib/bond/bond_schedule.hpp"
#include "lib/force/force_term.hpp"
#include "lib/state/bonds.hpp"

namespace fiberdem {

/// Adds every intact bond's forces into ft and marks bonds that break (s > s_max) as broken,
/// on the threads of lib/parallel.hpp in the order of the schedule. partial: scratch, one entry
/// per chunk. Cost per bond: one evaluate (about 250 flops with bending and damping), 2 gathers,
/// 2 scatters.
template <bool Bending, bool Damping>
TermEnergy accumulate_bond_forces(const Particles& p, Bonds& bonds, const BondSchedule& schedule,
                                  std::vector<TermEnergy>& partial, ForceTorque& ft);

/// The same on one thread of a team (every thread of it calls this; TeamForceTerm): partial
/// must hold schedule.chunks entries; their sum in chunk order is the energy. It writes other
/// threads' spheres: no other thread may be adding forces when it starts.
template <bool Bending, bool Damping>
void accumulate_bond_forces_team(const Particles& p, Bonds& bonds, const BondSchedule& schedule,
                                 std::vector<TermEnergy>& partial, ForceTorque& ft,
                                 const Team& team);
/// As above with a schedule made for this call (tests, one-off evaluations).
template <bool Bending, bool Damping>
TermEnergy accumulate_bond_forces(const Particles& p, Bonds& bonds, ForceTorque& ft);

/// The cohesion fiber bond term for the given variant; holds (not owns) the bonds.
std::unique_ptr<ForceTerm> make_bond_term(Bonds& bonds, bool bending, bool damping);

/// Per-bond forces, moments and strain of the intact bonds, for output.
BondObservables observe_bonds(const Particles& p, const Bonds& bonds, bool bending);

/// Gershgorin bounds of the bond network's highest translational and rotational frequencies
/// and damping, per sphere, turned into critical steps (DESIGN.md §5).
std::vector<TimeStepLimit> bond_time_step_limits(const Particles& p, const Bonds& bonds,
                                                 bool bending);

}  // namespace fiberdem
