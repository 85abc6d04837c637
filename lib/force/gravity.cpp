#include "lib/force/gravity.hpp"

#include <sstream>

namespace fiberdem {

std::string GravityTerm::describe() const {
    std::ostringstream s;
    s << "g = (" << g_.x() << ", " << g_.y() << ", " << g_.z() << ") m/s^2";
    return s.str();
}

TermEnergy GravityTerm::compute(const Particles& p, ForceTorque& ft, const StepContext&) {
    TermEnergy e;
    for (std::size_t i = 0; i < p.size(); ++i) {
        ft.force[i] += p.mass[i] * g_;
        e.external -= p.mass[i] * g_.dot(p.position[i]);
    }
    return e;
}

}  // namespace fiberdem
