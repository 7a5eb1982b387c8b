#pragma once
// Pressure logs in CSV: a time column (seconds, or ISO-8601 text) and a
// pressure column in a unit the caller names.
#include <cstdint>
#include <string>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::io {

struct PressureCsvOptions {
  std::string time_column;
  std::string pressure_column;
  double pascal_per_unit = 1.0;  ///< 1000 for kPa
  double missing_marker = -1.0;  ///< a pressure field with this value is missing
};

struct PressureCsv {
  std::vector<PressureSample> samples;  ///< stamps [s], pressure [Pa]; not yet validated
  std::uint64_t rows = 0;               ///< data rows read
  std::uint64_t missing = 0;            ///< rows with an empty or missing-marker pressure
};

/// Throws InputError for a missing or empty file or a header without one of the
/// named columns. A field that is not a number (or a time that does not parse)
/// becomes NaN, for validation to reject and count.
PressureCsv read_pressure_csv(const std::string& path, const PressureCsvOptions& options);

/// Seconds: a plain number, or ISO-8601 ("2017-02-04T16:43:23.463Z", offsets
/// +hh:mm allowed, no zone = UTC) as seconds since 1970. NaN if neither.
double parse_time_seconds(const std::string& text);

}  // namespace munes::io
