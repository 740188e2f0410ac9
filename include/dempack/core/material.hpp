#pragma once
// Material properties (SI) of the paper's Table 1, and their checks.
#include <cmath>
#include <string>

#include <dempack/core/error.hpp>

namespace dempack {

struct Material {
  double density = 7870.0;                 ///< rho, kg/m^3
  double young_modulus = 200e9;            ///< Y, Pa
  double poisson_ratio = 0.29;             ///< nu (the paper's sigma_p)
  double restitution = 0.75;               ///< e, normal coefficient of restitution
  double friction = 0.42;                  ///< mu_s, sliding (Coulomb) friction coefficient
  double rolling_friction = 2e-4;          ///< mu_r, rolling friction coefficient (CDT, Eq. 12)
  double hamaker_constant = 21.1e-20;      ///< H_a, J (Eq. 9)
  double min_separation = 1e-10;           ///< h_min, m (Eq. 9-10)
  /// k of the simplified JKR law F = k A (Eq. 7), in J/m^3, exactly as LIGGGHTS'
  /// cohesionEnergyDensity takes it. The paper prints 0.280 J/m^2 (a surface energy); passing the
  /// number 0.28 to LIGGGHTS gives 0.28 J/m^3, which is what dempack does by default so that the
  /// two codes agree. formulas.md section 13.7: that makes sJKR negligible against gravity.
  double cohesion_energy_density = 0.28;
  double characteristic_velocity = 1.0;    ///< V of the Hooke stiffness, m/s
  /// gamma, J/m^2: the surface energy of the full JKR law (work of adhesion W = 2 gamma between two
  /// like surfaces). Table 1's 0.280 J/m^2 read as what it is: A_H / (24 pi h_min^2).
  double surface_energy = 0.28;

  /// Table 1 of the paper: iron.
  static Material table1_iron() { return Material{}; }

  /// Shear modulus G = Y / (2 (1 + nu)), Pa.
  double shear_modulus() const { return young_modulus / (2.0 * (1.0 + poisson_ratio)); }

  /// Throws InputError naming the first field out of its valid range. `prefix` names the owner
  /// ("material", "wall_material") in the message.
  void validate(const std::string& prefix = "material") const {
    require(density > 0 && std::isfinite(density), prefix + ".density", density, "must be > 0");
    require(young_modulus > 0 && std::isfinite(young_modulus), prefix + ".young_modulus", young_modulus,
            "must be > 0");
    require(poisson_ratio >= 0 && poisson_ratio <= 0.5, prefix + ".poisson_ratio", poisson_ratio,
            "must be in [0, 0.5]");
    require(restitution > 0 && restitution <= 1, prefix + ".restitution", restitution,
            "must be in (0, 1]");
    require(friction >= 0 && std::isfinite(friction), prefix + ".friction", friction, "must be >= 0");
    require(rolling_friction >= 0 && std::isfinite(rolling_friction), prefix + ".rolling_friction",
            rolling_friction, "must be >= 0");
    require(hamaker_constant >= 0 && std::isfinite(hamaker_constant), prefix + ".hamaker_constant",
            hamaker_constant, "must be finite and >= 0");
    require(min_separation > 0 && std::isfinite(min_separation), prefix + ".min_separation", min_separation,
            "must be finite and > 0");
    require(cohesion_energy_density >= 0 && std::isfinite(cohesion_energy_density),
            prefix + ".cohesion_energy_density", cohesion_energy_density, "must be finite and >= 0");
    require(surface_energy > 0 && std::isfinite(surface_energy), prefix + ".surface_energy", surface_energy,
            "must be > 0");
    require(characteristic_velocity > 0 && std::isfinite(characteristic_velocity),
            prefix + ".characteristic_velocity", characteristic_velocity, "must be finite and > 0");
  }
};

/// Hamaker constant from Eq. 10: H_a = 24 pi k h_min^2 (k in J/m^2). Table 1's H_a = 21.1e-20 J is this
/// with k = 0.280 J/m^2 and h_min = 1e-10 m; Material keeps H_a itself, the quantity Eq. 9 uses.
inline double hamaker_from_surface_energy(double surface_energy, double min_separation) {
  return 24.0 * 3.14159265358979323846 * surface_energy * min_separation * min_separation;
}

}  // namespace dempack
