#pragma once
// Barometer-only evaluation on simulated scenarios with the realistic
// pressure effects on: floor labels, transitions and their dz (the form of
// Table 1 of the paper), for both floor-tracker methods.
#include <string>
#include <vector>

#include "munes/baro/floor_tracker.hpp"

namespace munes::eval {

struct BaroSimOptions {
  std::vector<std::string> buildings{"building1"};
  std::vector<std::string> scenarios{"stairs", "elevator", "same-floor", "tour"};
  int seeds = 10;
  std::vector<baro::FloorMethod> methods{baro::FloorMethod::kThreshold,
                                         baro::FloorMethod::kPlateau};
  bool clean = false;  ///< barometer without systematic effects
};

struct MeanStd {
  double mean = 0, stddev = 0;
  int n = 0;
};

struct BaroSimRow {
  std::string building, scenario, method;
  int trials = 0;
  double label_accuracy = 0;  ///< share of samples on floors labelled with the true floor
  int true_transitions = 0, detected = 0, matched = 0, kind_correct = 0;
  int false_floor_changes = 0;  ///< detected transitions that match none
  double precision() const { return detected ? static_cast<double>(matched) / detected : 1.0; }
  double recall() const {
    return true_transitions ? static_cast<double>(matched) / true_transitions : 1.0;
  }
  MeanStd dz_error_stairs;  ///< |dz_est - dz_true| over matched stairs transitions, mean of trials
  MeanStd dz_error_elevator;
  MeanStd same_floor_error;  ///< mean |z_est - z_true| of Eq. 1 on floor plateaus (raw)
  int final_floor_correct = 0;
};

std::vector<BaroSimRow> evaluate_baro_sim(const BaroSimOptions& options);
std::string baro_sim_text(const std::vector<BaroSimRow>& rows);
std::string baro_sim_json(const std::vector<BaroSimRow>& rows);

}  // namespace munes::eval
