#include "app/verify/cases.hpp"

namespace fiberdem::app {

std::vector<VerifyCase> all_cases(bool quick) {
    std::vector<VerifyCase> cases;
    for (const double D : {0.0, 0.1, 1.0, 2.0}) cases.push_back(axial_pair_case(D, quick));
    cases.push_back(shear_pair_case(quick));
    cases.push_back(unequal_pair_axial_case(quick));
    cases.push_back(axial_chain_case(quick));
    cases.push_back(modal_case(false, quick));
    cases.push_back(modal_case(true, quick));
    cases.push_back(energy_drift_case(quick));
    cases.push_back(cantilever_static_case(CantileverLoad::tip, quick));
    cases.push_back(cantilever_static_case(CantileverLoad::gravity, quick));
    cases.push_back(cantilever_frequency_case(quick));
    cases.push_back(tapered_cantilever_case(quick));
    cases.push_back(hertz_wall_case(HertzMeasure::contact_time, 1.0, quick));
    cases.push_back(hertz_wall_case(HertzMeasure::restitution, 1.0, quick));
    cases.push_back(hertz_wall_case(HertzMeasure::restitution, 0.5, quick));
    cases.push_back(plastic_case(quick));
    cases.push_back(strength_case(quick));
    cases.push_back(cohesion_case(quick));
    return cases;
}

}  // namespace fiberdem::app
