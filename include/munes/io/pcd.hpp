#pragma once
// PCD point cloud files (PCL's format, v0.6 and v0.7 headers; DATA ascii,
// binary and binary_compressed). Two layers: PcdCloud holds any fields as
// the file has them; the Scan functions map the usual LiDAR fields onto
// munes::PointXYZIRT. Bad files throw InputError with one line.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::io {

/// One PCD field: TYPE (F float, I signed, U unsigned), SIZE in bytes and
/// COUNT elements, at `offset` bytes into a point.
struct PcdField {
  std::string name;
  char type = 'F';
  int size = 4;
  int count = 1;
  std::size_t offset = 0;
};

/// A point cloud with arbitrary fields, stored packed point after point as
/// in DATA binary (host byte order, little-endian on every supported host).
class PcdCloud {
 public:
  /// Appends a field; existing points keep their values and get 0 in it.
  /// Returns the field's index. Throws InputError for an unsupported
  /// type/size pair (F 4/8, I and U 1/2/4/8) or a repeated name.
  std::size_t add_field(const std::string& name, char type, int size, int count = 1);
  /// Sets the number of points (new points are all zeros); the layout
  /// becomes width = points, height = 1.
  void resize(std::size_t points);

  std::size_t size() const { return points_; }
  std::size_t point_step() const { return point_step_; }
  const std::vector<PcdField>& fields() const { return fields_; }
  /// Index of the field called `name`, if any.
  std::optional<std::size_t> find(std::string_view name) const;

  /// Element `element` of field `field` of point `point` (point < size(), not
  /// checked), converted to double.
  double get(std::size_t point, std::size_t field, int element = 0) const;
  /// Stores `value` converted to the field's type (integers are rounded).
  void set(std::size_t point, std::size_t field, double value, int element = 0);

  std::vector<std::uint8_t>& data() { return data_; }
  const std::vector<std::uint8_t>& data() const { return data_; }

  /// Organized layout; width * height == size().
  std::size_t width = 0, height = 1;
  std::string viewpoint = "0 0 0 1 0 0 0";

 private:
  std::vector<PcdField> fields_;
  std::size_t point_step_ = 0;
  std::size_t points_ = 0;
  std::vector<std::uint8_t> data_;
};

enum class PcdEncoding { kAscii, kBinary };

/// Reads any PCD file as it is. Throws InputError (missing file, bad header,
/// truncated or corrupt data).
PcdCloud read_pcd(const std::string& path);

/// Writes a PCD v0.7 file atomically (temporary + rename). Ascii writes
/// floats with enough digits to read back the same bits.
void write_pcd(const std::string& path, const PcdCloud& cloud,
               PcdEncoding encoding = PcdEncoding::kBinary);

struct PcdScanOptions {
  bool keep_nan = false;  ///< keep points with a non-finite x, y or z
};

struct PcdScanStats {
  std::size_t points_in_file = 0;
  std::size_t nan_points = 0;  ///< points with a non-finite coordinate (kept or dropped)
};

/// Maps a cloud onto a Scan: x y z; intensity (any numeric type, 0 if
/// absent); ring from `ring` or `channel`; time from `time`, `t`, `timestamp`
/// or `time_stamp` (integer types are nanoseconds). Absolute stamps (the
/// smallest above 1e5 s) are made relative to the smallest one, which becomes
/// scan.stamp. has_ring / has_time tell which were present. Throws InputError
/// when x, y or z is missing or a ring value does not fit uint16.
Scan scan_from_pcd(const PcdCloud& cloud, const PcdScanOptions& options = {},
                   PcdScanStats* stats = nullptr);

/// read_pcd followed by scan_from_pcd.
Scan read_pcd_scan(const std::string& path, const PcdScanOptions& options = {},
                   PcdScanStats* stats = nullptr);

/// The Velodyne layout: x y z intensity (F4), ring (U2) when scan.has_ring,
/// time (F4) when scan.has_time. Add more fields (e.g. `floor`) with
/// add_field/set before writing.
PcdCloud pcd_from_scan(const Scan& scan);

}  // namespace munes::io
