#include "lib/force/gravity.hpp"

#include <sstream>

#include "lib/cpu_dispatch.hpp"
#include "lib/parallel.hpp"

namespace fiberdem {

std::string GravityTerm::describe() const {
    std::ostringstream s;
    s << "g = (" << g_.x() << ", " << g_.y() << ", " << g_.z() << ") m/s^2";
    return s.str();
}

namespace {

FIBERDEM_HOT_LOOP TermEnergy gravity_block(const Particles& p, ForceTorque& ft, const Vec3& g,
                                           std::size_t begin, std::size_t end) {
    TermEnergy e;
    for (std::size_t i = begin; i < end; ++i) {
        ft.force[i] += p.mass[i] * g;
        e.external -= p.mass[i] * g.dot(p.position[i]);
    }
    return e;
}

}  // namespace

void GravityTerm::compute_team(const Particles& p, ForceTorque& ft, const StepContext&,
                               const Team& team) {
    sums_.compute(p.size(), team, [&](std::size_t begin, std::size_t end) {
        return gravity_block(p, ft, g_, begin, end);
    });
}

}  // namespace fiberdem
