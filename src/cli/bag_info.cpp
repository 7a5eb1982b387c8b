#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "munes/io/bag.hpp"

namespace munes::cli {

int run_bag_info(const BagInfoOptions& o) {
  const io::BagInfo info = io::read_bag_info(o.path);
  if (o.json) {
    nlohmann::json j;
    j["format"] = "munes.bag_info/1";
    j["path"] = info.path;
    j["size_bytes"] = info.size_bytes;
    j["storage"] = info.storage.format;
    j["compression"] = info.storage.compression;
    if (!info.storage.profile.empty()) j["profile"] = info.storage.profile;
    if (!info.storage.library.empty()) j["library"] = info.storage.library;
    if (!info.storage.ros_distro.empty()) j["ros_distro"] = info.storage.ros_distro;
    j["messages"] = info.messages;
    j["start_s"] = info.start;  // bag receive time of the first and last message
    j["end_s"] = info.end;
    j["duration_s"] = info.duration();
    if (!info.damage.empty()) j["damage"] = info.damage;
    for (const auto& t : info.topics)
      j["topics"].push_back(
          {{"topic", t.topic}, {"type", t.type}, {"count", t.count}, {"rate_hz", t.rate_hz()}});
    std::cout << j.dump(2) << "\n";
    return kOk;
  }
  std::printf("path:        %s\n", info.path.c_str());
  std::printf("size:        %.1f MB\n", info.size_bytes / 1e6);
  std::printf("storage:     %s%s%s\n", info.storage.format.c_str(),
              info.storage.profile.empty() ? "" : ", profile ", info.storage.profile.c_str());
  std::printf("compression: %s\n", info.storage.compression.c_str());
  if (!info.storage.library.empty()) std::printf("written by:  %s\n", info.storage.library.c_str());
  if (!info.storage.ros_distro.empty())
    std::printf("ROS distro:  %s\n", info.storage.ros_distro.c_str());
  std::printf("duration:    %.2f s\n", info.duration());
  std::printf("start:       %.6f\n", info.start);
  std::printf("end:         %.6f\n", info.end);
  std::printf("messages:    %llu\n", static_cast<unsigned long long>(info.messages));
  std::printf("topics:\n");
  for (const auto& t : info.topics)
    std::printf("  %-24s %8llu msgs @ %7.2f Hz : %s\n", t.topic.c_str(),
                static_cast<unsigned long long>(t.count), t.rate_hz(), t.type.c_str());
  if (!info.damage.empty()) std::fprintf(stderr, "warning: %s\n", info.damage.c_str());
  return kOk;
}

}  // namespace munes::cli
