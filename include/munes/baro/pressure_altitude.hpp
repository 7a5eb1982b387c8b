#pragma once
// Eq. 1 of the paper (the international barometric formula) and its inverse.

namespace munes::baro {

/// Eq. 1: dz = 44330 * (1 - (p / p_ref)^(1/5.255)), altitude of pressure p
/// above the level where the pressure is p_ref [m]. Pressures in Pa.
double altitude_from_pressure(double pressure_pa, double reference_pa);

/// Inverse of Eq. 1: the pressure at altitude dz above the reference level.
double pressure_from_altitude(double altitude_m, double reference_pa);

}  // namespace munes::baro
