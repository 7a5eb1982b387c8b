#pragma once
// Floor labels and floor changes from barometric altitude, by two methods
// behind one interface: the paper's `threshold` rule and the default
// `plateau` method (plateaus versus transitions, drift-proof, known floors).
#include <memory>
#include <string>
#include <vector>

#include "munes/baro/altimeter.hpp"
#include "munes/baro/floor_table.hpp"
#include "munes/baro/transition.hpp"

namespace munes::baro {

enum class FloorMethod { kThreshold, kPlateau };
/// "threshold" or "plateau"; throws InputError otherwise.
FloorMethod parse_floor_method(const std::string& name);
const char* to_string(FloorMethod method);

struct FloorTrackerParams {
  // -- both methods
  /// Floor-change threshold on dz (paper: 2.5 m; the authors' code used 3.0).
  double floor_change_m = 2.5;
  /// Storey height used where the table cannot tell one (paper's building 1: 3.64 m).
  double storey_m = 3.64;
  KindParams kind;

  // -- plateau method
  /// Half-length of the centred regression window for the vertical speed [s].
  double speed_half_window_s = 1.5;
  /// |v| above this is movement [m/s]; weather drift (1 hPa/h) is 0.002 m/s.
  double moving_speed_mps = 0.08;
  /// Still gaps shorter than this join the movements around them (a stair
  /// landing, a lift slowing down) [s].
  double merge_gap_s = 3.0;
  /// A still stretch shorter than this is a stop within a floor change (a
  /// landing in a pressurised stairwell, a car waiting with closed doors),
  /// not a floor [s].
  double settle_s = 15.0;
  /// A floor's level next to a change: samples over at most this much of the
  /// plateau, both sides fitted with one weather-drift slope [s].
  double level_window_s = 40.0;
  /// A movement that changes the altitude less than this is barometer noise,
  /// and so is a run at a movement's end that has not moved it this far [m].
  double wiggle_m = 0.5;
  /// Residuals beyond this are down-weighted in the level fit (Huber) [m].
  double level_huber_m = 0.15;
  /// Samples this close to a movement do not count for a floor's level [s].
  double level_guard_s = 3.0;
  /// Barometer noise is correlated over about this long (phones filter) [s].
  double noise_correlation_s = 6.0;
  /// Typical altitude noise of the averaged signal on a plateau [m].
  double level_noise_m = 0.07;
  /// Prior on the weather-drift slope: 3 mm/s is about 1.3 hPa/h [m/s].
  double drift_prior_mps = 0.003;
  /// Fitted drift is clamped to this (3 hPa/h is a passing front) [m/s].
  double max_drift_mps = 0.007;
  /// The whole-run level fit (level_fit.hpp) takes the weather's drift as
  /// piecewise linear with knots this far apart [s] ...
  double drift_knot_s = 60.0;
  /// ... whose slope changes by about this from one knot interval to the
  /// next [m/s]: a weather trend of 1 hPa/h (0.002 m/s) turns over tens of
  /// minutes, not seconds.
  double drift_slope_change_mps = 0.001;
  /// A plateau matches a floor within max(match_min_m, match_storey_fraction * storey).
  double match_min_m = 1.0;
  double match_storey_fraction = 0.5;
};

/// The result of tracking one recording.
struct FloorTrack {
  std::vector<FloorEntry> floors;  ///< every floor of the table, visited or known
  std::vector<Transition> transitions;
  std::vector<int> floor_per_sample;  ///< label of each input altitude sample
  int start_floor = 0;
  int final_floor = 0;
  /// Altitude of the last sample in the start-floor frame, weather drift on
  /// plateaus removed (plateau method) [m].
  double final_altitude_m = 0;
};

/// One interface, two methods. `track` reads a whole recording (the plateau
/// method looks a few seconds ahead to find where a movement ends).
class FloorTracker {
 public:
  virtual ~FloorTracker() = default;
  virtual FloorTrack track(const std::vector<AltitudeSample>& altitudes) const = 0;
};

/// `known` may be empty: the start floor then sits at 0 m and floors are
/// added as they are found. A known table must contain `start_floor`.
std::unique_ptr<FloorTracker> make_floor_tracker(FloorMethod method,
                                                 const FloorTrackerParams& params = {},
                                                 const FloorTable& known = {}, int start_floor = 0);

/// Centred least-squares slope of altitude over +-half_window_s [m/s], one per sample.
std::vector<AltitudeSample> vertical_speed(const std::vector<AltitudeSample>& altitudes,
                                           double half_window_s);

}  // namespace munes::baro
