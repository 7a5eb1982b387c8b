// Hostile input as a user's damaged data would be: devices and pipes where
// a file belongs, outputs naming an input or a device, YAML of the wrong
// shape. Each ends quickly with exit 2 and one line naming what is wrong,
// and no input is touched.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "munes/sim/building.hpp"
#include "support/run_cli.hpp"
#include "support/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& work_dir() { return munes::test::scratch_dir("test_hostile"); }

fs::path write(const std::string& name, const std::string& text) {
  std::ofstream(work_dir() / name) << text;
  return work_dir() / name;
}

// One line on stderr (run_cli merges the streams), exit 2, containing `what`.
void expect_one_line_error(const std::string& args, const std::string& what) {
  const auto r = munes::test::run_shell("timeout 20 " MUNES_CLI " " + args + " 2>&1");  // no hang
  EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
  EXPECT_EQ(r.out.rfind("munes: error: ", 0), 0u) << args << "\n" << r.out;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "more than one line: " << r.out;
  EXPECT_NE(r.out.find(what), std::string::npos) << args << "\n" << r.out;
}

TEST(HostileInput, ADeviceOrAPipeWhereAFileBelongsIsRefusedAtOnce) {
  const std::string fifo = (work_dir() / "fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& file : {std::string("/dev/zero"), fifo}) {
    expect_one_line_error("baro --csv " + file, "not a regular file");
    expect_one_line_error("plan --voxels " + file + " --from 0:0,0 --to 0:1,1",
                          "not a regular file");
    expect_one_line_error("eval traj --gt " + file + " --est " + file, "not a regular file");
    expect_one_line_error("bag info " + file, "not a regular file");
    expect_one_line_error("simulate --route " + file + " --out " + (work_dir() / "r").string(),
                          "not a regular file");
    expect_one_line_error("plan --building building1 --from 1:7,8 --to 2:7,8 --config " + file,
                          "not a regular file");
  }
}

TEST(HostileInput, AnOutputNeverReplacesAnInputOrADevice) {
  const fs::path csv = write("p.csv", "time,pressure\n0,101000\n1,101000\n2,101001\n");
  const auto size = fs::file_size(csv);
  expect_one_line_error("baro --csv " + csv.string() + " --json --out " + csv.string(),
                        "is an input");
  EXPECT_EQ(fs::file_size(csv), size);
  expect_one_line_error("baro --csv " + csv.string() + " --json --out /dev/full",
                        "not a regular file");
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  expect_one_line_error("odometry --bag " + csv.string() + " --out /dev/null",
                        "not a regular file");
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

TEST(HostileInput, YamlOfTheWrongShapeIsAnInputError) {
  expect_one_line_error("tour --building building1 --stops " + write("s.yaml", "hello\n").string(),
                        "expected stops");
  expect_one_line_error("tour --building building1 --stops " + work_dir().string(),
                        "is a directory");
  expect_one_line_error(
      "plan --from 0:1,1 --to 0:2,2 --building " +
          write("b.yaml", "name: x\nfloors: {count: 2}\nfootprint: [0,0,10,10]\nspaces: 5\n")
              .string(),
      "'spaces' must be a list");
  expect_one_line_error("plan --building building1 --from 1:7,8 --to 2:7,8 --config " +
                            write("c.yaml", "planner: 3\n").string(),
                        "unknown key 'planner'");
}

// building1's spec with one value replaced by an absurd one.
std::string absurd_spec(const std::string& name, const std::string& from, const std::string& to) {
  std::string yaml = munes::sim::building_to_yaml(munes::sim::building_preset("building1"));
  const std::size_t at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  yaml.replace(at, from.size(), to);
  return write(name, yaml).string();
}

TEST(HostileInput, AbsurdBuildingValuesAreNamedWithTheirRange) {
  // An elevator that would take forever, a storey a million km high, a door
  // wider than a continent, a 10 km plan: each hung or took gigabytes.
  const struct {
    const char *from, *to, *key;
  } cases[] = {
      {"speed: 1\n", "speed: 1e-300\n", "'elevators[0].speed' must be between 0.1 and 20 m/s"},
      {"height: 3.6400000000000001", "height: 1e9", "'floors.height' must be between 2.5 and 20 m"},
      {"width: 1}", "width: 1e9}", "doors[0].width' must be between 0.5 and 10 m"},
      {"footprint: [0, 0, 40, 16]", "footprint: [0, 0, 10000, 16]",
       "'footprint' must be between 1 and 500 m each way"}};
  for (const auto& c : cases) {
    const std::string spec = absurd_spec("absurd.yaml", c.from, c.to);
    expect_one_line_error("plan --building " + spec + " --from 1:7,8 --to 2:7,8", c.key);
    expect_one_line_error("simulate --building " + spec + " --out " + (work_dir() / "s").string(),
                          c.key);
  }
}

// A name that is not UTF-8 cannot go into segments.json: it was an
// "internal error" after run.bag and groundtruth.tum were written. It is the
// spec's error, said before any work, and nothing is left behind.
TEST(HostileInput, ABuildingNameThatIsNotUtf8IsTheSpecsErrorAndLeavesNothing) {
  const std::string spec = absurd_spec("latin1.yaml", "name: building1\n", "name: caf\xe9\n");
  const fs::path parent = work_dir() / "not-utf8";
  fs::create_directories(parent);
  const fs::path out = parent / "run";
  const std::string args = "simulate --building " + spec + " --duration 2 --out " + out.string();
  expect_one_line_error(args, "latin1.yaml': field 'name' must be UTF-8 text");
  EXPECT_TRUE(fs::is_empty(parent)) << "no folder, no staging folder";
  // An earlier run's folder is left as it was.
  fs::create_directories(out);
  std::ofstream(out / "run.bag") << "an earlier run";
  expect_one_line_error(args, "must be UTF-8 text");
  std::ifstream in(out / "run.bag");
  const std::string earlier(std::istreambuf_iterator<char>(in), {});
  EXPECT_TRUE(earlier == "an earlier run") << "run.bag replaced: " << earlier.size() << " bytes";
  EXPECT_EQ(std::distance(fs::directory_iterator(parent), fs::directory_iterator()), 1);
}

}  // namespace
