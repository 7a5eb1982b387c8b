// zstd decoding of MCAP chunks as munes reads them (bag_codec.cpp): 4 MiB
// of simulated VLP-16 scans, PointCloud2 records in the layout munes writes,
// compressed at level 1 (munes' writer) and 3 (zstd's default, what a
// recorder set to zstd writes). Figures are decompressed bytes a second on
// one core.
#include <benchmark/benchmark.h>
#include <zstd.h>

#include "../src/io/bag_codec.hpp"
#include "munes/io/point_cloud2.hpp"
#include "munes/sim/simulate.hpp"

using namespace munes;

namespace {

// Scans of building1 at full resolution, one after another as a chunk
// holds them, until 4 MiB.
const std::vector<std::uint8_t>& chunk() {
  static const std::vector<std::uint8_t> bytes = [] {
    const sim::BuildingSpec spec = sim::building_preset("building1");
    const sim::BuildingGeometry geo = sim::build_geometry(spec);
    sim::RayCaster rc(geo.solids);
    std::vector<std::uint8_t> out;
    for (int k = 0; out.size() < (4u << 20); ++k) {
      const Eigen::Isometry3d T =
          Eigen::Translation3d(10.0 + 0.1 * k, 8.0, spec.floor_z(1) + 0.75) *
          Eigen::Isometry3d::Identity();
      const Scan s = sim::simulate_vlp16_scan(
          rc, sim::Vlp16Config{}, 0.0, [&](double) { return T; }, nullptr, k + 1);
      const auto packed = io::pack_points(s.points, &PointXYZIRT::time);
      out.insert(out.end(), packed.begin(), packed.end());
    }
    out.resize(4u << 20);
    return out;
  }();
  return bytes;
}

void BM_ZstdDecodeChunk(benchmark::State& state) {
  const auto& plain = chunk();
  std::vector<std::uint8_t> packed(ZSTD_compressBound(plain.size()));
  packed.resize(ZSTD_compress(packed.data(), packed.size(), plain.data(), plain.size(),
                              static_cast<int>(state.range(0))));
  for (auto _ : state) {
    const io::Decompressed d =
        io::decompress_chunk("zstd", packed.data(), packed.size(), plain.size());
    if (!d.complete) state.SkipWithError("did not decode");
    benchmark::DoNotOptimize(d.bytes.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * plain.size()));
  state.counters["ratio"] = static_cast<double>(plain.size()) / packed.size();
}
BENCHMARK(BM_ZstdDecodeChunk)->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
