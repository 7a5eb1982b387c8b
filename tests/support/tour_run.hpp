#pragma once
// building1's tour (floors 1 -> 2 by stairs, back by elevator), simulated at a
// coarse azimuth with its ground-truth map folder, then mapped by `munes map`
// from its first true pose: the one recording that the end-to-end tests of
// `map`, the navigation map and the report share, because simulating and
// mapping it is most of their time. Under CTest the fixture `tour` makes it
// once per run (tests/prepare_tour.cpp) and names its folder in
// MUNES_TEST_TOUR; a test binary run by hand makes its own. Tests only read it.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "munes/io/tum.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"

namespace munes::test {

struct TourRun {
  std::filesystem::path dir;
  /// `munes simulate`'s folder: run.bag, groundtruth.tum, segments.json.
  std::filesystem::path recording() const { return dir / "recording"; }
  std::filesystem::path bag() const { return recording() / "run.bag"; }
  std::filesystem::path groundtruth() const { return recording() / "groundtruth.tum"; }
  /// The simulator's ground-truth map folder (--map-out).
  std::filesystem::path truth() const { return dir / "truth"; }
  /// `munes map`'s folder, and the result bag it wrote.
  std::filesystem::path map() const { return dir / "map"; }
  std::filesystem::path result_bag() const { return dir / "result.bag"; }
};

/// The first ground-truth pose of a recording as --initial-pose takes it
/// (x,y,z,roll,pitch,yaw in degrees; the robot starts level).
inline std::string initial_pose(const std::filesystem::path& groundtruth_tum) {
  const StampedPose p = io::read_tum(groundtruth_tum.string()).poses().front();
  const Eigen::Vector3d x = p.orientation.toRotationMatrix().col(0);
  std::ostringstream s;
  s.precision(12);
  s << p.position.x() << "," << p.position.y() << "," << p.position.z() << ",0,0,"
    << std::atan2(x.y(), x.x()) * 180 / M_PI;
  return s.str();
}

/// Makes the tour in `dir` (emptied first) and marks it complete last;
/// "" when it is made, else what failed with the command's output.
inline std::string prepare_tour(const std::filesystem::path& dir) {
  const TourRun run{dir};
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const CliRun sim = run_cli(
      "simulate -q --scenario tour --building building1 --seed 1 --azimuth-step 0.8 --out " +
      run.recording().string() + " --map-out " + run.truth().string());
  if (sim.code != 0) return "simulate exited " + std::to_string(sim.code) + ": " + sim.out;
  const CliRun map = run_cli("map -q --bag " + run.bag().string() + " --out " + run.map().string() +
                             " --start-floor 1 --initial-pose " + initial_pose(run.groundtruth()) +
                             " --out-bag " + run.result_bag().string());
  if (map.code != 0) return "map exited " + std::to_string(map.code) + ": " + map.out;
  std::ofstream(dir / "complete") << "made by tests/support/tour_run.hpp\n";
  return "";
}

/// The shared tour: CTest's fixture, or one made for this process.
inline const TourRun& tour_run() {
  static const TourRun run = [] {
    if (const char* shared = std::getenv("MUNES_TEST_TOUR")) {
      const TourRun r{shared};
      if (!std::filesystem::exists(r.dir / "complete"))
        throw std::runtime_error("the fixture `tour` did not make " + r.dir.string());
      return r;
    }
    const TourRun r{scratch_dir("tour") / "tour"};
    if (const std::string failed = prepare_tour(r.dir); !failed.empty())
      throw std::runtime_error(failed);
    return r;
  }();
  return run;
}

}  // namespace munes::test
