#include "gauntlet/eval/assertion_eval.h"

#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "gauntlet/core/error.h"
#include "gauntlet/eval/stats.h"

namespace gauntlet::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Num(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

const char* StatName(Stat stat) {
  switch (stat) {
    case Stat::kMedian:
      return "median";
    case Stat::kP90:
      return "p90";
    case Stat::kMax:
      return "max";
    case Stat::kPassRate:
      return "pass_rate";
  }
  return "?";
}

std::string Seeds(std::size_t n) { return std::to_string(n) + (n == 1 ? " seed" : " seeds"); }

bool Meets(double value, bool is_max, double bound) {
  return is_max ? value <= bound : value >= bound;  // false for NaN
}

}  // namespace

std::string DescribeWindow(const Window& window) {
  switch (window.kind) {
    case Window::Kind::kWhole:
      return "";
    case Window::Kind::kTimes:
      return "from " + Num(window.from_s) + " s to " + Num(window.to_s) + " s";
    case Window::Kind::kDuring:
      return "during " + window.name;
    case Window::Kind::kInZone:
      return "in zone " + window.name;
  }
  return "";
}

AssertionOutcome EvaluateAssertion(const Assertion& a, const std::string& estimator,
                                   const std::vector<double>& values_per_seed,
                                   const std::vector<double>* other_values_per_seed) {
  if (a.max.has_value() == a.min.has_value()) {
    throw InputError(a.where, "expect." + a.metric, a.max ? "max and min" : "",
                     "set exactly one of max, min");
  }
  if (a.stat == Stat::kPassRate && !(a.min_rate >= 0.0 && a.min_rate <= 1.0)) {
    throw InputError(a.where, "expect." + a.metric + ".min_rate", Num(a.min_rate),
                     "must be in [0, 1]");
  }
  const bool is_max = a.max.has_value();
  const double metric_bound = is_max ? *a.max : *a.min;
  const char* op = is_max ? "<=" : ">=";

  // The quantity per seed: the metric, or its ratio to the other estimator's.
  const std::string owner = a.engine.empty() ? estimator : estimator + ":" + a.engine;
  std::string quantity = owner.empty() ? a.metric : a.metric + "[" + owner + "]";
  std::vector<double> per_seed = values_per_seed;
  if (!a.max_ratio_to.empty()) {
    if (other_values_per_seed == nullptr ||
        other_values_per_seed->size() != values_per_seed.size()) {
      throw std::invalid_argument(
          "EvaluateAssertion: max_ratio_to = " + a.max_ratio_to + " needs " +
          std::to_string(values_per_seed.size()) + " values of the other estimator, got " +
          (other_values_per_seed ? std::to_string(other_values_per_seed->size()) : "none"));
    }
    for (std::size_t k = 0; k < per_seed.size(); ++k) per_seed[k] /= (*other_values_per_seed)[k];
    quantity += " / " + a.metric + "[" + a.max_ratio_to + "]";
  }
  const std::string window_text = DescribeWindow(a.window);
  const std::string subject = window_text.empty() ? quantity : quantity + " " + window_text;
  std::size_t nan_seeds = 0;
  for (const double v : per_seed) nan_seeds += std::isnan(v) ? 1 : 0;
  const std::string where = FormatLocation(a.where);

  AssertionOutcome out;
  if (a.stat == Stat::kPassRate) {
    std::size_t meeting = 0;
    for (const double v : per_seed) meeting += Meets(v, is_max, metric_bound) ? 1 : 0;
    out.value = per_seed.empty()
                    ? kNaN
                    : static_cast<double>(meeting) / static_cast<double>(per_seed.size());
    out.bound = a.min_rate;
    out.comparison = "min";
    out.expression =
        "pass_rate(" + subject + " " + op + " " + Num(metric_bound) + ") >= " + Num(a.min_rate);
    out.passed = out.value >= out.bound;
    if (per_seed.empty()) {
      out.message = where + subject + ": no seed values, so the pass rate cannot be computed";
      return out;
    }
    out.message = where + std::to_string(meeting) + " of " + Seeds(per_seed.size()) + " have " +
                  subject + " " + op + " " + Num(metric_bound) + " (pass rate " + Num(out.value) +
                  (out.passed ? ", meets" : ", below") + " the required " + Num(a.min_rate) + ")";
    if (nan_seeds > 0) {
      out.message += "; " + a.metric + " could not be computed (NaN) for " + Seeds(nan_seeds);
    }
    return out;
  }

  out.value = Reduce(a.stat, per_seed);
  out.bound = metric_bound;
  out.comparison = is_max ? "max" : "min";
  out.expression =
      std::string(StatName(a.stat)) + "(" + subject + ") " + op + " " + Num(metric_bound);
  out.passed = Meets(out.value, is_max, metric_bound);
  const std::string lead =
      where + StatName(a.stat) + " over " + Seeds(per_seed.size()) + " of " + subject;
  if (per_seed.empty()) {
    out.message = where + subject + ": no seed values, so " + StatName(a.stat) +
                  " cannot be compared with the bound " + Num(metric_bound);
  } else if (std::isnan(out.value)) {
    out.message = where + subject + " could not be computed (NaN) for " + Seeds(nan_seeds) +
                  " of " + std::to_string(per_seed.size()) + ", so " + StatName(a.stat) +
                  " cannot be compared with the bound " + op + " " + Num(metric_bound);
  } else if (out.passed) {
    out.message =
        lead + " = " + Num(out.value) + ", within the bound " + op + " " + Num(metric_bound);
  } else {
    out.message = lead + " = " + Num(out.value) + (is_max ? ", above" : ", below") + " the bound " +
                  Num(metric_bound) + " (must be " + op + " " + Num(metric_bound) + ")";
  }
  return out;
}

}  // namespace gauntlet::eval
