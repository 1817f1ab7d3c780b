#include "gauntlet/eval/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gauntlet::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool EmptyOrHasNaN(const std::vector<double>& values) {
  return values.empty() ||
         std::any_of(values.begin(), values.end(), [](double v) { return std::isnan(v); });
}

}  // namespace

double Percentile(const std::vector<double>& values, double p) {
  if (!(p >= 0.0 && p <= 100.0)) {
    throw std::invalid_argument("Percentile: p = " + std::to_string(p) + ": must be in [0, 100]");
  }
  if (EmptyOrHasNaN(values)) return kNaN;
  std::vector<double> x = values;
  std::sort(x.begin(), x.end());
  const double h = static_cast<double>(x.size() - 1) * p / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= x.size()) return x.back();
  const double frac = h - static_cast<double>(lo);
  // x[lo] + frac (x[lo+1] − x[lo]); x[lo] exactly when frac = 0 or the two
  // are equal, also for ±inf (two runs that never switch: +inf, not NaN).
  return frac == 0.0 || x[lo] == x[lo + 1] ? x[lo] : x[lo] + frac * (x[lo + 1] - x[lo]);
}

double Median(const std::vector<double>& values) { return Percentile(values, 50.0); }

double Max(const std::vector<double>& values) {
  if (EmptyOrHasNaN(values)) return kNaN;
  return *std::max_element(values.begin(), values.end());
}

double Reduce(Stat stat, const std::vector<double>& values) {
  switch (stat) {
    case Stat::kMedian:
      return Median(values);
    case Stat::kP90:
      return Percentile(values, 90.0);
    case Stat::kMax:
      return Max(values);
    case Stat::kPassRate:
      break;
  }
  throw std::invalid_argument("Reduce: pass_rate needs a bound; use EvaluateAssertion");
}

SeedSummary Summarize(const std::vector<double>& values) {
  return {Median(values), Percentile(values, 90.0), Max(values)};
}

}  // namespace gauntlet::eval
