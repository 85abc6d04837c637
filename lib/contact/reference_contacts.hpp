#pragma once
// The slow truth of the sphere–sphere contacts, as OpenMM keeps its reference platform: every
// pair i < j of spheres in one plain O(N^2) loop, no list, no lanes, no threads, the history in
// a map. The fast loop (SphereContactTerm) is tested against it; it runs scenes of a few
// thousand spheres at most.

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "lib/contact/hertz_mindlin.hpp"
#include "lib/force/force_term.hpp"
#include "lib/state/bonds.hpp"

namespace fiberdem {

class ReferenceSphereContacts final : public ForceTerm {
  public:
    /// materials[k]: contact material of material index k. bonds: the bonds whose intact pairs
    /// never collide (may be nullptr; held, not owned).
    ReferenceSphereContacts(std::vector<ContactMaterial> materials, const Bonds* bonds);

    std::string name() const override { return "sphere-sphere contacts (reference, all pairs)"; }
    std::string describe() const override { return "every pair in one O(N^2) loop"; }
    /// Every pair i < j that is not both fixed and not an intact bond's, in ascending (i, j).
    TermEnergy compute(const Particles& p, ForceTorque& ft, const StepContext& ctx) override;
    std::vector<TimeStepLimit> time_step_limits(const Particles&) const override { return {}; }
    bool centre_of_mass_neutral() const override { return true; }

    /// Pairs in contact at the last evaluation.
    std::size_t contact_count() const { return history_.size(); }
    /// Tangential history of every touching pair (i, j), i < j [m].
    const std::map<std::pair<std::int32_t, std::int32_t>, Vec3>& history() const {
        return history_;
    }

  private:
    HertzMindlinPairTable pairs_;
    const Bonds* bonds_;
    std::map<std::pair<std::int32_t, std::int32_t>, Vec3> history_;
};

}  // namespace fiberdem
