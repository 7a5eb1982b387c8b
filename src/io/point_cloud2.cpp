#include "munes/io/point_cloud2.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "munes/io/cdr.hpp"
#include "wire_reader.hpp"

namespace munes::io {
namespace {

// sensor_msgs/PointField datatypes.
enum : std::uint8_t { kInt8 = 1, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::uint32_t field_size(std::uint8_t datatype) {
  switch (datatype) {
    case kInt8:
    case kUint8:
      return 1;
    case kInt16:
    case kUint16:
      return 2;
    case kInt32:
    case kUint32:
    case kFloat32:
      return 4;
    case kFloat64:
      return 8;
    default:
      return 0;
  }
}

template <class T>
double load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);  // unaligned
  return static_cast<double>(v);
}

/// One numeric field of a point, read as double.
struct FieldReader {
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;

  double read(const std::uint8_t* point) const {
    const std::uint8_t* p = point + offset;
    switch (datatype) {
      case kInt8:
        return load<std::int8_t>(p);
      case kUint8:
        return load<std::uint8_t>(p);
      case kInt16:
        return load<std::int16_t>(p);
      case kUint16:
        return load<std::uint16_t>(p);
      case kInt32:
        return load<std::int32_t>(p);
      case kUint32:
        return load<std::uint32_t>(p);
      case kFloat32:
        return load<float>(p);
      default:
        return load<double>(p);
    }
  }
  bool is_integer() const { return datatype != kFloat32 && datatype != kFloat64; }
};

// The first of `names` whose value lies inside a point (64-bit sums: an
// offset near 2^32 must not wrap round into range).
std::optional<FieldReader> find_field(const PointCloud2View& msg,
                                      std::initializer_list<const char*> names) {
  for (const char* name : names)
    for (const PointFieldView& f : msg.fields)
      if (f.name == name && field_size(f.datatype) > 0 &&
          std::uint64_t{f.offset} + field_size(f.datatype) <= msg.point_step)
        return FieldReader{f.offset, f.datatype};
  return std::nullopt;
}

// The bytes the rows span: (height - 1) row steps and one row of points;
// false when that does not fit in the data or the rows overlap.
bool rows_fit(const PointCloud2View& msg) {
  if (msg.height == 0 || msg.width == 0) return true;
  const unsigned __int128 row = static_cast<unsigned __int128>(msg.width) * msg.point_step;
  if (msg.height > 1 && msg.row_step < row) return false;
  const unsigned __int128 span =
      static_cast<unsigned __int128>(msg.height - 1) * msg.row_step + row;
  return span <= msg.size;
}

// ROS1's wire format: little-endian, and std_msgs/Header with a seq.
class Ros1Reader : public WireReader {
 public:
  using WireReader::WireReader;
  // std_msgs/Header: seq, stamp (sec, nsec), frame_id.
  bool header(double& stamp, std::string& frame) {
    std::uint32_t seq = 0, sec = 0, nsec = 0;
    if (!get(seq) || !get(sec) || !get(nsec) || !text(frame)) return false;
    stamp = sec + nsec * 1e-9;
    return true;
  }
};

}  // namespace

namespace {

// One parse for both wire formats: the ROS1 reader and CdrReader have the
// same calls (CDR aligns each field, its header has no seq).
template <typename Reader>
bool parse_cloud(Reader& r, PointCloud2View& out) {
  std::uint32_t fields = 0, data_size = 0;
  std::uint8_t bigendian = 0, dense = 0;
  if (!r.header(out.stamp, out.frame_id) || !r.get(out.height) || !r.get(out.width) ||
      !r.get(fields))
    return false;
  // Each field takes at least 13 bytes: a count beyond what is left is damage.
  if (fields > r.left() / 13) return false;
  out.fields.clear();
  for (std::uint32_t i = 0; i < fields; ++i) {
    PointFieldView f;
    if (!r.text(f.name) || !r.get(f.offset) || !r.get(f.datatype) || !r.get(f.count)) return false;
    out.fields.push_back(std::move(f));
  }
  if (!r.get(bigendian) || !r.get(out.point_step) || !r.get(out.row_step) || !r.get(data_size) ||
      !r.bytes(data_size, &out.data) || !r.get(dense))
    return false;
  out.is_bigendian = bigendian != 0;
  out.size = data_size;
  return true;
}

template <typename Reader>
bool parse_pressure(Reader& r, PressureSample& out) {
  std::string frame;
  return r.header(out.stamp, frame) && r.get(out.pressure_pa) && r.get(out.variance);
}

}  // namespace

std::vector<PointFieldView> written_fields(const char* last_name, std::uint8_t last_datatype) {
  constexpr std::uint8_t kFloat32 = 7, kUint16 = 4;
  return {{"x", 0, kFloat32, 1},    {"y", 4, kFloat32, 1},
          {"z", 8, kFloat32, 1},    {"intensity", 12, kFloat32, 1},
          {"ring", 16, kUint16, 1}, {last_name, 18, last_datatype, 1}};
}

