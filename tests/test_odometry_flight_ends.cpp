// Down one storey by a stairwell whose mid landing is walled: a VLP-16
// 0.75 m up sees neither the landing's floor nor the treads below while
// level, so z is the prediction's there. The simulator's body eases into its
// pitch over a flight's first 0.3 m while its feet follow the flight from the
// edge (sim/motion.cpp), so it sets off 3 cm down still level, and its
// sensor drops 2.6 cm on its mast as it pitches. Measured on these two runs
// before the prediction modelled the feet (the sensor taken for the pivot,
// no flight start): 0.047 and 0.051 m of error over the 3.64 m.
#include <gtest/gtest.h>

#include <algorithm>

#include "munes/eval/odometry_evaluation.hpp"
#include "munes/odometry/lidar_odometry.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/simulate.hpp"

using namespace munes;
using namespace munes::odometry;

namespace {

/// Two storeys of building1's stairwell beside a corridor and one room.
constexpr const char* kTwoStoreys = R"(
name: two-storeys
floors: {count: 2, lowest: 0, height: 3.64, slab_thickness: 0.2}
footprint: [0, 0, 14, 10]
wall_thickness: 0.2
spaces:
  - {name: corridor, kind: corridor, rect: [0.2, 6.0, 13.8, 9.8]}
  - {name: R01, kind: room, rect: [4.2, 0.2, 10.6, 6.0], doors: [{side: north, at: 2.5}]}
clutter:
  - {name: table01, rect: [6.0, 2.0, 8.5, 3.5], height: 0.75}
  - {name: pillar1, rect: [8.0, 9.4, 8.4, 9.8], height: 0}
stairwells:
  - {name: S1, rect: [1.0, 0.5, 3.6, 5.8], up: -y, rise: 0.17, tread: 0.28, floor_landing: 1.4}
)";

/// Worst error of the storey's altitude change over the run's stairs [m].
double stairs_dz_error(int seed, const OdometryConfig& config) {
  const sim::BuildingSpec spec = sim::parse_building_yaml(kTwoStoreys, "two storeys");
  LidarOdometry odometry(config);
  sim::SimulationSink sink;
  sink.on_scan = [&](const Scan& scan) { odometry.process(scan); };
  sim::SimulationConfig simulation;
  simulation.scenario = "stairs";
  simulation.seed = seed;
  const sim::SimulationResult run = sim::simulate(spec, simulation, sink);
  const auto metrics =
      eval::odometry_metrics(Trajectory(run.ground_truth), Trajectory(odometry.trajectory()),
                             run.motion.segments, run.epoch);
  EXPECT_EQ(metrics.stairs_dz_errors_m.size(), 1u);
  double worst = 0;
  for (const double e : metrics.stairs_dz_errors_m) worst = std::max(worst, e);
  return worst;
}

}  // namespace

TEST(FlightEnds, OneStoreyDownByAWalledLanding) {
  // 0.026 and 0.024 m measured.
  for (const int seed : {1, 2}) EXPECT_LT(stairs_dz_error(seed, OdometryConfig{}), 0.035) << seed;
}
