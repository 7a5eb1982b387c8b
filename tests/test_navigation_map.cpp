#include <gtest/gtest.h>

#include <sstream>

#include "munes/core/error.hpp"
#include "munes/voxel/grid_building.hpp"
#include "munes/voxel/voxel_csv.hpp"

using namespace munes::voxel;

namespace {

NavigationMap parse(const std::string& text, VoxelSize size = {}) {
  std::istringstream in(text);
  return parse_voxel_csv(in, size, "test.csv");
}

}  // namespace

TEST(VoxelHashMap, FindsWhatWasInsertedAndNothingElse) {
  VoxelHashMap map;
  int value = 0;
  for (int z = -3; z <= 3; ++z)
    for (int y = -40; y <= 40; ++y)
      for (int x = -40; x <= 40; ++x) ASSERT_TRUE(map.insert({x, y, z}, value++));
  EXPECT_EQ(map.size(), 7u * 81 * 81);
  EXPECT_FALSE(map.insert({0, 0, 0}, 1));
  EXPECT_EQ(map.find({-40, -40, -3}), 0);
  EXPECT_EQ(map.find({40, 40, 3}), value - 1);
  EXPECT_EQ(map.find({41, 0, 0}), -1);
  EXPECT_EQ(map.find({0, 0, 4}), -1);
  EXPECT_EQ(map.find({5000000, 0, 0}), -1);
  EXPECT_THROW(map.insert({VoxelHashMap::kAxisLimit, 0, 0}, 1), munes::InputError);
}

TEST(VoxelCsv, FloorsAreNumberedUpwardByZAndElevatorsByXY) {
  // Two floors at z = 0 and z = 6 (given in reverse order), two shafts; the one
  // at smaller x is E0 whatever the file order.
  const auto map = parse(
      "x,y,z,kind\n"
      "0,0,6,floor\n1,0,6,floor\n0,0,0,floor\n1,0,0,floor\n"
      "5,0,0,elevator\n5,0,1,elevator\n5,0,2,elevator\n5,0,3,elevator\n5,0,4,elevator\n"
      "5,0,5,elevator\n5,0,6,elevator\n"
      "2,0,0,elevator\n2,0,1,elevator\n2,0,2,elevator\n"  // spans only floor 0
      "1,1,3,stairs\n",
      {0.25, 0.25, 0.5});
  ASSERT_EQ(map.floor_count(), 2);
  EXPECT_EQ(map.floor_z(0), 0);
  EXPECT_EQ(map.floor_z(1), 6);
  EXPECT_EQ(map.voxel(map.find({0, 0, 6})).floor, 1);
  EXPECT_EQ(map.voxel(map.find({1, 1, 3})).floor, 0);  // stairs: floor below
  EXPECT_EQ(map.voxel(map.find({1, 1, 3})).kind, VoxelKind::kStairs);
  ASSERT_EQ(map.elevators().size(), 2u);
  EXPECT_EQ(map.elevators()[0].id, "E0");
  EXPECT_EQ(map.elevators()[0].x, 2);
  EXPECT_EQ(map.elevators()[0].floors_served, std::vector<int>{0});
  EXPECT_EQ(map.elevators()[1].id, "E1");
  EXPECT_EQ(map.elevators()[1].floors_served, (std::vector<int>{0, 1}));
  EXPECT_EQ(map.elevators()[1].stop_z, (std::vector<int>{0, 6}));
  EXPECT_EQ(map.elevators()[1].current_floor, 0);
  EXPECT_DOUBLE_EQ(map.position({4, 2, 6}).x(), 1.0);
  EXPECT_DOUBLE_EQ(map.position({4, 2, 6}).z(), 3.0);
  EXPECT_EQ(map.elevator_index("E1"), 1);
  EXPECT_EQ(map.elevator_index("E7"), -1);
}

TEST(VoxelCsv, RoundTripsThroughWrite) {
  GridBuildingSpec spec;
  spec.floors = 3;
  spec.stairs.push_back({2, 2, 2});
  spec.elevators.push_back({15, 5});
  const auto map = make_grid_building(spec);
  std::ostringstream out;
  write_voxel_csv(out, map);
  const auto back = parse(out.str(), spec.voxel_size);
  ASSERT_EQ(back.voxels().size(), map.voxels().size());
  for (const Voxel& v : map.voxels()) {
    const int id = back.find(v.index);
    ASSERT_GE(id, 0);
    EXPECT_EQ(back.voxel(id).kind, v.kind);
    EXPECT_EQ(back.voxel(id).floor, v.floor);
  }
  EXPECT_EQ(back.elevators().size(), 1u);
  EXPECT_EQ(back.elevators()[0].floors_served, (std::vector<int>{0, 1, 2}));
}

TEST(VoxelCsv, BadInputGivesOneLineErrors) {
  auto message = [](const std::string& text) {
    try {
      parse(text);
    } catch (const munes::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(""), "test.csv has no voxels");
  EXPECT_EQ(message("x,y,z,kind\n"), "test.csv has no voxels");
  EXPECT_NE(message("a,b,c\n0,0,0,floor\n").find("test.csv:1: expected the header"),
            std::string::npos);
  EXPECT_NE(message("x,y,z,kind\n0,0,0,lava\n").find("test.csv:2:"), std::string::npos);
  EXPECT_NE(message("x,y,z,kind\n0,0.5,0,floor\n").find("test.csv:2:"), std::string::npos);
  EXPECT_NE(message("x,y,z,kind\n0,0,0,floor,extra\n").find("test.csv:2:"), std::string::npos);
  EXPECT_EQ(message("x,y,z,kind\n0,0,0,floor\n0,0,0,stairs\n"),
            "test.csv: voxel 0,0,0 is listed twice");
  EXPECT_EQ(message("x,y,z,kind\n0,0,0,stairs\n"),
            "test.csv: the navigation map has no floor voxels");
  EXPECT_THROW(read_voxel_csv("/nonexistent/voxels.csv", {}), munes::InputError);
}

TEST(GridBuilding, StairwellIsCutOutOfTheFloors) {
  GridBuildingSpec spec;
  spec.floors = 2;
  spec.floor_height = 4;
  spec.stairs.push_back({3, 1, 2});
  const auto map = make_grid_building(spec);
  // Flight from (3, 1..2, 0) to (7, 1..2, 4): stairs at x = 4..6, z = 1..3, floor open above and
  // below.
  for (int i = 1; i < 4; ++i) {
    EXPECT_EQ(map.voxel(map.find({3 + i, 1, i})).kind, VoxelKind::kStairs);
    EXPECT_FALSE(map.contains({3 + i, 1, 0}));
    EXPECT_FALSE(map.contains({3 + i, 2, 4}));
  }
  EXPECT_TRUE(map.contains({3, 1, 0}));
  EXPECT_TRUE(map.contains({7, 1, 4}));
}
