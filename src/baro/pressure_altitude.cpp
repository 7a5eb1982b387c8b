#include "munes/baro/pressure_altitude.hpp"

#include <cmath>

namespace munes::baro {

namespace {
constexpr double kScaleHeight = 44330.0;  // [m], Eq. 1
constexpr double kExponent = 5.255;       // Eq. 1
}  // namespace

double altitude_from_pressure(double pressure_pa, double reference_pa) {
  return kScaleHeight * (1.0 - std::pow(pressure_pa / reference_pa, 1.0 / kExponent));
}

double pressure_from_altitude(double altitude_m, double reference_pa) {
  return reference_pa * std::pow(1.0 - altitude_m / kScaleHeight, kExponent);
}

}  // namespace munes::baro
