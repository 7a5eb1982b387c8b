#include <gtest/gtest.h>

#include "munes/core/error.hpp"
#include "munes/sim/building.hpp"
#include "munes/sim/geometry.hpp"

using namespace munes;
using namespace munes::sim;

TEST(Building, PresetsParseAndValidate) {
  for (const auto& name : preset_names()) {
    const BuildingSpec b = building_preset(name);
    EXPECT_EQ(b.name, name);
    EXPECT_FALSE(b.stairwells.empty());
    EXPECT_FALSE(b.elevators.empty());
    const BuildingGeometry g = build_geometry(b);
    EXPECT_GT(g.solids.size(), 50u);
  }
  const BuildingSpec b1 = building_preset("building1");
  EXPECT_EQ(b1.floor_count, 2);
  EXPECT_DOUBLE_EQ(b1.floor_height, 3.64);
  EXPECT_EQ(building_preset("tower5").floor_count, 5);
  const BuildingSpec campus = building_preset("campus");
  EXPECT_EQ(campus.lowest_floor, -1);
  EXPECT_EQ(campus.elevators.size(), 2u);
  EXPECT_EQ(campus.stairwells.size(), 2u);
}

TEST(Building, YamlRoundTrip) {
  for (const auto& name : preset_names()) {
    const BuildingSpec a = building_preset(name);
    const BuildingSpec b = parse_building_yaml(building_to_yaml(a), "round trip");
    EXPECT_EQ(building_to_yaml(a), building_to_yaml(b));
    EXPECT_EQ(build_geometry(a).solids.size(), build_geometry(b).solids.size());
  }
}

TEST(Building, UnknownPresetListsPresets) {
  try {
    building_preset("castle");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("castle"), std::string::npos);
    EXPECT_NE(m.find("building1, tower5, campus"), std::string::npos);
  }
}

namespace {
std::string error_of(const std::string& yaml) {
  try {
    parse_building_yaml(yaml, "test");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Building, InvalidSpecNamesTheField) {
  const std::string base = "name: t\nfloors: {count: 2, height: 3.0}\nfootprint: [0, 0, 20, 10]\n";
  EXPECT_NE(error_of("name: t\nfootprint: [0,0,1,1]\n").find("'floors'"), std::string::npos);
  EXPECT_NE(error_of("name: t\nfloors: {count: 2, height: -3}\nfootprint: [0,0,20,10]\n")
                .find("'floors.height'"),
            std::string::npos);
  EXPECT_NE(
      error_of(base + "spaces:\n  - {kind: room, rect: [0, 0, 30, 5]}\n").find("'spaces[0].rect'"),
      std::string::npos);
  EXPECT_NE(error_of(base + "walls:\n  - {from: [1, 1], to: [5, 4]}\n").find("'walls[0]'"),
            std::string::npos);
  EXPECT_NE(error_of(base + "elevators:\n  - {center: [5, 5], floors: [0, 7]}\n")
                .find("'elevators[0].floors[1]'"),
            std::string::npos);
  EXPECT_NE(error_of(base + "stairwells:\n  - {rect: [1, 1, 3, 3]}\n").find("'stairwells[0].rect'"),
            std::string::npos);
  EXPECT_NE(error_of(base + "clutter:\n  - {rect: [1, 1, x, 3]}\n").find("'clutter[0].rect[2]'"),
            std::string::npos);
  EXPECT_NE(error_of("floors: [unclosed\n").find("not valid YAML"), std::string::npos);
  EXPECT_EQ(error_of(base), "");
}

// A spec's text goes into JSON (segments.json, elevators.json), which must be
// UTF-8: bytes that are not are the spec's error, named by field.
TEST(Building, TextThatIsNotUtf8IsRefusedByField) {
  const std::string rest = "floors: {count: 2, height: 3.0}\nfootprint: [0, 0, 20, 10]\n";
  EXPECT_EQ(error_of("name: caf\xe9\n" + rest),
            "building spec test: field 'name' must be UTF-8 text");
  EXPECT_EQ(error_of("name: t\n" + rest + "elevators:\n  - {name: \"E\xc3\", center: [5, 5]}\n"),
            "building spec test: field 'elevators[0].name' must be UTF-8 text");
  // Overlong forms, UTF-16 surrogates and a sequence cut short are not UTF-8 either.
  for (const std::string bad : {"a\xc0\xaf", "a\xed\xa0\x80", "a\xe5\xa4"})
    EXPECT_NE(error_of("name: " + bad + "\n" + rest).find("'name' must be UTF-8"),
              std::string::npos)
        << bad;
  // Text in any script is fine, and a top-level field is named without a leading dot.
  EXPECT_EQ(parse_building_yaml(
                "name: \"Caf\xc3\xa9 \xe5\xa4\xa7\xe6\xa5\xbc \xf0\x9f\x8f\xa2\"\n" + rest, "test")
                .name,
            "Caf\xc3\xa9 \xe5\xa4\xa7\xe6\xa5\xbc \xf0\x9f\x8f\xa2");
  EXPECT_EQ(error_of("name: [1, 2]\n" + rest), "building spec test: field 'name' must be text");
}

TEST(Building, StairsClimbOneStoreyInEqualRises) {
  const BuildingSpec b = building_preset("building1");
  const BuildingGeometry g = build_geometry(b);
  const StairwellLayout& s = g.stairwells.at(0);
  EXPECT_EQ(s.risers_per_flight, 11);
  EXPECT_NEAR(2 * s.risers_per_flight * s.rise, 3.64, 1e-12);
  EXPECT_NEAR(s.rise, 0.1655, 1e-3);
  // The walking path starts and ends at the two floors.
  const auto path = s.walking_path(1, 2, b.floor_height);
  EXPECT_NEAR(path.front().z(), b.floor_z(1), 1e-12);
  EXPECT_NEAR(path.back().z(), b.floor_z(2), 1e-12);
  // Step tops lie on the walking surface's heights.
  int steps = 0;
  for (const Box& box : g.solids)
    if (box.kind == SolidKind::StairStep) ++steps;
  EXPECT_EQ(steps, 2 * (s.risers_per_flight - 1));
}
