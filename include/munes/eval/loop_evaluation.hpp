#pragma once
// The paper's Table 2 on simulated tours: the loop detector's precision and
// recall against the ground truth, before and after verification, with and
// without floor labels, and its time per query.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "munes/mapping/mapper.hpp"
#include "munes/sim/simulate.hpp"

namespace munes::eval {

struct LoopDetectionMetrics {
  double time_ms = 0;  ///< median per query: descriptor and search, one core
  /// Detections whose keyframes truly stand within `true_radius_m` on one
  /// floor, over all detections; recall: queries with such a detection over
  /// the queries that have a true match among older keyframes outside the
  /// exclusion window (with labels, the queries and matches are the
  /// keyframes on a floor). _verified: the same for the accepted loops.
  double precision = 0, recall = 0, precision_verified = 0, recall_verified = 0;
  std::size_t queries = 0, matchable = 0, detections = 0, true_detections = 0;
  std::size_t accepted = 0, true_accepted = 0;
  double ate_m = 0;  ///< the map's ATE with these loops
};

/// A map's loop search (result.folder.loops) against the run's truth.
LoopDetectionMetrics loop_metrics(const mapping::MapResult& result,
                                  const sim::SimulationResult& run,
                                  const mapping::LoopClosureConfig& config,
                                  double true_radius_m = 2.0);

/// What makes a revisit (issue 33): a stretch of at least `min_duration_s`
/// in which the true sensor is on a floor (a "floor" segment of the run, not
/// inside a floor change) and within `radius_m` horizontally of a place of
/// the same floor (less than a metre apart in height) where it was at least
/// `min_age_s` before and which it left since (went more than `radius_m`
/// from it: standing still is no revisit). The truth is sampled at `rate_hz`.
struct RevisitRule {
  double radius_m = 2.0, min_age_s = 30.0, min_duration_s = 3.0, rate_hz = 10.0;
};
/// One revisit: the samples [t_start, t_end) revisit a place (absolute
/// stamps, as run.ground_truth's) on `floor`.
struct Revisit {
  double t_start = 0, t_end = 0;
  int floor = 0;
};
/// A run's revisits in time order.
std::vector<Revisit> find_revisits(const sim::SimulationResult& run, const RevisitRule& rule = {});

/// The whole detector on one run or many: the loops it accepted into the
/// graph (result.folder.loops), those whose keyframes do not truly stand
/// within the rule's radius on one floor, and the revisits it closed (a true
/// loop accepted whose query falls in the revisit).
struct LoopSourceMetrics {
  std::size_t accepted = 0, false_accepted = 0, revisits_closed = 0;
};
struct DetectorMetrics : LoopSourceMetrics {
  std::size_t revisits = 0;
  /// By io::MapLoop::source ("position", "scan_context"; both always present):
  /// a revisit closed by loops of both sources counts for each.
  std::map<std::string, LoopSourceMetrics> by_source;
  DetectorMetrics& operator+=(const DetectorMetrics& other);
};
/// `result` without loops (loop closure off) has none accepted and no revisit closed.
DetectorMetrics detector_metrics(const mapping::MapResult& result, const sim::SimulationResult& run,
                                 const RevisitRule& rule = {});

struct LoopRunMetrics {
  std::string building;
  std::uint64_t seed = 0;
  LoopDetectionMetrics with_labels, without_labels;
  double ate_without_loops_m = 0;
};

/// The runs of the paper's Table 2 as munes measures it (loop_evaluation.cpp).
struct Table2Runs {
  std::vector<std::string> buildings;
  int seeds = 1;
  std::uint64_t first_seed = 1;
};
Table2Runs table2_runs();

/// Tours of each building and seed, mapped once, searched with and without
/// floor labels; two runs at a time.
std::vector<LoopRunMetrics> evaluate_loops(
    const std::vector<std::string>& buildings, int seeds, std::uint64_t first_seed,
    double azimuth_step_deg, const std::function<void(const LoopRunMetrics&)>& on_run = {});

}  // namespace munes::eval
