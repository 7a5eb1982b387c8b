#pragma once
// Pressure units accepted on input; everything inside munes is in Pa.
#include <string>

namespace munes::baro {

enum class PressureUnit { kPascal, kHectopascal, kKilopascal };

/// "Pa", "hPa" (or "mbar") and "kPa", case-insensitive. Throws InputError otherwise.
PressureUnit parse_pressure_unit(const std::string& name);

/// Factor that turns a value in `unit` into Pa.
double pascal_per_unit(PressureUnit unit);

}  // namespace munes::baro
