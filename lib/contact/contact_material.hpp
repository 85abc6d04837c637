#pragma once
// Base contact model material data (LIGGGHTS names, DESIGN.md §4).

namespace fiberdem {

struct ContactMaterial {
    double E;          ///< youngsModulus [Pa]
    double nu;         ///< poissonsRatio [-]
    double e;          ///< coefficientRestitution [-], in (0, 1]
    double mu;         ///< coefficientFriction [-], >= 0
    double k_c = 0.0;  ///< cohesionEnergyDensity [J/m^3], >= 0 (0: no cohesion)
};

}  // namespace fiberdem
