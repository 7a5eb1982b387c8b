#include "munes/io/rosbag2_metadata.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "munes/io/atomic_file.hpp"
#include "munes/io/bag.hpp"

namespace munes::io {
namespace {

long long ns(double s) { return std::llround(s * 1e9); }

}  // namespace

void write_rosbag2_metadata(const std::string& folder, const std::vector<std::string>& files) {
  struct Topic {
    std::string type;
    std::uint64_t count = 0;
  };
  std::map<std::string, Topic> topics;
  std::ostringstream listed;
  std::uint64_t messages = 0;
  double start = 0, end = 0;
  std::string storage = "mcap";
  for (std::size_t i = 0; i < files.size(); ++i) {
    const BagInfo info = read_bag_info(folder + "/" + files[i]);
    storage = info.storage.format;
    for (const BagTopicInfo& t : info.topics) {
      topics[t.topic].type = t.type;
      topics[t.topic].count += t.count;
    }
    if (info.messages) {
      start = messages ? std::min(start, info.start) : info.start;
      end = messages ? std::max(end, info.end) : info.end;
    }
    messages += info.messages;
    listed << "    - path: " << files[i]
           << "\n      starting_time:\n        nanoseconds_since_epoch: " << ns(info.start)
           << "\n      duration:\n        nanoseconds: " << ns(info.end) - ns(info.start)
           << "\n      message_count: " << info.messages << "\n";
  }
  std::ostringstream y;
  y << "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: " << storage
    << "\n  duration:\n    nanoseconds: " << ns(end) - ns(start)
    << "\n  starting_time:\n    nanoseconds_since_epoch: " << ns(start)
    << "\n  message_count: " << messages << "\n  topics_with_message_count:\n";
  for (const auto& [name, t] : topics)
    y << "    - topic_metadata:\n        name: " << name << "\n        type: " << t.type
      << "\n        serialization_format: cdr\n        offered_qos_profiles: \"\"\n"
      << "      message_count: " << t.count << "\n";
  y << "  compression_format: \"\"\n  compression_mode: \"\"\n  relative_file_paths:\n";
  for (const std::string& f : files) y << "    - " << f << "\n";
  y << "  files:\n" << listed.str();
  write_file_atomically(folder + "/metadata.yaml", y.str());
}

}  // namespace munes::io
