// Reading a recording's scans and pressure through our checked readers
// (recording.hpp: ROS1 bags, MCAP); rosbag_storage only writes.
#include <filesystem>
#include <map>

#include "munes/core/error.hpp"
#include "munes/io/bag.hpp"
#include "munes/io/point_cloud2.hpp"
#include "munes/io/recording.hpp"

namespace munes::io {
namespace {

bool decodable(const BagConnection& c) {
  return c.encoding_name == "ros1" || c.encoding_name == "cdr";
}

}  // namespace

BagInfo read_bag_info(const std::string& path) {
  const std::unique_ptr<RecordingFile> recording = open_recording(path);
  RecordingFile& bag = *recording;
  BagInfo info;
  info.path = path;
  info.storage = bag.storage();
  // A bag folder's size is its files'.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    for (const auto& e : std::filesystem::directory_iterator(path, ec))
      if (e.is_regular_file(ec)) info.size_bytes += e.file_size(ec);
  } else {
    info.size_bytes = std::filesystem::file_size(path, ec);
  }
  std::map<std::string, BagTopicInfo> topics;
  bool first = true;
  for (const BagConnection& c : bag.connections()) {
    BagTopicInfo& t = topics[c.topic];
    t.topic = c.topic;
    if (t.type.empty()) t.type = c.type;
    const RecordingFile::TopicCount n = bag.count(c.id);
    if (n.count == 0) continue;
    t.first_stamp = t.count ? std::min(t.first_stamp, n.first_s) : n.first_s;
    t.last_stamp = t.count ? std::max(t.last_stamp, n.last_s) : n.last_s;
    t.count += n.count;
    info.messages += n.count;
    info.start = first ? n.first_s : std::min(info.start, n.first_s);
    info.end = first ? n.last_s : std::max(info.end, n.last_s);
    first = false;
  }
  for (auto& [name, t] : topics) info.topics.push_back(t);
  info.damage = bag.damage().summary();
  return info;
}

BagReadReport read_bag(const std::string& path, const BagReadOptions& options,
                       const std::function<void(const Scan&)>& on_scan,
                       const std::function<void(const PressureSample&)>& on_pressure) {
  const std::unique_ptr<RecordingFile> recording = open_recording(path);
  RecordingFile& bag = *recording;
  BagReadReport report;
  bool warned_ring = false, warned_time = false;
  Scan scan;
  // A topic recorded only with another type is a wrong --*-topic, said once.
  const auto check_type = [&](const std::string& topic, const char* type, const char* option) {
    std::string other;
    for (const BagConnection& c : bag.connections()) {
      if (c.topic != topic) continue;
      if (ros1_type_name(c.type) == type) return;
      other = c.type;
    }
    if (!other.empty())
      throw InputError(std::string(option) + " " + topic + " is " + other + " in bag '" + path +
                       "', not " + type);
  };
  if (on_scan) check_type(options.scan_topic, "sensor_msgs/PointCloud2", "--scan-topic");
  if (on_pressure)
    check_type(options.pressure_topic, "sensor_msgs/FluidPressure", "--pressure-topic");
  const auto want = [&](const BagConnection& c) {
    return (on_scan && c.topic == options.scan_topic) ||
           (on_pressure && c.topic == options.pressure_topic);
  };
  // A message that does not decode (another type on the topic, damaged
  // bytes) is skipped and counted; the rest is still read.
  const auto skip = [&](double t, const std::string& why) {
    if (report.skipped_messages++ == 0)
      report.warnings.push_back("skipped a message at " + std::to_string(t) + " s: " + why);
  };
  bag.read(want, [&](const BagMessage& m) {
    std::string why;
    const BagConnection& c = *m.connection;
    if (!decodable(c))
      return skip(m.time_s, "message encoding '" + c.encoding_name + "', not ros1 or cdr");
    const std::string type = ros1_type_name(c.type);
    if (c.topic == options.scan_topic && on_scan) {
      PointCloud2View view;
      if (type != "sensor_msgs/PointCloud2")
        return skip(m.time_s, "type " + c.type + ", not sensor_msgs/PointCloud2");
      if (!parse_point_cloud2(m.data, m.size, view, why, c.encoding)) return skip(m.time_s, why);
      // The header's stamp times the scan; a driver that leaves it unset
      // gets the recorder's.
      if (view.stamp == 0) view.stamp = m.time_s;
      const PointCloud2Decode decoded = decode_point_cloud2(view, scan);
      if (!decoded.ok) return skip(m.time_s, decoded.reason);
      if (decoded.missing_ring && !warned_ring) {
        report.warnings.push_back(options.scan_topic + " has no ring field");
        warned_ring = true;
      }
      if (decoded.missing_time && !warned_time) {
        report.warnings.push_back(options.scan_topic + " has no per-point time field");
        warned_time = true;
      }
      if (!decoded.time_unusable.empty() && !warned_time) {
        report.warnings.push_back(options.scan_topic + ": " + decoded.time_unusable);
        warned_time = true;
      }
      ++report.scans;
      on_scan(scan);
    } else if (on_pressure) {
      PressureSample s;
      if (type != "sensor_msgs/FluidPressure")
        return skip(m.time_s, "type " + c.type + ", not sensor_msgs/FluidPressure");
      if (!parse_fluid_pressure(m.data, m.size, s, why, c.encoding)) return skip(m.time_s, why);
      if (s.stamp == 0) s.stamp = m.time_s;
      ++report.pressure_samples;
      on_pressure(s);
    }
  });
  if (const std::string d = bag.damage().summary(); !d.empty()) report.warnings.push_back(d);
  report.skipped_messages += bag.damage().skipped_records;
  return report;
}

}  // namespace munes::io
