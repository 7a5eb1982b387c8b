#pragma once
// A checked reader of MCAP (mcap.dev/spec, major version 0), the storage
// rosbag2 writes by default since ROS 2 Iron. The data section is walked
// record by record (chunk contents skipped, their message indexes read),
// so a file without summary or index (a recorder killed) reads as well as
// a finished one; the summary supplies the schemas and channels repeated
// there and where chunks start, to find the next one after damage. Chunks
// may be uncompressed, zstd or lz4; a CRC of 0 means none, any other must
// match. A damaged record or chunk is skipped and counted.
#include <memory>
#include <string>
#include <string_view>

#include "munes/io/recording.hpp"

namespace munes::io {

inline constexpr std::string_view kMcapMagic{"\x89MCAP0\r\n", 8};

class McapFile final : public RecordingFile {
 public:
  /// Throws InputError for a file that does not begin with MCAP's magic or
  /// holds no readable record.
  explicit McapFile(std::unique_ptr<ByteSource> source, std::string name = "mcap");
  ~McapFile() override;
  McapFile(const McapFile&) = delete;
  McapFile& operator=(const McapFile&) = delete;

  const std::vector<BagConnection>& connections() const override;
  TopicCount count(std::uint32_t connection_id) const override;
  std::uint64_t message_count() const override;
  /// In log-time order (file order among equal times).
  void read(const std::function<bool(const BagConnection&)>& want,
            const std::function<void(const BagMessage&)>& on_message) override;
  const BagDamage& damage() const override;
  StorageInfo storage() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace munes::io
