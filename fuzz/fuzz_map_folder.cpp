// A map folder's JSON and CSV files: a sound folder is written once, then
// the first byte picks the file the rest of the input replaces.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "fuzz_input.hpp"
#include "munes/io/map_folder.hpp"

namespace {

const std::string& sound_folder() {
  static const std::string dir = [] {
    const std::string d = "/tmp/munes_fuzz_map_" + std::to_string(::getpid());
    munes::io::MapFolder m;
    m.map = {{1, 2, 0, 10, 0, 1}, {2, 2, 0, 10, 1, 1}};
    m.ground = m.map;
    m.transitions = {{10, 20, 1, 2, 3.6, "elevator"}};
    munes::io::MapElevator e;
    e.id = "E0";
    e.floors_served = {1, 2};
    e.z_max = 3.6;
    m.elevators = {e};
    m.stairs = {{"S0", 0, 0, 2, 4, 1, 2, 30, 60}};
    m.floors = {{1, 0.0, 0.0, 3, 0.1}, {2, 3.6, 3.6, 4, 0.2}};
    m.altitude = {{0.0, 101325.0, 0.0, 1}, {1.0, 101324.0, 0.1, 1}};
    munes::io::write_map_folder(d, m);
    return d;
  }();
  return dir;
}

constexpr const char* kFiles[] = {"transitions.json", "elevators.json", "stairs.json",
                                  "floors.json", "altitude.csv"};

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

// The sound folder is written once and removed at exit; with
// MUNES_FUZZ_SEEDS set, its files (each after the byte naming it) are the
// seeds scripts/fuzz starts from.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::string& dir = sound_folder();
  std::atexit([] { std::filesystem::remove_all(sound_folder()); });
  if (const char* seeds = std::getenv("MUNES_FUZZ_SEEDS"))
    for (char i = 0; i < 5; ++i)
      std::ofstream(std::string(seeds) + "/" + kFiles[int(i)], std::ios::binary)
          << i << contents(dir + "/" + kFiles[int(i)]);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string& dir = sound_folder();
  const std::string path = dir + "/" + kFiles[data[0] % 5];
  const std::string saved = contents(path);
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data + 1), size - 1);
  munes::fuzz::expect_input_error_at_most([&] { munes::io::read_map_folder(dir); });
  std::ofstream(path, std::ios::binary)
      .write(saved.data(), static_cast<std::streamsize>(saved.size()));
  return 0;
}
