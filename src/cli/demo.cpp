// `munes demo`: the whole system on built-in simulated data (eval::demo_run).
// Simulate the tour, map the recording as `munes
// map` does, build the navigation map from the mapped folder, plan the
// paper's example with the car waiting on either floor and a multi-stop
// tour, evaluate against the simulator's truth and write the report.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "map_recording.hpp"
#include "munes/core/error.hpp"
#include "munes/eval/demo_run.hpp"
#include "munes/eval/map_folder_evaluation.hpp"
#include "munes/io/atomic_file.hpp"
#include "munes/io/result_bag.hpp"
#include "munes/io/tum.hpp"
#include "munes/planning/planner.hpp"
#include "munes/planning/tour.hpp"
#include "navigation_input.hpp"
#include "option_defaults.hpp"
#include "progress.hpp"
#include "report.hpp"
#include "simulate_folder.hpp"

namespace munes::cli {
namespace {
namespace fs = std::filesystem;

// A folder the demo may write into: missing, empty, or an earlier demo's.
void check_demo_folder(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw InputError("--out '" + dir + "' is not a folder");
  if (!fs::is_empty(dir, ec) && !fs::exists(fs::path(dir) / "demo.json", ec))
    throw InputError("--out '" + dir + "' holds files that are not an earlier demo's");
}

// The first true pose, level, as --initial-pose takes it: the robot starts at
// a known place in the building's frame (a charger), so routes are given there.
std::vector<double> start_pose(const std::string& groundtruth) {
  const StampedPose p = io::read_tum(groundtruth).poses().front();
  const Eigen::Vector3d x = p.orientation.toRotationMatrix().col(0);
  return {
      p.position.x(), p.position.y(), p.position.z(), 0, 0, std::atan2(x.y(), x.x()) * 180 / M_PI};
}

struct PlannedRoute {
  std::string name;  ///< what the route shows
  std::string file;  ///< itinerary JSON, relative to the demo folder
  std::vector<planning::Leg> legs;
  std::vector<int> order;
  double time_s = 0;
  bool rides = false;
};

std::string modes(const PlannedRoute& r) {
  std::string out;
  for (const planning::Leg& leg : r.legs)
    for (const planning::Segment& s : leg.segments) {
      const std::string m = planning::to_string(s.mode);
      if (out.size() < m.size() || out.compare(out.size() - m.size(), m.size(), m) != 0)
        out += (out.empty() ? "" : " > ") + m;
    }
  return out;
}

PlannedRoute finish_route(std::string name, std::string file, std::vector<planning::Leg> legs,
                          std::vector<int> order) {
  PlannedRoute r{std::move(name), std::move(file), std::move(legs), std::move(order)};
  for (const planning::Leg& leg : r.legs) {
    r.time_s += leg.time_s;
    for (const planning::Segment& s : leg.segments)
      r.rides = r.rides || s.mode == planning::MoveMode::kRide;
  }
  return r;
}

std::vector<PlannedRoute> plan_routes(const std::string& map_dir, const io::MapFolder& map,
                                      const config::Parameters& params) {
  const eval::DemoRun demo = eval::demo_run();
  NavigationOptions nav = navigation_options(params);
  nav.map_dir = map_dir;
  const voxel::NavigationMap navigation = load_navigation_map(nav);
  planning::Planner planner(navigation, planner_config(nav));
  std::vector<PlannedRoute> routes;
  if (map.elevators.empty()) throw InputError("the mapped folder has no elevator to plan with");
  const io::MapElevator& car = map.elevators.front();
  for (int floor : {car.floors_served.front(), car.floors_served.back()}) {
    const std::string assignment = car.id + "=" + std::to_string(floor);
    const planning::CarFloors cars = planner.with_assignments(planner.map_cars(), {assignment});
    planning::Leg leg = planner.plan(planning::parse_location(demo.example_from),
                                     planning::parse_location(demo.example_to), cars);
    routes.push_back(finish_route(
        "the paper's example, car " + car.id + " on floor " + std::to_string(floor),
        "plans/car-on-floor-" + std::to_string(floor) + ".json", {std::move(leg)}, {0, 1}));
  }
  std::vector<planning::Location> stops;
  for (const std::string& s : demo.tour_stops) stops.push_back(planning::parse_location(s));
  planning::TourSolver solver(planner, stops, planner.map_cars());
  planning::Tour tour = solver.solve({});
  routes.push_back(
      finish_route("a tour of " + std::to_string(stops.size()) + " stops in the fastest order",
                   "plans/tour.json", std::move(tour.legs), std::move(tour.order)));
  return routes;
}

void print_summary(const io::MapFolder& map, const MappedRecording& run,
                   const eval::MapFolderEvaluation& ev, const std::vector<PlannedRoute>& routes,
                   const std::string& report, double seconds) {
  std::printf("\nfloors (altitude above the start floor, mapped | true):\n");
  for (const eval::FloorCheck& f : ev.floors)
    std::printf("  floor %d: %+7.3f m | %+7.3f m\n", f.index, f.mapped_altitude_m,
                f.true_altitude_m);
  std::printf("transitions (mapped kind | true kind):\n");
  for (const eval::TransitionCheck& t : ev.transitions)
    std::printf("  floor %d -> %d: %-8s | %s\n", t.from_floor, t.to_floor,
                t.mapped_kind.empty() ? "missed" : t.mapped_kind.c_str(), t.true_kind.c_str());
  std::printf("elevators mapped: %zu", map.elevators.size());
  for (const eval::ElevatorCheck& e : ev.elevators)
    if (e.ridden && e.error_m >= 0)
      std::printf(" (%s within %.2f m of the truth)", e.id.c_str(), e.error_m);
  const mapping::MappingSummary& s = run.result.summary;
  if (map.loops)
    std::printf(
        "\nloop closure: %zu loops accepted (%zu by position, %zu by Scan Context) of %zu "
        "candidates\n",
        s.loops_accepted, s.loops_accepted_by_position,
        s.loops_accepted - s.loops_accepted_by_position, s.loop_candidates);
  else
    std::printf("\nloop closure: off\n");
  std::printf("trajectory: ATE %.3f m RMSE over %zu poses, RPE %.2f %% over 10 m\n",
              ev.trajectory.ate.rmse_m, ev.trajectory.ate.pairs,
              ev.trajectory.rpe.translation_percent);
  std::printf("floor altitudes: largest error %.3f m\n", ev.max_floor_altitude_error_m);
  std::printf("routes on the mapped navigation map:\n");
  for (const PlannedRoute& r : routes)
    std::printf("  %-48s %6.1f s  %s%s\n", r.name.c_str(), r.time_s, modes(r).c_str(),
                r.rides ? "" : "  (no ride)");
  std::printf("report: %s\n", report.c_str());
  std::printf("done in %.0f s\n", seconds);
}

}  // namespace

int run_demo(const DemoOptions& d) {
  const auto start = std::chrono::steady_clock::now();
  check_demo_folder(d.out);
  fs::create_directories(d.out);
  // Marks the folder as the demo's first, so that a run cut short can be run again.
  io::write_file_atomically(
      d.out + "/demo.json",
      nlohmann::json{{"format", "munes.demo/1"}, {"status", "running"}}.dump(2) + "\n");
  const std::string recording = d.out + "/recording", map_dir = d.out + "/map";
  if (!d.quiet)
    std::printf(
        "munes demo: the paper's building 1 (two floors 3.64 m apart), a tour by stairs and\n"
        "elevator with a VLP-16 and a barometer, mapped, planned on and evaluated.\n");
  std::fflush(stdout);

  SimulateOptions sim;
  const eval::DemoRun demo = eval::demo_run();
  sim.scenario = demo.scenario;
  sim.building = demo.building;
  sim.seed = demo.seed;
  sim.out = recording;
  sim.format = d.format;
  sim.quiet = d.quiet;
  const SimulationSummary simulated = simulate_to_folder(sim);

  MapOptions mo = map_options(d.params);
  // A ROS 2 recording is read as a rosbag2 folder, as `ros2 bag record` left it.
  mo.bag = d.format == "mcap" ? recording : recording + "/run.bag";
  mo.out = map_dir;
  mo.quiet = d.quiet;
  mo.start_floor = simulated.floors.empty() ? 0 : simulated.floors.front();
  mo.initial_pose = start_pose(recording + "/groundtruth.tum");
  MappedRecording run = map_recording(mo, mapping_config(mo));
  const io::MapFolder& map = run.result.folder;
  io::write_map_folder(map_dir, map);
  // The result in the recording's format: MCAP for RViz2 and Foxglove.
  const std::string result_bag = d.out + (d.format == "mcap" ? "/result.mcap" : "/result.bag");
  io::write_result_bag(result_bag, map);

  Progress steps("demo", d.quiet);
  steps.note("demo: planning on the mapped navigation map");
  const std::vector<PlannedRoute> routes = plan_routes(map_dir, map, d.params);
  fs::create_directories(d.out + "/plans");
  std::vector<std::string> plan_files;
  for (const PlannedRoute& r : routes) {
    nlohmann::json itinerary = planning::itinerary_json(r.legs, r.order);
    itinerary["name"] = r.name;
    io::write_file_atomically(d.out + "/" + r.file, itinerary.dump(2) + "\n");
    plan_files.push_back(d.out + "/" + r.file);
  }
  const eval::MapFolderEvaluation ev = eval::evaluate_map_folder(map, recording);

  steps.note("demo: writing the report");
  ReportOptions report;
  report.map_dir = map_dir;
  report.plans = plan_files;
  report.truth_dir = recording;
  report.out = d.out + "/report.html";
  write_report(report);

  nlohmann::json summary{{"format", "munes.demo/1"},
                         {"status", "done"},
                         {"recording", recording},
                         {"map", map_dir},
                         {"result_bag", result_bag},
                         {"report", report.out},
                         {"ate_m", ev.trajectory.ate.rmse_m},
                         {"floor_altitude_error_m", ev.max_floor_altitude_error_m},
                         {"loops_accepted", run.result.summary.loops_accepted}};
  for (const PlannedRoute& r : routes)
    summary["routes"].push_back(
        {{"name", r.name}, {"file", r.file}, {"time_s", r.time_s}, {"rides", r.rides}});
  io::write_file_atomically(d.out + "/demo.json", summary.dump(2) + "\n");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!d.quiet) print_summary(map, run, ev, routes, report.out, seconds);
  return kOk;
}

}  // namespace munes::cli
