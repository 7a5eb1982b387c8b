#include "munes/io/pressure_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "munes/core/error.hpp"
#include "munes/io/input_file.hpp"

namespace munes::io {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n\"");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r\n\"");
  return s.substr(a, b - a + 1);
}

// Comma-separated fields; a comma inside double quotes does not split.
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      fields.emplace_back();
    else
      fields.back() += c;
  }
  for (std::string& f : fields) f = trim(f);
  return fields;
}

bool parse_number(const std::string& s, double& value) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, value);
  return ec == std::errc() && ptr == end;
}

// Days from 1970-01-01 to the given proleptic Gregorian date.
long days_since_epoch(long year, unsigned month, unsigned day) {
  year -= month <= 2;
  const long era = (year >= 0 ? year : year - 399) / 400;
  const long year_of_era = year - era * 400;
  const long day_of_year = (153 * (month + (month > 2 ? -3 : 9)) + 2) / 5 + day - 1;
  const long day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
  return era * 146097 + day_of_era - 719468;
}

double parse_iso8601(const std::string& s) {
  int year, month, day, hour, minute, consumed = 0;
  double second;
  if (std::sscanf(s.c_str(), "%4d-%2d-%2d%*1[T ]%2d:%2d:%lf%n", &year, &month, &day, &hour, &minute,
                  &second, &consumed) != 6)
    return kNaN;
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second < 0 ||
      second >= 61)
    return kNaN;
  double offset_s = 0;
  const std::string zone = s.substr(static_cast<std::size_t>(consumed));
  if (!zone.empty() && zone != "Z") {
    int zh = 0, zm = 0;
    char sign = 0;
    if (std::sscanf(zone.c_str(), "%c%2d:%2d", &sign, &zh, &zm) < 2 &&
        std::sscanf(zone.c_str(), "%c%2d%2d", &sign, &zh, &zm) < 2)
      return kNaN;
    if (sign != '+' && sign != '-') return kNaN;
    offset_s = (sign == '+' ? 1 : -1) * (zh * 3600.0 + zm * 60.0);
  }
  const long days =
      days_since_epoch(year, static_cast<unsigned>(month), static_cast<unsigned>(day));
  return days * 86400.0 + hour * 3600.0 + minute * 60.0 + second - offset_s;
}

std::size_t column_index(const std::vector<std::string>& header, const std::string& name,
                         const std::string& path) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  std::string columns;
  for (const std::string& h : header) columns += (columns.empty() ? "" : ", ") + h;
  throw InputError(path + " has no column '" + name + "' (columns: " + columns + ")");
}

}  // namespace

double parse_time_seconds(const std::string& text) {
  const std::string s = trim(text);
  double value;
  if (parse_number(s, value)) return value;
  return parse_iso8601(s);
}

PressureCsv read_pressure_csv(const std::string& path, const PressureCsvOptions& options) {
  std::ifstream in = open_input(path, "pressure CSV '" + path + "'");
  std::string line;
  if (!std::getline(in, line) || trim(line).empty()) throw InputError(path + " is empty");
  const std::vector<std::string> header = split_csv(line);
  const std::size_t time_col = column_index(header, options.time_column, path);
  const std::size_t pressure_col = column_index(header, options.pressure_column, path);

  PressureCsv out;
  while (std::getline(in, line)) {
    if (trim(line).empty()) continue;
    ++out.rows;
    const std::vector<std::string> fields = split_csv(line);
    const std::string pressure_text = pressure_col < fields.size() ? fields[pressure_col] : "";
    double pressure;
    const bool is_number = parse_number(pressure_text, pressure);
    if (pressure_text.empty() || (is_number && pressure == options.missing_marker)) {
      ++out.missing;
      continue;
    }
    PressureSample s;
    s.stamp = time_col < fields.size() ? parse_time_seconds(fields[time_col]) : kNaN;
    s.pressure_pa = is_number ? pressure * options.pascal_per_unit : kNaN;
    out.samples.push_back(s);
  }
  if (out.rows == 0) throw InputError(path + " has a header but no data rows");
  return out;
}

}  // namespace munes::io
