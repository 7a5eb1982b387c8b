#include "munes/baro/pressure_unit.hpp"

#include <algorithm>
#include <cctype>

#include "munes/core/error.hpp"

namespace munes::baro {

PressureUnit parse_pressure_unit(const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "pa") return PressureUnit::kPascal;
  if (lower == "hpa" || lower == "mbar") return PressureUnit::kHectopascal;
  if (lower == "kpa") return PressureUnit::kKilopascal;
  throw InputError("unknown pressure unit '" + name + "' (use Pa, hPa or kPa)");
}

double pascal_per_unit(PressureUnit unit) {
  switch (unit) {
    case PressureUnit::kHectopascal:
      return 100.0;
    case PressureUnit::kKilopascal:
      return 1000.0;
    case PressureUnit::kPascal:
      break;
  }
  return 1.0;
}

}  // namespace munes::baro
