#pragma once
// Small bonded systems built directly with lib/ for `fiberdem verify` (DESIGN.md §7): the
// verification cases, the critical-step bisection and the stability study. No scene files.

#include <memory>
#include <string>
#include <vector>

#include "lib/bond/bond_creation.hpp"
#include "lib/force/force_term.hpp"
#include "lib/state/bonds.hpp"
#include "lib/state/particles.hpp"

namespace fiberdem::app {

/// One sphere of a verification system.
struct SphereSpec {
    Vec3 x;                               ///< centre [m]
    double r;                             ///< radius [m]
    double rho;                           ///< density [kg/m^3]
    std::int32_t material;                ///< index into BondedSystem::materials
    bool fixed = false;                   ///< position and orientation held (a clamp)
    Quat orientation = Quat::Identity();  ///< world_from_body
};

/// The spheres and bonds of one fiber and the variant of the bond model. The force terms
/// reference `bonds`: keep the system in place while a Simulation runs on it.
struct BondedSystem {
    Particles p;
    Bonds bonds;
    std::vector<FiberMaterial> materials;
    bool bending = true;
    bool damping = false;  ///< some bond damping ratio is nonzero
};

/// One fiber through the given spheres, consecutive spheres bonded with keep_original_shape on
/// (the given configuration is stress-free, exactly). s_max [m], or s_max_factor > 0 times each
/// bond's rest length. Throws std::logic_error when create_fiber_bonds refuses the fiber (a bug
/// in the case, not a user error).
BondedSystem bonded_fiber(const std::vector<SphereSpec>& spheres,
                          std::vector<FiberMaterial> materials, double s_max, bool bending,
                          double s_max_factor = 0.0);

/// Straight chain of n equal spheres along +x from the origin, spacing s_0 [m], s_max = 1.5 s_0.
BondedSystem straight_chain(std::size_t n, double r, double rho, double s_0, const FiberMaterial& m,
                            bool bending);

/// The bond term of the system.
std::vector<std::unique_ptr<ForceTerm>> bond_terms(BondedSystem& s);

/// The critical step of the terms: the smallest of all their limits [s] (dt = "auto" multiplies
/// it by simulation.dt_safety).
double critical_step(const Particles& p, const std::vector<std::unique_ptr<ForceTerm>>& terms);

/// Energy below which a balance error is round-off [J]: 1e-10 of k_n s_0^2 summed over the bonds
/// plus m (|g| L + v^2) summed over the spheres (L: extent of the system), as `fiberdem run`.
double energy_floor(const BondedSystem& s, double g);

/// A constant force on one sphere [N] (a tip load), with potential -F.x so that the energy
/// balance counts its work as external.
class PointLoadTerm final : public ForceTerm {
  public:
    PointLoadTerm(std::size_t sphere, const Vec3& force) : sphere_(sphere), force_(force) {}
    std::string name() const override { return "point load"; }
    std::string describe() const override;
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override;
    std::vector<TimeStepLimit> time_step_limits(const Particles&) const override { return {}; }

  private:
    std::size_t sphere_;
    Vec3 force_;
};

}  // namespace fiberdem::app
