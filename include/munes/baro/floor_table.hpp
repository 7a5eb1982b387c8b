#pragma once
// The building's floors and their altitudes relative to the start floor, as
// in the floors.json of a map folder ({"floors": [{"index": 0, "altitude_m": 0.0}, ...]})
// or as a bare array.
#include <optional>
#include <string>
#include <vector>

namespace munes::baro {

struct FloorEntry {
  int index = 0;
  double altitude_m = 0;  ///< relative to the start floor
  int visits = 0;         ///< plateaus labelled with this floor in this run
  bool known = false;     ///< came from the given table (its altitude is not re-estimated)
};

/// Floors sorted by index. Labels an altitude with the nearest floor that is
/// within half a storey of it, or proposes the index a new floor there gets.
class FloorTable {
 public:
  FloorTable() = default;
  explicit FloorTable(std::vector<FloorEntry> floors);

  const std::vector<FloorEntry>& floors() const { return floors_; }
  bool empty() const { return floors_.empty(); }
  const FloorEntry* find(int index) const;
  FloorEntry* find(int index);

  /// Storey height around `altitude_m`: the spacing per index step of the known
  /// floors that bracket it (or the nearest pair); `fallback_m` with fewer than
  /// two floors.
  double storey_near(double altitude_m, double fallback_m) const;
  /// The nearest floor if it lies within max(min_tolerance_m, fraction * storey).
  std::optional<int> match(double altitude_m, double storey_fallback_m, double min_tolerance_m,
                           double storey_fraction) const;
  /// Index for a floor not in the table at `altitude_m`: counted in storeys from
  /// the nearest floors, never an index already in use unless no gap is left.
  int index_for_new_floor(double altitude_m, double storey_fallback_m) const;
  /// Adds a floor; its index must not exist yet.
  void add(const FloorEntry& entry);
  /// Records one more visit; an unknown floor's altitude becomes the mean of its visits.
  void record_visit(int index, double altitude_m);

 private:
  std::vector<FloorEntry> floors_;
};

/// Reads floors.json; throws InputError on a missing file, bad JSON, a missing
/// field or a repeated index.
FloorTable read_floor_table(const std::string& path);
/// The JSON text of floors.json for `table`.
std::string floor_table_json(const FloorTable& table);

}  // namespace munes::baro
