#pragma once
// TUM RGB-D trajectory files: one pose a line, `time x y z qx qy qz qw`,
// lines starting with '#' are comments.
#include <string>
#include <vector>

#include "munes/core/trajectory.hpp"

namespace munes::io {

/// Reads a TUM file; quaternions are normalised. An empty file (or only
/// comments) gives an empty trajectory. Throws InputError naming the path
/// and line for a missing file, a line without 8 numbers, a non-finite value
/// or a zero quaternion.
Trajectory read_tum(const std::string& path);

/// Writes poses in the given order atomically (temporary + rename), every
/// number in its shortest form that reads back to the same double.
void write_tum(const std::string& path, const std::vector<StampedPose>& poses);

}  // namespace munes::io
