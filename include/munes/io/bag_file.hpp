#pragma once
// A checked reader of the ROS bag format 2.0 (wiki.ros.org/Bags/Format/2.0),
// ROS-free. rosbag_storage trusts the lengths it reads and crashed on a few
// changed bytes, so reading is ours: every length is checked against the
// file's real size before a byte is copied, a damaged record or chunk is
// skipped and counted and the rest of the file still read, and the bag's
// index is a shortcut, never a requirement (a recorder killed before it
// wrote the index leaves a bag that still reads).
#include <memory>
#include <string>

#include "munes/io/recording.hpp"

namespace munes::io {

class BagFile final : public RecordingFile {
 public:
  /// Reads the bag's structure (record heads, connections, the index or a
  /// scan of the chunks where it is missing or damaged). Throws InputError
  /// for a file that is not a ROS bag 2.0.
  explicit BagFile(std::unique_ptr<ByteSource> source, std::string name = "bag");
  ~BagFile();
  BagFile(const BagFile&) = delete;
  BagFile& operator=(const BagFile&) = delete;

  const std::vector<BagConnection>& connections() const override;
  TopicCount count(std::uint32_t connection_id) const override;
  std::uint64_t message_count() const override;
  /// In receive-time order (file order among equal times).
  void read(const std::function<bool(const BagConnection&)>& want,
            const std::function<void(const BagMessage&)>& on_message) override;
  const BagDamage& damage() const override;
  StorageInfo storage() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace munes::io
