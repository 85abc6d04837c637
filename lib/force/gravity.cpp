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
    // Four partial sums of the potential energy, sphere i into sum i % 4: one running sum would
    // make every sphere wait for the previous one's addition, the whole cost of this loop.
    Vec3* __restrict force = ft.force.data();
    const Vec3* __restrict x = p.position.data();
    const double* __restrict mass = p.mass.data();
    double sum[4] = {0.0, 0.0, 0.0, 0.0};
    auto pull = [&](std::size_t i, double& into) {
        force[i] += mass[i] * g;
        into -= mass[i] * g.dot(x[i]);
    };
    std::size_t i = begin;
    for (; i + 4 <= end; i += 4) {
        pull(i, sum[0]);
        pull(i + 1, sum[1]);
        pull(i + 2, sum[2]);
        pull(i + 3, sum[3]);
    }
    for (; i < end; ++i) pull(i, sum[(i - begin) % 4]);
    TermEnergy e;
    e.external = (sum[0] + sum[1]) + (sum[2] + sum[3]);
    return e;
}

}  // namespace

TermEnergy GravityTerm::compute(const Particles& p, ForceTorque& ft, const StepContext&) {
    return parallel_reduce<TermEnergy>(p.size(), [&](std::size_t begin, std::size_t end) {
        return gravity_block(p, ft, g_, begin, end);
    });
}

}  // namespace fiberdem
