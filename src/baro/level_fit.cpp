#include "munes/baro/level_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "munes/core/statistics.hpp"

namespace munes::baro {
namespace {

// Median spacing of the samples [s].
double median_spacing(const std::vector<AltitudeSample>& a) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < a.size(); ++i) dt.push_back(a[i].stamp - a[i - 1].stamp);
  return dt.empty() ? 1.0 : median(std::move(dt));
}

struct Observation {
  std::size_t plateau, knot;  // the drift between knot and knot + 1
  double share, z;            // share of knot + 1
};

}  // namespace

LevelFit fit_levels(const std::vector<AltitudeSample>& altitudes,
                    const std::vector<std::pair<double, double>>& plateaus,
                    const FloorTrackerParams& p, const std::vector<LevelTie>& ties) {
  LevelFit out;
  const std::size_t P = plateaus.size();
  if (P == 0 || altitudes.empty()) return out;
  const double t_ref = plateaus.front().first, knot = p.drift_knot_s;
  const double span = std::max(0.0, plateaus.back().second - t_ref);
  const std::size_t K = static_cast<std::size_t>(span / knot) + 2;
  const std::size_t n = P + K;

  std::vector<Observation> obs;
  std::size_t q = 0;
  for (const AltitudeSample& a : altitudes) {
    while (q < P && a.stamp > plateaus[q].second) ++q;
    if (q == P) break;
    if (a.stamp < plateaus[q].first) continue;
    const double u = (a.stamp - t_ref) / knot;
    const std::size_t k = std::min(static_cast<std::size_t>(std::max(0.0, u)), K - 2);
    obs.push_back({q, k, u - static_cast<double>(k), a.altitude_m});
  }
  // Weights in units of one independent sample of level_noise_m.
  const double c = std::min(1.0, median_spacing(altitudes) / p.noise_correlation_s);
  const double sn2 = p.level_noise_m * p.level_noise_m;
  std::vector<double> w(obs.size(), 1.0);

  Eigen::MatrixXd A;
  Eigen::LDLT<Eigen::MatrixXd> solver;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int iter = 0; iter < 5; ++iter) {
    A.setZero(n, n);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const Observation& o = obs[i];
      const std::size_t idx[3] = {o.plateau, P + o.knot, P + o.knot + 1};
      const double j[3] = {1.0, 1.0 - o.share, o.share};
      for (int r = 0; r < 3; ++r) {
        rhs(idx[r]) += c * w[i] * j[r] * o.z;
        for (int s = 0; s < 3; ++s) A(idx[r], idx[s]) += c * w[i] * j[r] * j[s];
      }
    }
    // Gauge: the drift is 0 at the first knot.
    A(P, P) += 1e6;
    // The slope turns slowly (second differences: a random walk from knot
    // to knot), and starts within max_drift_mps or so (keeps the curve
    // determined where samples are few; once, so that it does not pull every
    // interval's slope towards zero).
    const double turn = sn2 / std::pow(p.drift_slope_change_mps * knot, 2);
    for (std::size_t k = 1; k + 1 < K; ++k) {
      const std::size_t idx[3] = {P + k - 1, P + k, P + k + 1};
      const double j[3] = {1.0, -2.0, 1.0};
      for (int r = 0; r < 3; ++r)
        for (int s = 0; s < 3; ++s) A(idx[r], idx[s]) += turn * j[r] * j[s];
    }
    const double slope = sn2 / std::pow(p.max_drift_mps * knot, 2);
    A(P, P) += slope, A(P + 1, P + 1) += slope, A(P, P + 1) -= slope, A(P + 1, P) -= slope;
    for (const LevelTie& tie : ties) {
      if (tie.gap + 1 >= P || !(tie.sigma_m > 0)) continue;
      const double wt = sn2 / (tie.sigma_m * tie.sigma_m);
      const std::size_t a = tie.gap, b = tie.gap + 1;
      A(a, a) += wt, A(b, b) += wt, A(a, b) -= wt, A(b, a) -= wt;
      rhs(b) += wt * tie.dz_m, rhs(a) -= wt * tie.dz_m;
    }
    // A plateau without samples keeps a level, with a sigma that says so.
    for (std::size_t l = 0; l < P; ++l) A(l, l) += 1e-9;
    x = solver.compute(A).solve(rhs);
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const Observation& o = obs[i];
      const double model =
          x(o.plateau) + (1 - o.share) * x(P + o.knot) + o.share * x(P + o.knot + 1);
      const double r = std::abs(o.z - model);
      w[i] = r <= p.level_huber_m ? 1.0 : p.level_huber_m / r;
    }
  }
  const Eigen::MatrixXd cov = sn2 * solver.solve(Eigen::MatrixXd::Identity(n, n));
  out.level_m.assign(x.data(), x.data() + P);
  for (std::size_t l = 0; l + 1 < P; ++l) {
    out.dz_m.push_back(x(l + 1) - x(l));
    const double var = cov(l, l) + cov(l + 1, l + 1) - 2 * cov(l, l + 1);
    out.dz_sigma_m.push_back(var < 1.0 ? std::sqrt(std::max(0.0, var))
                                       : std::numeric_limits<double>::infinity());
  }
  return out;
}

}  // namespace munes::baro
