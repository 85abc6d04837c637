#include "lib/force/viscous_damping.hpp"

#include <sstream>

#include "lib/parallel.hpp"

namespace fiberdem {

std::string ViscousDampingTerm::describe() const {
    std::ostringstream s;
    s << "c = " << c_ << " 1/s on every sphere";
    return s.str();
}

TermEnergy ViscousDampingTerm::compute(const Particles& p, ForceTorque& ft, const StepContext&) {
    return parallel_reduce<TermEnergy>(p.size(), [&](std::size_t begin, std::size_t end) {
        TermEnergy e;
        for (std::size_t i = begin; i < end; ++i) {
            ft.force[i] -= c_ * p.mass[i] * p.velocity[i];
            ft.torque[i] -= c_ * p.inertia[i] * p.angular_velocity[i];
            e.dissipation += c_ * (p.mass[i] * p.velocity[i].squaredNorm() +
                                   p.inertia[i] * p.angular_velocity[i].squaredNorm());
        }
        return e;
    });
}

std::vector<TimeStepLimit> ViscousDampingTerm::time_step_limits(const Particles&) const {
    // The dashpot sees the predicted velocity v + dt a: stable for dt < 1/c (force_term.hpp).
    return {TimeStepLimit{name(), "drag", 1.0 / c_, 0.0, 0.0}};
}

}  // namespace fiberdem
