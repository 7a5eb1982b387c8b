// One hour of 100 Hz pressure (360,000 samples) through validation, the Eq. 1
// altimeter, the floor tracker and the transition records.
#include <benchmark/benchmark.h>

#include <random>

#include "munes/baro/baro_pipeline.hpp"
#include "munes/baro/pressure_altitude.hpp"

namespace {

// Storeys of 3.64 m visited by stairs and lifts every few minutes, noise 2.5 Pa,
// drift 1 hPa/h.
std::vector<munes::PressureSample> one_hour_at_100hz() {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 2.5);
  std::vector<munes::PressureSample> out;
  out.reserve(360000);
  double z = 0;
  for (int i = 0; i < 360000; ++i) {
    const double t = i / 100.0;
    const double phase = std::fmod(t, 300.0);  // every 5 minutes: 20 s up or down
    const double sign = static_cast<int>(t / 300.0) % 2 ? -1.0 : 1.0;
    if (phase >= 100.0 && phase < 120.0) z += sign * 3.64 / 2000.0;
    out.push_back(
        {t, munes::baro::pressure_from_altitude(z, 101325.0) + t * 100.0 / 3600.0 + noise(rng)});
  }
  return out;
}

void BM_BaroHourAt100Hz(benchmark::State& state) {
  const auto samples = one_hour_at_100hz();
  munes::baro::BaroOptions options;
  options.method = static_cast<munes::baro::FloorMethod>(state.range(0));
  std::size_t transitions = 0;
  for (auto _ : state) {
    const auto result = munes::baro::process_pressure(samples, options);
    transitions = result.track.transitions.size();
    benchmark::DoNotOptimize(transitions);
  }
  state.counters["transitions"] = static_cast<double>(transitions);
  state.SetItemsProcessed(state.iterations() * samples.size());
}
BENCHMARK(BM_BaroHourAt100Hz)
    ->Arg(static_cast<int>(munes::baro::FloorMethod::kThreshold))
    ->Arg(static_cast<int>(munes::baro::FloorMethod::kPlateau))
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
