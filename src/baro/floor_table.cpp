#include "munes/baro/floor_table.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "munes/baro/baro_json.hpp"
#include "munes/core/error.hpp"
#include "munes/io/input_file.hpp"

namespace munes::baro {

FloorTable::FloorTable(std::vector<FloorEntry> floors) : floors_(std::move(floors)) {
  std::sort(floors_.begin(), floors_.end(),
            [](const FloorEntry& a, const FloorEntry& b) { return a.index < b.index; });
}

const FloorEntry* FloorTable::find(int index) const {
  for (const FloorEntry& f : floors_)
    if (f.index == index) return &f;
  return nullptr;
}

FloorEntry* FloorTable::find(int index) {
  return const_cast<FloorEntry*>(static_cast<const FloorTable*>(this)->find(index));
}

namespace {

// Index of the floor with the altitude nearest to `altitude_m`.
std::size_t nearest(const std::vector<FloorEntry>& floors, double altitude_m) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < floors.size(); ++i)
    if (std::abs(floors[i].altitude_m - altitude_m) <
        std::abs(floors[best].altitude_m - altitude_m))
      best = i;
  return best;
}

// Floors ordered by altitude (normally the same as by index).
std::vector<FloorEntry> by_altitude(std::vector<FloorEntry> floors) {
  std::sort(floors.begin(), floors.end(),
            [](const FloorEntry& a, const FloorEntry& b) { return a.altitude_m < b.altitude_m; });
  return floors;
}

double storey_between(const FloorEntry& a, const FloorEntry& b) {
  return std::abs(b.altitude_m - a.altitude_m) / std::max(1, std::abs(b.index - a.index));
}

}  // namespace

double FloorTable::storey_near(double altitude_m, double fallback_m) const {
  if (floors_.size() < 2) return fallback_m;
  const std::vector<FloorEntry> sorted = by_altitude(floors_);
  std::size_t upper = 1;
  while (upper + 1 < sorted.size() && sorted[upper].altitude_m < altitude_m) ++upper;
  const double storey = storey_between(sorted[upper - 1], sorted[upper]);
  return storey > 0.5 ? storey : fallback_m;
}

std::optional<int> FloorTable::match(double altitude_m, double storey_fallback_m,
                                     double min_tolerance_m, double storey_fraction) const {
  if (floors_.empty()) return std::nullopt;
  const FloorEntry& best = floors_[nearest(floors_, altitude_m)];
  const double tolerance =
      std::max(min_tolerance_m, storey_fraction * storey_near(altitude_m, storey_fallback_m));
  if (std::abs(best.altitude_m - altitude_m) <= tolerance) return best.index;
  return std::nullopt;
}

int FloorTable::index_for_new_floor(double altitude_m, double storey_fallback_m) const {
  if (floors_.empty()) return 0;
  const std::vector<FloorEntry> sorted = by_altitude(floors_);
  const double storey = storey_near(altitude_m, storey_fallback_m);
  // Above the top or below the bottom: count storeys outward, at least one.
  if (altitude_m >= sorted.back().altitude_m) {
    const long steps = std::lround((altitude_m - sorted.back().altitude_m) / storey);
    return sorted.back().index + static_cast<int>(std::max(1L, steps));
  }
  if (altitude_m <= sorted.front().altitude_m) {
    const long steps = std::lround((sorted.front().altitude_m - altitude_m) / storey);
    return sorted.front().index - static_cast<int>(std::max(1L, steps));
  }
  // Between two floors: interpolate the index, keep it strictly inside the gap.
  std::size_t upper = 1;
  while (sorted[upper].altitude_m < altitude_m) ++upper;
  const FloorEntry& lo = sorted[upper - 1];
  const FloorEntry& hi = sorted[upper];
  const double fraction = (altitude_m - lo.altitude_m) / (hi.altitude_m - lo.altitude_m);
  const int candidate = lo.index + static_cast<int>(std::lround(fraction * (hi.index - lo.index)));
  const int low = std::min(lo.index, hi.index), high = std::max(lo.index, hi.index);
  if (high - low < 2) return fraction < 0.5 ? lo.index : hi.index;  // no gap left
  return std::clamp(candidate, low + 1, high - 1);
}

void FloorTable::add(const FloorEntry& entry) {
  if (find(entry.index)) throw std::logic_error("floor index already in the table");
  floors_.push_back(entry);
  std::sort(floors_.begin(), floors_.end(),
            [](const FloorEntry& a, const FloorEntry& b) { return a.index < b.index; });
}

void FloorTable::record_visit(int index, double altitude_m) {
  FloorEntry* f = find(index);
  if (!f) return;
  ++f->visits;
  if (!f->known) f->altitude_m += (altitude_m - f->altitude_m) / f->visits;
}

FloorTable read_floor_table(const std::string& path) {
  std::ifstream in = io::open_input(path, "floor table '" + path + "'");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception&) {
    throw InputError("floor table " + path + " is not valid JSON");
  }
  // A map folder's floors.json holds the array under "floors"; a hand-written
  // table may be the bare array.
  if (j.is_object() && j.contains("floors")) j = j["floors"];
  if (!j.is_array())
    throw InputError("floor table " + path + " must be a JSON array or an object with \"floors\"");
  std::vector<FloorEntry> floors;
  std::set<int> seen;
  for (const auto& item : j) {
    if (!item.is_object() || !item.contains("index") || !item.contains("altitude_m") ||
        !item["index"].is_number_integer() || !item["altitude_m"].is_number())
      throw InputError("floor table " + path +
                       ": every entry needs an integer \"index\" and a number \"altitude_m\"");
    FloorEntry f;
    f.index = item["index"].get<int>();
    f.altitude_m = item["altitude_m"].get<double>();
    f.known = true;
    if (!std::isfinite(f.altitude_m))
      throw InputError("floor table " + path + ": altitude_m must be finite");
    if (!seen.insert(f.index).second)
      throw InputError("floor table " + path + ": floor index " + std::to_string(f.index) +
                       " appears twice");
    floors.push_back(f);
  }
  return FloorTable(std::move(floors));
}

std::string floor_table_json(const FloorTable& table) {
  return floors_json(table.floors()).dump(2);
}

}  // namespace munes::baro
