#pragma once
// Time-step limits of a Hertz–Mindlin contact (DESIGN.md §5): the stiffness at the largest
// overlap of an impact at the expected speed.

#include <string>
#include <vector>

#include "lib/contact/hertz_mindlin.hpp"
#include "lib/force/force_term.hpp"

namespace fiberdem {

/// Limits for two bodies (or a sphere and a wall) meeting at speed v [m/s]:
/// - "Hertz normal at impact speed": tangent stiffness 2 Y* sqrt(R* delta_max) at the largest
///   overlap delta_max = (15 m* v^2 / (16 Y* sqrt(R*)))^(2/5), with the normal damping;
/// - "Mindlin tangential with rotation": k_t = 8 G* sqrt(R* delta_max) acting on the contact
///   points, whose tangential compliance includes the spheres' rotation: for solid spheres
///   (I = 2/5 m r^2) 1/m_a + 1/m_b + r_a^2/I_a + r_b^2/I_b = 3.5 / m*;
/// - "Hertz collision time / 20": resolves the impact, t_c = 2.868 (m*^2/(R* Y*^2 v))^(1/5).
std::vector<TimeStepLimit> hertz_time_step_limits(const std::string& term,
                                                  const HertzMindlinCoefficients& c, double v);

/// Keeps, mode by mode, the smaller of `best` and `limits` (same modes in the same order; an
/// empty `best` takes `limits`).
void keep_smallest(std::vector<TimeStepLimit>& best, const std::vector<TimeStepLimit>& limits);

}  // namespace fiberdem
