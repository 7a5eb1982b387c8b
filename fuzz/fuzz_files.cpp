// The file readers: the first byte picks the format, the rest is the file.
#include "fuzz_input.hpp"
#include "munes/io/pcd.hpp"
#include "munes/io/pressure_csv.hpp"
#include "munes/io/tum.hpp"
#include "munes/voxel/voxel_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string path = munes::fuzz::as_file(data + 1, size - 1, ".in");
  munes::fuzz::expect_input_error_at_most([&] {
    switch (data[0] % 4) {
      case 0:
        munes::io::read_pcd(path);
        break;
      case 1:
        munes::io::read_tum(path);
        break;
      case 2: {
        munes::io::PressureCsvOptions options;
        munes::io::read_pressure_csv(path, options);
        break;
      }
      default:
        munes::voxel::read_voxel_csv(path, {0.5, 0.5, 0.5});
    }
  });
  return 0;
}
