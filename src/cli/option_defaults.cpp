#include "option_defaults.hpp"

#include <cstdio>
#include <cstring>

#include "munes/core/error.hpp"

namespace munes::cli {

MapOptions map_options(const config::Parameters& p) {
  MapOptions o;
  o.params = p;
  o.no_pressure = !p.mapping.use_pressure;
  o.no_floor_labels = !p.mapping.loops.detector.use_floor_labels;
  o.start_floor = p.mapping.baro.start_floor;
  return o;
}

NavigationOptions navigation_options(const config::Parameters& p) {
  NavigationOptions o;
  o.params = p;
  o.voxel_size = p.navigation.voxel_size;
  o.robot_radius = p.navigation.robot_radius;
  o.max_ground_ring = p.navigation.max_ground_ring;
  o.robot_speed = p.planner.robot_speed;
  o.elevator_speed = p.planner.elevator_speed;
  o.stairs_speed = p.planner.stairs_speed;
  o.door_time = p.planner.elevator_door_time;
  o.call_ahead = p.planner.call_ahead;
  o.no_stairs = !p.planner.allow_stairs;
  return o;
}

OdometryOptions odometry_options(const config::Parameters& p) {
  OdometryOptions o;
  o.params = p;
  o.keyframe_distance = p.mapping.odometry.keyframes.distance;
  o.keyframe_angle_deg = p.mapping.odometry.keyframes.angle_deg;
  return o;
}

BaroCommandOptions baro_options(const config::Parameters& p) {
  BaroCommandOptions o;
  o.params = p;
  o.method = baro::to_string(p.mapping.baro.method);
  o.window = static_cast<int>(p.mapping.baro.altimeter.window_samples);
  o.window_s = p.mapping.baro.altimeter.max_window_s;
  o.start_floor = p.mapping.baro.start_floor;
  return o;
}

EvalMapOptions eval_map_options(const config::Parameters& p) {
  EvalMapOptions o;
  o.params = p;
  o.loops = p.mapping.loops.enabled;
  return o;
}

DemoOptions demo_options(const config::Parameters& p) {
  DemoOptions o;
  o.params = p;
  return o;
}

config::Parameters parameters_from_arguments(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--config") == 0) {
      if (i + 1 >= argc) throw InputError("--config needs a file");
      return config::load(argv[i + 1]);
    }
    if (std::strncmp(argv[i], "--config=", 9) == 0) return config::load(argv[i] + 9);
  }
  return {};
}

int run_config_dump(const config::Parameters& params) {
  std::fputs(config::to_yaml(params).c_str(), stdout);
  return kOk;
}

}  // namespace munes::cli