bool parse_point_cloud2(const std::uint8_t* bytes, std::size_t size, PointCloud2View& out,
                        std::string& reason, MessageEncoding encoding) {
  bool ok = false;
  if (encoding == MessageEncoding::kCdr) {
    CdrReader r(bytes, size);
    ok = r.ok() && parse_cloud(r, out);
  } else {
    Ros1Reader r(bytes, size);
    ok = parse_cloud(r, out);
  }
  reason = ok ? "" : "a damaged PointCloud2 message (its lengths run past its end)";
  return ok;
}

bool parse_fluid_pressure(const std::uint8_t* bytes, std::size_t size, PressureSample& out,
                          std::string& reason, MessageEncoding encoding) {
  bool ok = false;
  if (encoding == MessageEncoding::kCdr) {
    CdrReader r(bytes, size);
    ok = r.ok() && parse_pressure(r, out);
  } else {
    Ros1Reader r(bytes, size);
    ok = parse_pressure(r, out);
  }
  reason = ok ? "" : "a damaged FluidPressure message (shorter than its fields)";
  return ok;
}

namespace {

// Our scans are stamped at their first point, per-point times counting up
// from it. The Velodyne driver stamps a scan at its last packet, so its
// times are negative; the absolute time of every point is kept, only the
// origin moves. A span longer than any sweep (a 5 Hz LiDAR's is 0.2 s) is
// a unit misread, not a sweep: deskewing would smear the scan, so its
// times are dropped with the reason.
void start_at_first_point(Scan& scan, PointCloud2Decode& out) {
  constexpr float kLongestSweepS = 1.0f;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (const PointXYZIRT& p : scan.points)
    if (std::isfinite(p.time)) {
      lo = std::min(lo, p.time);
      hi = std::max(hi, p.time);
    }
  if (!(hi >= lo)) return;
  if (hi - lo > kLongestSweepS) {
    scan.has_time = false;
    out.time_unusable = "per-point times span " + std::to_string(hi - lo) +
                        " s, longer than a sweep: not seconds of one sweep, not used";
    for (PointXYZIRT& p : scan.points) p.time = 0;
    return;
  }
  if (lo >= 0) return;
  scan.stamp += lo;
  for (PointXYZIRT& p : scan.points) p.time -= lo;
}

}  // namespace

PointCloud2Decode decode_point_cloud2(const PointCloud2View& msg, Scan& scan) {
  PointCloud2Decode out;
  scan.stamp = msg.stamp;
  scan.frame_id = msg.frame_id;
  scan.points.clear();
  if (msg.is_bigendian) {
    out.reason = "big-endian point clouds are not supported";
    return out;
  }
  if (msg.point_step == 0 || !rows_fit(msg)) {
    out.reason = "point cloud data is shorter than its rows (height, width, point_step, row_step)";
    return out;
  }
  const auto fx = find_field(msg, {"x"}), fy = find_field(msg, {"y"}), fz = find_field(msg, {"z"});
  if (!fx || !fy || !fz) {
    out.reason = "point cloud has no x, y, z fields inside its point_step";
    return out;
  }
  const auto fi = find_field(msg, {"intensity", "reflectivity"});
  const auto fr = find_field(msg, {"ring", "channel"});
  const auto ft = find_field(msg, {"time", "t", "timestamp", "time_stamp"});
  out.missing_ring = !fr;
  out.missing_time = !ft;
  scan.has_ring = fr.has_value();
  scan.has_time = ft.has_value();
  // No points: done (a height of 4e9 rows of width 0 would loop for seconds).
  const std::uint32_t rows = msg.width == 0 ? 0 : msg.height;
  std::optional<double> origin;  // the first absolute per-point time
  scan.points.reserve(static_cast<std::size_t>(msg.width) * rows);
  for (std::uint32_t row = 0; row < rows; ++row) {
    const std::uint8_t* base = msg.data + static_cast<std::size_t>(row) * msg.row_step;
    for (std::uint32_t col = 0; col < msg.width; ++col) {
      const std::uint8_t* p = base + static_cast<std::size_t>(col) * msg.point_step;
      PointXYZIRT q;
      q.x = static_cast<float>(fx->read(p));
      q.y = static_cast<float>(fy->read(p));
      q.z = static_cast<float>(fz->read(p));
      if (fi) q.intensity = static_cast<float>(fi->read(p));
      if (fr) {
        const double r = fr->read(p);
        q.ring = (r >= 0 && r < 65536) ? static_cast<std::uint16_t>(r) : 0;
      }
      if (ft) {
        double t = ft->read(p);
        if (ft->is_integer()) t *= 1e-9;  // Ouster/Nebula: nanoseconds
        if (t > 1e5) {                    // absolute stamps (Hesai; absolute ns)
          if (!origin) origin = t;        // counted from here in double, then float
          t -= *origin;
        }
        q.time = static_cast<float>(t);
      }
      scan.points.push_back(q);
    }
  }
  if (origin) scan.stamp = *origin;
  if (scan.has_time) start_at_first_point(scan, out);
  out.ok = true;
  return out;
}

}  // namespace munes::io
