#include "lib/bond/cohesion_fiber_bond.hpp"

namespace fiberdem {

BondRest rest_from_current(const BondEnds& e, double r_i, double r_j) {
    const Vec3 d = e.x_j - e.x_i;
    const double s_0 = d.norm();
    const Vec3 n = d / s_0;
    BondRest rest;
    rest.a_i = e.q_i.conjugate() * n;
    rest.a_j = e.q_j.conjugate() * (-n);
    rest.q_rel0 = e.q_i.conjugate() * e.q_j;
    rest.f_i = r_i / (r_i + r_j);
    rest.f_j = r_j / (r_i + r_j);
    rest.l_i = rest.f_i * s_0;  // as Bonds::rest composes them from the bond's s_0
    rest.l_j = rest.f_j * s_0;
    rest.s_0 = s_0;
    return rest;
}

BondRest rest_straight(double s_0, double r_i, double r_j) {
    BondRest rest;
    rest.a_i = Vec3::UnitX();
    rest.a_j = -Vec3::UnitX();
    rest.q_rel0 = Quat::Identity();
    rest.f_i = r_i / (r_i + r_j);
    rest.f_j = r_j / (r_i + r_j);
    rest.l_i = rest.f_i * s_0;  // as Bonds::rest composes them from the bond's s_0
    rest.l_j = rest.f_j * s_0;
    rest.s_0 = s_0;
    return rest;
}

}  // namespace fiberdem
