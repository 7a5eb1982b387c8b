// The building specs of bench/buildings/ (measured beside the presets, tuned
// on by no one): each one loads and hosts a tour through all its floors, up
// and down, by stairs and by elevator.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"
#include "munes/sim/scenario.hpp"

using namespace munes;
namespace fs = std::filesystem;

TEST(BenchBuildings, EachHostsATourThroughEveryFloorByStairsAndElevator) {
  std::size_t specs = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(MUNES_SOURCE_DIR) / "bench/buildings")) {
    if (entry.path().extension() != ".yaml") continue;
    ++specs;
    SCOPED_TRACE(entry.path().string());
    const sim::BuildingSpec spec = sim::load_building(entry.path().string());
    const sim::Motion tour = sim::plan_scenario(spec, sim::build_geometry(spec), "tour", 1);
    std::set<int> floors;
    std::set<std::string> kinds;
    for (const sim::MotionSegment& s : tour.segments) {
      kinds.insert(s.kind);
      if (s.kind == "floor") floors.insert(s.floor);
    }
    EXPECT_EQ(floors.size(), static_cast<std::size_t>(spec.floor_count));
    EXPECT_EQ(kinds, (std::set<std::string>{"floor", "stairs", "elevator"}));
    EXPECT_EQ(tour.segments.front().floor, tour.segments.back().floor);  // and back down
    const std::vector<std::string> presets = sim::preset_names();
    EXPECT_EQ(std::count(presets.begin(), presets.end(), spec.name), 0) << "a preset's name";
  }
  EXPECT_GE(specs, 2u);
}
