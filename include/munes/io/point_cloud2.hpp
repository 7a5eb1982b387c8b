#pragma once
// sensor_msgs/PointCloud2 decoding without ROS types: the bag adapter hands
// over a view of the message, so the decoding (every length checked against
// the message's real size) is plain C++20 and can be tested and fuzzed alone.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "munes/core/types.hpp"

namespace munes::io {

struct PointFieldView {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;  ///< sensor_msgs/PointField: 1 INT8 ... 7 FLOAT32, 8 FLOAT64
  std::uint32_t count = 1;
};

struct PointCloud2View {
  double stamp = 0;  ///< header stamp [s]
  std::string frame_id;
  std::uint32_t height = 0, width = 0, point_step = 0, row_step = 0;
  bool is_bigendian = false;
  std::vector<PointFieldView> fields;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;  ///< bytes at data
};

struct PointCloud2Decode {
  bool ok = false;
  std::string reason;  ///< why not, when !ok
  bool missing_ring = false, missing_time = false;
  std::string time_unusable;  ///< why a time field there was not used, else empty
};

/// The clouds munes writes, in the Velodyne driver's layout: x y z
/// intensity (float32), ring (uint16), then one 4-byte field (a scan's
/// float32 `time`, a map's int32 `floor`), unorganised, little-endian.
inline constexpr std::uint32_t kWrittenPointStep = 22;
std::vector<PointFieldView> written_fields(const char* last_name, std::uint8_t last_datatype);

/// The points in that layout; `last` is the fourth field's member.
template <typename Point, typename Last>
std::vector<std::uint8_t> pack_points(const std::vector<Point>& points, Last Point::*last) {
  static_assert(sizeof(Last) == 4);
  std::vector<std::uint8_t> out(points.size() * kWrittenPointStep);
  std::uint8_t* o = out.data();
  for (const Point& p : points) {
    std::memcpy(o + 0, &p.x, 4);
    std::memcpy(o + 4, &p.y, 4);
    std::memcpy(o + 8, &p.z, 4);
    std::memcpy(o + 12, &p.intensity, 4);
    std::memcpy(o + 16, &p.ring, 2);
    std::memcpy(o + 18, &(p.*last), 4);
    o += kWrittenPointStep;
  }
  return out;
}

/// How a message's bytes are serialised: ROS1's wire format (a ROS1 bag)
/// or CDR (ROS 2: MCAP's `cdr` message encoding, rosbag2's SQLite files).
enum class MessageEncoding { kRos1, kCdr };

/// Parses a serialised sensor_msgs/PointCloud2 into a view pointing into
/// `bytes`, every length checked against `size`: a damaged message is
/// refused with a reason, never read past its end (rosbag's own deserialiser
/// crashed on such bytes). CDR's trailing padding is tolerated.
bool parse_point_cloud2(const std::uint8_t* bytes, std::size_t size, PointCloud2View& out,
                        std::string& reason, MessageEncoding encoding = MessageEncoding::kRos1);

/// The same for a serialised sensor_msgs/FluidPressure.
bool parse_fluid_pressure(const std::uint8_t* bytes, std::size_t size, PressureSample& out,
                          std::string& reason, MessageEncoding encoding = MessageEncoding::kRos1);

/// Fills `scan` from the view. x y z must be there; intensity (or
/// reflectivity), ring (or channel) and time (t, timestamp, time_stamp) are
/// taken when present, of any numeric type: integer times are nanoseconds,
/// times above 1e5 s absolute. The scan is stamped at its first point and
/// times count up from it (a driver stamping at the last packet, as the
/// Velodyne driver does, gives negative times: its stamp moves, the points'
/// absolute times stay); a time span longer than a sweep is not used. A cloud whose fields or rows
/// do not fit in its data is refused with a reason, never read past its end.
PointCloud2Decode decode_point_cloud2(const PointCloud2View& msg, Scan& scan);

}  // namespace munes::io
