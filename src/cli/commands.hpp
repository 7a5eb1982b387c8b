#pragma once
// The `munes` subcommands as plain functions of plain option structs. Only
// main.cpp sees CLI11. Each returns the process exit code.
#include <string>
#include <vector>

#include "munes/config/parameters.hpp"

namespace munes::cli {

/// Exit codes shared by every subcommand.
enum ExitCode : int {
  kOk = 0,
  kInputError = 2,
  kNoRoute = 3,
  kInternalError = 4,
  kInterrupted = 130
};

struct BagInfoOptions {
  std::string path;
  bool json = false;
};
int run_bag_info(const BagInfoOptions& o);

struct SimulateOptions {
  std::string scenario = "tour";
  std::string route;  ///< YAML route file; replaces the scenario
  std::string building = "building1";
  unsigned long long seed = 0;
  double duration = 0;
  std::string out;
  bool clean = false;  ///< barometer without systematic effects
  double azimuth_step_deg = 0.2;
  double lidar_rate_hz = 10;
  double baro_rate_hz = 50;
  double baro_noise_pa = 2.5;
  double range_noise_m = 0.03;
  std::vector<double> mount{0, 0, 0.75, 0, 0, 0};  ///< x y z [m] roll pitch yaw [deg]
  std::string map_out;              ///< also write a map folder built at the true poses
  std::vector<std::string> faults;  ///< sensor faults (sim/faults.hpp), as --fault gives them
  std::string format = "ros1";      ///< ros1 (run.bag) | mcap (run.mcap and metadata.yaml)
  bool quiet = false;
};
int run_simulate(const SimulateOptions& o);

/// Every subcommand with parameters takes `--config FILE`: main() reads it
/// before the flags, so the flags' defaults are the file's and a flag given
/// overrides it; the parameters without a flag come from here.
struct DemoOptions {
  std::string out = "build/demo";
  std::string format = "ros1";  ///< the recording's: ros1 | mcap (as simulate --format)
  bool quiet = false;
  config::Parameters params;
};
int run_demo(const DemoOptions& o);
/// `munes eval traj`: ATE and KITTI-style RPE of an estimate against ground
/// truth, both TUM files.
struct EvalTrajOptions {
  std::string ground_truth;
  std::string estimate;
  std::vector<double> segment_lengths_m{10.0};
  double max_gap_s = 0.5;
  bool align_scale = false;
  bool json = false;
};
int run_eval_traj(const EvalTrajOptions& o);
/// munes baro: floors and transitions from a pressure log (CSV or bag).
struct BaroCommandOptions {
  std::string csv;
  std::string bag;
  std::string pressure_topic = "/pressure";
  std::string scan_topic = "/velodyne_points";  ///< LiDAR elevator-ride detection
  bool no_lidar = false;
  std::string time_column = "time";
  std::string pressure_column = "pressure";
  std::string pressure_unit = "Pa";
  std::string floors;  ///< floors.json; empty: floors are found as they come
  int start_floor = 0;
  std::string method = "plateau";
  int window = 100;       ///< N of Eq. 1
  double window_s = 1.0;  ///< the window spans at most this long
  bool json = false;
  std::string out;  ///< JSON to this file (atomically); empty: stdout
  config::Parameters params;
};
int run_baro(const BaroCommandOptions& o);

/// munes eval baro-real: leave-one-out floor labels on the real NYC phone trials.
struct EvalBaroRealOptions {
  std::string
      data;  ///< empty: $MUNES_REAL_DATA_DIR or ../shared/data/real, + baro/nyc-floor-trials
  bool json = false;
};
int run_eval_baro_real(const EvalBaroRealOptions& o);

/// Where the navigation map comes from and how the robot moves (plan and tour).
struct NavigationOptions {
  std::string building;  // preset name or YAML spec
  std::string map_dir;   // a map folder (`munes simulate --map-out`, later `munes map`)
  std::string voxels;    // a voxel CSV
  double voxel_size = 0.5;
  double robot_radius = 0.3;           // --map: clearance from obstacles [m]
  int max_ground_ring = 4;             // --map: rings 0..this are ground channels
  std::vector<std::string> elevators;  // "ID=FLOOR": where each car waits
  bool call_ahead = false;
  bool no_stairs = false;
  double robot_speed = 1.0;
  double elevator_speed = 1.0;
  double stairs_speed = 0.0;  // 0 = robot speed
  double door_time = 0.0;
  bool json = false;
  std::string svg_dir;
  config::Parameters params;
};

struct PlanOptions {
  NavigationOptions nav;
  std::string from;  // "F:x,y"
  std::string to;
};
int run_plan(const PlanOptions& o);

struct TourCliOptions {
  NavigationOptions nav;
  std::string stops_file;         // YAML: stops: ["F:x,y", ...], the first is the start
  std::string order = "optimal";  // optimal | fixed
  bool return_to_start = false;
};
int run_tour(const TourCliOptions& o);

struct EvalBaroSimOptions {
  std::vector<std::string> buildings{"building1"};
  std::vector<std::string> scenarios{"stairs", "elevator", "same-floor", "tour"};
  int seeds = 10;
  bool clean = false;
  bool json = false;
};
int run_eval_baro_sim(const EvalBaroSimOptions& o);

/// `munes eval kinds`: stairs or elevator on simulated runs, with the LiDAR's
/// cues and with the barometer alone.
struct EvalKindsOptions {
  std::vector<std::string> buildings;  ///< empty: every preset
  std::vector<std::string> scenarios{"stairs", "elevator"};
  int seeds = 30;
  unsigned long long first_seed = 1;
  double azimuth_step_deg = 0.2;
  std::vector<double> mount{0, 0, 0.75, 0, 0, 0};  ///< x y z [m] roll pitch yaw [deg]
  bool json = false;
};
int run_eval_kinds(const EvalKindsOptions& o);

/// `munes odometry`: LiDAR odometry of a bag's scans to a TUM trajectory.
struct OdometryOptions {
  std::string bag;
  std::string out;
  std::string scan_topic = "/velodyne_points";
  double keyframe_distance = 0.25;  ///< [m]
  double keyframe_angle_deg = 5.0;
  bool quiet = false;
  config::Parameters params;
};
int run_odometry(const OdometryOptions& o);

/// `munes map`: the multifloor map folder of a bag.
struct MapOptions {
  std::string bag;
  std::string out;
  std::string scan_topic = "/velodyne_points";
  std::string pressure_topic = "/pressure";
  bool no_pressure = false;
  bool no_loops = false;         ///< loop closure is on unless this or the config says no
  bool no_floor_labels = false;  ///< loop search among all keyframes (Table 2's ablation)
  bool force = false;
  std::string out_bag;  ///< also the result as a ROS1 bag (io/result_bag.hpp)
  int start_floor = 0;  ///< label of the floor the recording starts on
  std::vector<double>
      initial_pose;       ///< x y z [m] roll pitch yaw [deg] of the first scan; empty: origin
  std::string truth_dir;  ///< a simulated recording's folder: print the map against its truth
  bool quiet = false;
  config::Parameters params;
};
int run_map(const MapOptions& o);

/// `munes eval paper`: the paper's tables beside munes' figures.
struct EvalPaperOptions {
  int table = 0;  ///< 0: every table implemented
  int trials = 10;
  double azimuth_step_deg = 0.2;
  bool json = false;
  bool quiet = false;
};
int run_eval_paper(const EvalPaperOptions& o);

/// `munes eval map`: maps of simulated runs against their ground truth.
struct EvalMapOptions {
  std::vector<std::string> buildings{"building1", "tower5", "campus"};
  std::vector<std::string> scenarios{"tour"};
  int seeds = 3;
  unsigned long long first_seed = 1;
  double azimuth_step_deg = 0.2;
  std::vector<double> mount{0, 0, 0.75, 0, 0, 0};
  bool loops = true;    ///< loop closure (--no-loops or the config turns it off)
  bool routes = false;  ///< also the route check of each run's map (eval::map_route_metrics)
  bool json = false;
  bool quiet = false;
  config::Parameters params;
};
int run_eval_map(const EvalMapOptions& o);

/// `munes eval routes`: routes between the places a simulated recording stood
/// on, planned on map folders and on the recording's building spec.
struct EvalRoutesOptions {
  std::string recording;          ///< a `munes simulate --out` folder
  std::vector<std::string> maps;  ///< map folders (munes map, munes simulate --map-out)
  int places = 4;                 ///< per floor
  bool json = false;
  config::Parameters params;
};
int run_eval_routes(const EvalRoutesOptions& o);

/// `munes eval odometry`: simulate, run the odometry without the barometer,
/// print mean and worst per building x scenario.
struct EvalOdometryOptions {
  std::vector<std::string> buildings{"building1", "tower5", "campus"};
  std::vector<std::string> scenarios{"stairs", "elevator", "same-floor", "tour"};
  int seeds = 10;
  unsigned long long first_seed = 1;
  double duration = 0;
  double azimuth_step_deg = 0.2;
  bool json = false;
  bool quiet = false;
};
int run_eval_odometry(const EvalOdometryOptions& o);

/// `munes config dump`: every parameter with its default, as --config reads it.
int run_config_dump(const config::Parameters& params);

}  // namespace munes::cli
