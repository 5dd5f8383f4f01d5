#include "framesim/quadrature/influence_truncation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"

namespace framesim::quadrature {

double influence_reach(const Sample& sample, const shape_functions::Influence& influence) {
  const double r = sample.volume > 0.0 ? std::sqrt(std::max(0.0, sample.moments.second.trace() / sample.volume)) : 0.0;
  return std::abs(influence.weight) + r * influence.gradient.norm() + 0.5 * r * r * influence.hessian.norm();
}

namespace {

/// Truncates one sample's list; returns the largest dropped reach, or -1 when nothing was dropped.
double truncate_sample(const InfluenceTruncation& truncation, Sample& sample) {
  std::vector<shape_functions::Influence>& list = sample.influences;
  const std::size_t n = list.size();
  if (n <= 1 || sample.rigid_frame >= 0)
    return -1.0;
  std::vector<double> reach(n);
  for (std::size_t i = 0; i < n; ++i)
    reach[i] = influence_reach(sample, list[i]);
  // Candidates by decreasing reach (ties: the list's order, which is by decreasing weight).
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return reach[a] > reach[b]; });
  std::vector<char> keep(n, 0);
  keep[0] = 1;        // the largest weight (the list is sorted by decreasing weight)
  keep[order[0]] = 1; // the largest reach
  std::size_t kept = keep[0] + (order[0] != 0 ? 1 : 0);
  const std::size_t cap = truncation.max_influences > 0 ? static_cast<std::size_t>(truncation.max_influences) : n;
  for (const std::size_t i : order) {
    if (keep[i] != 0)
      continue;
    if (kept >= cap || reach[i] < truncation.threshold)
      break; // the rest have less reach still
    keep[i] = 1;
    ++kept;
  }
  if (kept == n)
    return -1.0;
  double dropped_reach = 0.0, kept_weight = 0.0, dropped_weight = 0.0;
  Eigen::Vector3d dropped_gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d dropped_hessian = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i] != 0) {
      kept_weight += list[i].weight;
    } else {
      dropped_reach = std::max(dropped_reach, reach[i]);
      dropped_weight += list[i].weight;
      dropped_gradient += list[i].gradient;
      dropped_hessian += list[i].hessian;
    }
  }
  // The largest weight is kept and the weights sum to 1 over at most n frames, so kept_weight ≥ 1/n > 0.
  FRAMESIM_CHECK(kept_weight > 0.0, "truncate_influences: the kept influences have no weight");
  std::vector<shape_functions::Influence> out;
  out.reserve(kept);
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i] == 0)
      continue;
    shape_functions::Influence f = list[i];
    const double c = f.weight / kept_weight;
    f.weight += c * dropped_weight;
    f.gradient += c * dropped_gradient;
    f.hessian += c * dropped_hessian;
    out.push_back(f);
  }
  // Kept weights grow by the common factor 1 + dropped_weight / kept_weight: the order by weight stays, but a
  // kept zero-weight face frame stays at zero, after the positive ones, as it was.
  list = std::move(out);
  return dropped_reach;
}

} // namespace

TruncationReport truncate_influences(const InfluenceTruncation& truncation, Samples& samples) {
  validate(truncation, "influence truncation");
  TruncationReport report;
  for (const Sample& s : samples.samples)
    report.influences_before += s.influences.size();
  if (!truncation.active()) {
    report.influences_after = report.influences_before;
    return report;
  }
  std::vector<double> dropped(samples.size(), 0.0);
  tbb::parallel_for(std::size_t{0}, samples.size(),
                    [&](std::size_t s) { dropped[s] = truncate_sample(truncation, samples.samples[s]); });
  for (std::size_t s = 0; s < samples.size(); ++s) {
    report.influences_after += samples.samples[s].influences.size();
    if (dropped[s] >= 0.0) {
      ++report.samples_changed;
      report.largest_dropped_reach = std::max(report.largest_dropped_reach, dropped[s]);
    }
  }
  return report;
}

} // namespace framesim::quadrature
