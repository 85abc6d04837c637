#pragma once
// What the output thread writes of one state (app/output/output_thread.hpp): a copy of the
// arrays that the time loop changes. The spheres' radius, mass, fiber and fixed flag never
// change in a run, so the files take them from the engine's own arrays, which the loop only
// reads: the copy is what a state costs in memory on top of the run.

#include <cstddef>
#include <cstdint>

#include "app/output/vtu_writer.hpp"
#include "lib/state/bonds.hpp"
#include "lib/state/particles.hpp"

namespace fiberdem::app {

struct StateCopy {
    /// position, velocity, angular_velocity and orientation (what observe_bonds reads); the
    /// other arrays stay empty.
    Particles moving;
    ForceTorque ft;
    /// The bonds as they are: their intact flags change when they break.
    Bonds bonds;

    StateCopy(const Particles& p, const ForceTorque& forces, const Bonds& b) : bonds(b) {
        moving.position = p.position;
        moving.velocity = p.velocity;
        moving.angular_velocity = p.angular_velocity;
        moving.orientation = p.orientation;
        ft.force = forces.force;
        ft.torque = forces.torque;
    }

    /// Bytes a copy of `spheres` and `bonds` holds, with the bond observables that the output
    /// thread makes from it (BondObservables: an index and six doubles per intact bond). The
    /// bonds' copy is about 25 bytes each (sphere indices, rest length, shape and kind, flag).
    static std::size_t bytes(std::size_t spheres, std::size_t bonds) {
        const std::size_t per_sphere = 5 * sizeof(Vec3) + sizeof(Quat);
        const std::size_t per_bond = 25 + sizeof(std::int32_t) + 6 * sizeof(double);
        return spheres * per_sphere + bonds * per_bond;
    }

    /// The particles file's arrays: the copy's, and those of `constant` that no step changes.
    SphereArrays spheres(const Particles& constant) const {
        return {moving.position,   moving.velocity,    moving.angular_velocity, ft.force,
                ft.torque,         moving.orientation, constant.radius,         constant.mass,
                constant.fiber_id, constant.fixed};
    }
};

}  // namespace fiberdem::app
