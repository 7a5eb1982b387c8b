#pragma once
// Real-data evaluation of the floor tracker on the NYC phone floor trials
// (../shared/data/real/baro/nyc-floor-trials): leave one trial out, learn the
// building's floor table from the other trials, label the left-out trial's
// end floor with it.
#include <string>
#include <vector>

#include "munes/baro/baro_pipeline.hpp"

namespace munes::eval {

struct BaroRealTrial {
  std::string name;  ///< file stem, <building>_<trial>_<startFloor>_<endFloor>
  std::string building;
  int start_floor = 0;
  int end_floor = 0;  ///< ground truth from the file name
  baro::SampleReport samples;
  double end_altitude_m = 0;                  ///< drift-free end altitude above the start, no table
  int trials_in_table = 0;                    ///< other trials the floor table was learned from
  int predicted_floor = 0;                    ///< plateau method with the learned table
  int threshold_floor = 0;                    ///< paper's threshold method with the same table
  int fixed_storey_floor = 0;                 ///< start + round(end altitude / 3.55 m)
  std::vector<baro::Transition> transitions;  ///< plateau method with the learned table
};

struct BaroRealTrip {
  std::string building;
  int start_floor = 0, end_floor = 0;
  int trials = 0;
  double mean_end_altitude_m = 0, std_end_altitude_m = 0;
  double min_end_altitude_m = 0, max_end_altitude_m = 0;
};

struct BaroRealReport {
  std::vector<BaroRealTrial> trials;
  std::vector<BaroRealTrip> trips;
  double exact_share = 0;            ///< plateau method, learned table
  double threshold_exact_share = 0;  ///< threshold method, learned table
  double fixed_storey_exact_share = 0;
  double fixed_storey_m = 3.55;
};

struct BaroRealOptions {
  std::string pressure_unit = "kPa";
  std::string time_column = "created_at";
  std::string pressure_column = "baro_pressure";
  double fixed_storey_m = 3.55;  ///< what the data's authors assumed
  baro::BaroOptions baro;        ///< method, start floor and table are set per trial
};

/// Throws InputError when `dir` holds no trial file.
BaroRealReport evaluate_baro_real(const std::string& dir, const BaroRealOptions& options = {});

std::string baro_real_json(const BaroRealReport& report);
std::string baro_real_text(const BaroRealReport& report);

}  // namespace munes::eval
