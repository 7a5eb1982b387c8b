#pragma once
// `munes map`'s pipeline on a bag, for `munes map` and `munes demo`.
#include "commands.hpp"
#include "munes/io/bag.hpp"
#include "munes/mapping/mapper.hpp"

namespace munes::cli {

struct MappedRecording {
  mapping::MapResult result;  ///< folder.summary_json filled
  io::BagReadReport bag;
  double wall_s = 0, recording_s = 0;
  bool interrupted = false;  ///< SIGINT or SIGTERM: the scans read so far were mapped
};

/// The mapping configuration the options ask for.
mapping::MappingConfig mapping_config(const MapOptions& o);

/// Reads o.bag (warnings on stderr, progress unless o.quiet) and maps it.
MappedRecording map_recording(const MapOptions& o, const mapping::MappingConfig& config);

}  // namespace munes::cli
