#pragma once
// rosbag2's bag folder: the storage files and a `metadata.yaml` describing
// them (version, storage, duration, topics with their types and counts,
// the files), as `ros2 bag record` leaves it.
#include <string>
#include <vector>

namespace munes::io {

/// Writes `<folder>/metadata.yaml` for the recordings `files` (names
/// relative to the folder, in order), read back for their topics, types,
/// counts and times. Version 5 (Humble's, which every later release reads).
void write_rosbag2_metadata(const std::string& folder, const std::vector<std::string>& files);

}  // namespace munes::io
