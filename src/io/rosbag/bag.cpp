// ROS1 bag adapter, compiled as C++17 (ROS1 message headers are not C++20).
#include "munes/io/bag.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Path.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/FluidPressure.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>
#include <std_msgs/Int32.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>

#include "munes/core/error.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/input_file.hpp"
#include "munes/io/point_cloud2.hpp"

namespace munes::io {
namespace fs = std::filesystem;

namespace {

ros::Time to_ros(double stamp) {
  if (!(stamp >= 0) || !std::isfinite(stamp)) stamp = 0;
  const double sec = std::floor(stamp);
  auto nsec = static_cast<std::uint32_t>(std::llround((stamp - sec) * 1e9));
  auto s = static_cast<std::uint32_t>(sec);
  if (nsec >= 1000000000u) {
    nsec -= 1000000000u;
    ++s;
  }
  return ros::Time(s, nsec);
}

std::string bag_error(const std::string& path, const std::exception& e) {
  std::string what = e.what();
  for (char& c : what)
    if (c == '\n') c = ' ';
  return "cannot read bag '" + path + "': " + what;
}

void check_readable(const std::string& path) { check_input_file(path, "bag '" + path + "'"); }

}  // namespace

// ------------------------------------------------------------------ info

BagInfo read_bag_info(const std::string& path) {
  check_readable(path);
  BagInfo info;
  info.path = path;
  info.size_bytes = fs::file_size(path);
  try {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    std::map<std::string, BagTopicInfo> topics;
    for (const rosbag::ConnectionInfo* c : view.getConnections()) {
      auto& t = topics[c->topic];
      t.topic = c->topic;
      t.type = c->datatype;
    }
    bool first = true;
    for (const rosbag::MessageInstance& m : view) {
      const double stamp = m.getTime().toSec();
      auto& t = topics[m.getTopic()];
      if (t.count == 0) t.first_stamp = stamp;
      t.last_stamp = stamp;
      ++t.count;
      ++info.messages;
      if (first) info.start = stamp;
      first = false;
      info.end = std::max(info.end, stamp);
    }
    for (auto& [name, t] : topics) info.topics.push_back(t);
    bag.close();
  } catch (const std::exception& e) {
    throw InputError(bag_error(path, e));
  }
  return info;
}

// ------------------------------------------------------------------ writer

struct BagWriter::Impl {
  std::string path;
  std::string part;
  rosbag::Bag bag;
  bool open = false;
  std::uint32_t scan_seq = 0;
  std::uint32_t pressure_seq = 0;
};

BagWriter::BagWriter(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->part = path + ".part";
  check_output_file(path, {}, "bag");
  try {
    impl_->bag.open(impl_->part, rosbag::bagmode::Write);
  } catch (const std::exception& e) {
    throw InputError("cannot write bag '" + path + "': " + e.what());
  }
  impl_->open = true;
}

BagWriter::~BagWriter() {
  if (impl_ && impl_->open) {
    try {
      impl_->bag.close();
    } catch (...) {
    }
    std::error_code ec;
    fs::remove(impl_->part, ec);
  }
}

namespace {

// The connection header a latched publisher sends. A header given to
// Bag::write replaces the one it would write, so it carries the type too.
template <typename Message>
boost::shared_ptr<ros::M_string> latched_header() {
  auto h = boost::make_shared<ros::M_string>();
  (*h)["type"] = ros::message_traits::datatype<Message>();
  (*h)["md5sum"] = ros::message_traits::md5sum<Message>();
  (*h)["message_definition"] = ros::message_traits::definition<Message>();
  (*h)["latching"] = "1";
  (*h)["callerid"] = "/munes";
  return h;
}

geometry_msgs::Pose to_pose(const StampedPose& p) {
  geometry_msgs::Pose out;
  out.position.x = p.position.x();
  out.position.y = p.position.y();
  out.position.z = p.position.z();
  out.orientation.x = p.orientation.x();
  out.orientation.y = p.orientation.y();
  out.orientation.z = p.orientation.z();
  out.orientation.w = p.orientation.w();
  return out;
}

sensor_msgs::PointField point_field(const char* name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

// An unorganised cloud of n points, x y z intensity (float32) ring (uint16)
// and one more 4-byte field: point_step 22, data sized, to be filled.
sensor_msgs::PointCloud2 cloud_message(double stamp, const std::string& frame, std::size_t n,
                                       const char* last_field, std::uint8_t last_type) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = to_ros(stamp);
  msg.header.frame_id = frame;
  msg.height = 1;
  msg.width = static_cast<std::uint32_t>(n);
  using F = sensor_msgs::PointField;
  msg.fields = {point_field("x", 0, F::FLOAT32),    point_field("y", 4, F::FLOAT32),
                point_field("z", 8, F::FLOAT32),    point_field("intensity", 12, F::FLOAT32),
                point_field("ring", 16, F::UINT16), point_field(last_field, 18, last_type)};
  msg.is_bigendian = false;
  msg.point_step = 22;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data.resize(static_cast<std::size_t>(msg.row_step));
  return msg;
}

// One point in cloud_message's layout.
template <typename Point, typename Last>
std::uint8_t* put_point(std::uint8_t* out, const Point& p, const Last& last) {
  std::memcpy(out + 0, &p.x, 4);
  std::memcpy(out + 4, &p.y, 4);
  std::memcpy(out + 8, &p.z, 4);
  std::memcpy(out + 12, &p.intensity, 4);
  std::memcpy(out + 16, &p.ring, 2);
  std::memcpy(out + 18, &last, 4);
  return out + 22;
}

}  // namespace

void BagWriter::write_scan(const std::string& topic, const Scan& scan) {
  write_scan(topic, scan, scan.stamp);
}

void BagWriter::write_scan(const std::string& topic, const Scan& scan, double receive_stamp) {
  sensor_msgs::PointCloud2 msg = cloud_message(scan.stamp, scan.frame_id, scan.points.size(),
                                               "time", sensor_msgs::PointField::FLOAT32);
  msg.header.seq = impl_->scan_seq++;
  std::uint8_t* out = msg.data.data();
  for (const PointXYZIRT& p : scan.points) out = put_point(out, p, p.time);
  impl_->bag.write(topic, to_ros(receive_stamp), msg);
}

void BagWriter::write_pressure(const std::string& topic, const PressureSample& sample,
                               const std::string& frame_id) {
  sensor_msgs::FluidPressure msg;
  msg.header.stamp = to_ros(sample.stamp);
  msg.header.frame_id = frame_id;
  msg.header.seq = impl_->pressure_seq++;
  msg.fluid_pressure = sample.pressure_pa;
  msg.variance = sample.variance;
  impl_->bag.write(topic, msg.header.stamp, msg);
}

template <typename Message>
static void write_message(rosbag::Bag& bag, const std::string& topic, const ros::Time& t,
                          const Message& msg, bool latched) {
  if (latched)
    bag.write(topic, t, msg, latched_header<Message>());
  else
    bag.write(topic, t, msg);
}

void BagWriter::write_map_cloud(const std::string& topic, double stamp,
                                const std::vector<MapPoint>& points, bool latched) {
  sensor_msgs::PointCloud2 msg =
      cloud_message(stamp, "map", points.size(), "floor", sensor_msgs::PointField::INT32);
  std::uint8_t* out = msg.data.data();
  for (const MapPoint& p : points) out = put_point(out, p, p.floor);
  write_message(impl_->bag, topic, msg.header.stamp, msg, latched);
}

void BagWriter::write_pose(const std::string& topic, const StampedPose& pose) {
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = to_ros(pose.stamp);
  msg.header.frame_id = "map";
  msg.pose = to_pose(pose);
  impl_->bag.write(topic, msg.header.stamp, msg);
}

void BagWriter::write_int(const std::string& topic, double stamp, int value) {
  std_msgs::Int32 msg;
  msg.data = value;
  impl_->bag.write(topic, to_ros(stamp), msg);
}

void BagWriter::write_text(const std::string& topic, double stamp, const std::string& text,
                           bool latched) {
  std_msgs::String msg;
  msg.data = text;
  write_message(impl_->bag, topic, to_ros(stamp), msg, latched);
}

void BagWriter::write_markers(const std::string& topic, double stamp,
                              const std::vector<Marker>& markers, bool latched) {
  visualization_msgs::MarkerArray msg;
  for (const Marker& m : markers) {
    visualization_msgs::Marker v;
    v.header.stamp = to_ros(stamp);
    v.header.frame_id = "map";
    v.ns = m.ns;
    v.id = m.id;
    v.type = m.cylinder ? visualization_msgs::Marker::CYLINDER : visualization_msgs::Marker::CUBE;
    v.action = visualization_msgs::Marker::ADD;
    v.pose.position.x = m.x;
    v.pose.position.y = m.y;
    v.pose.position.z = m.z;
    v.pose.orientation.z = std::sin(m.yaw_rad / 2);
    v.pose.orientation.w = std::cos(m.yaw_rad / 2);
    v.scale.x = m.size_x;
    v.scale.y = m.size_y;
    v.scale.z = m.size_z;
    v.color.r = m.r;
    v.color.g = m.g;
    v.color.b = m.b;
    v.color.a = m.a;
    msg.markers.push_back(v);
  }
  write_message(impl_->bag, topic, to_ros(stamp), msg, latched);
}

void BagWriter::write_path(const std::string& topic, double stamp,
                           const std::vector<StampedPose>& poses, bool latched) {
  nav_msgs::Path msg;
  msg.header.stamp = to_ros(stamp);
  msg.header.frame_id = "map";
  for (const StampedPose& p : poses) {
    geometry_msgs::PoseStamped ps;
    ps.header.stamp = to_ros(p.stamp);
    ps.header.frame_id = "map";
    ps.pose = to_pose(p);
    msg.poses.push_back(ps);
  }
  write_message(impl_->bag, topic, msg.header.stamp, msg, latched);
}

void BagWriter::close() {
  if (!impl_->open) return;
  try {
    impl_->bag.close();
  } catch (const std::exception& e) {
    impl_->open = false;
    std::error_code ec;
    fs::remove(impl_->part, ec);
    throw InputError("cannot finish bag '" + impl_->path + "': " + e.what());
  }
  impl_->open = false;
  std::error_code ec;
  fs::rename(impl_->part, impl_->path, ec);
  if (ec) throw InputError("cannot write bag '" + impl_->path + "': " + ec.message());
}

// ------------------------------------------------------------------ reader

namespace {

// A message's bytes as the bag stores them, for the ROS-free, bounds-checked
// parsers (point_cloud2.hpp): rosbag's deserialiser trusts the lengths it
// reads and crashed on damaged bytes. A length beyond the file is damage.
bool serialized(const rosbag::MessageInstance& m, const char* type, std::uintmax_t file_size,
                std::vector<std::uint8_t>& out) {
  if (m.getDataType() != type) return false;  // another type on the topic
  try {
    const std::uint32_t n = m.size();
    if (n > file_size) return false;
    out.resize(n);
    ros::serialization::OStream stream(out.data(), n);
    m.write(stream);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

BagReadReport read_bag(const std::string& path, const BagReadOptions& options,
                       const std::function<void(const Scan&)>& on_scan,
                       const std::function<void(const PressureSample&)>& on_pressure) {
  check_readable(path);
  BagReadReport report;
  bool warned_ring = false, warned_time = false;
  try {
    rosbag::Bag bag;
    bag.open(path, rosbag::bagmode::Read);
    std::vector<std::string> topics;
    if (on_scan) topics.push_back(options.scan_topic);
    if (on_pressure) topics.push_back(options.pressure_topic);
    rosbag::View view(bag, rosbag::TopicQuery(topics));
    const std::uintmax_t file_size = fs::file_size(path);
    std::vector<std::uint8_t> raw;
    Scan scan;
    for (const rosbag::MessageInstance& m : view) {
      if (on_scan && m.getTopic() == options.scan_topic) {
        // A message that does not deserialise (another type on the topic,
        // damaged bytes) is skipped and counted; the rest is still read.
        PointCloud2View view;
        std::string why;
        if (!serialized(m, "sensor_msgs/PointCloud2", file_size, raw) ||
            !parse_point_cloud2(raw.data(), raw.size(), view, why)) {
          ++report.skipped_messages;
          continue;
        }
        const PointCloud2Decode decoded = decode_point_cloud2(view, scan);
        const bool no_ring = decoded.missing_ring, no_time = decoded.missing_time;
        if (!decoded.ok) {
          ++report.skipped_messages;
          report.warnings.push_back("skipped a scan at " + std::to_string(m.getTime().toSec()) +
                                    ": " + decoded.reason);
          continue;
        }
        if (no_ring && !warned_ring) {
          report.warnings.push_back(options.scan_topic + " has no ring field");
          warned_ring = true;
        }
        if (no_time && !warned_time) {
          report.warnings.push_back(options.scan_topic + " has no per-point time field");
          warned_time = true;
        }
        ++report.scans;
        on_scan(scan);
      } else if (on_pressure && m.getTopic() == options.pressure_topic) {
        PressureSample s;
        std::string why;
        if (!serialized(m, "sensor_msgs/FluidPressure", file_size, raw) ||
            !parse_fluid_pressure(raw.data(), raw.size(), s, why)) {
          ++report.skipped_messages;
          continue;
        }
        ++report.pressure_samples;
        on_pressure(s);
      }
    }
    bag.close();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(bag_error(path, e));
  }
  return report;
}

}  // namespace munes::io
