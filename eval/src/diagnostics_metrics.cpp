#include "gauntlet/eval/diagnostics_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string_view>

namespace gauntlet::eval {
namespace {

constexpr std::array<std::string_view, 6> kAxes = {"x", "y", "z", "roll", "pitch", "yaw"};
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Engines with per-axis weight columns (<engine>_weight_<axis>).
constexpr std::array<std::string_view, 3> kEngines = {"lidar", "vision", "learned_imu"};
// A reference row pairs with an update within this of it, ns.
constexpr Timestamp kMatchNs = 1'000'000;

bool Inside(Timestamp t, const std::vector<Interval>& window) {
  if (window.empty()) return true;
  return std::any_of(window.begin(), window.end(), [t](const Interval& i) { return t >= i.from && t <= i.to; });
}

}  // namespace

std::vector<std::string> DiagnosticsMetricNames() {
  std::vector<std::string> names;
  for (std::string_view a : kAxes) names.push_back("confidence_" + std::string(a));
  for (std::string_view a : kAxes) names.push_back("weak_fraction_" + std::string(a));
  names.push_back("weak_fraction");
  for (std::string_view a : kAxes) names.push_back("flag_latency_" + std::string(a) + "_s");
  names.push_back("obscurant_fraction");
  names.push_back("flag_precision");
  names.push_back("flag_recall");
  for (std::string_view engine : kEngines) {
    for (std::string_view a : kAxes) names.push_back(std::string(engine) + "_weight_" + std::string(a));
  }
  return names;
}

std::map<std::string, std::string> DiagnosticsMetricDefinitions() {
  std::map<std::string, std::string> out;
  for (std::string_view a : kAxes) {
    const std::string axis(a);
    out["confidence_" + axis] = "mean confidence gamma of the " + axis +
                                " axis (adaptive state direction) over the registered LiDAR updates, [0, 1]";
    out["weak_fraction_" + axis] = "fraction of registered LiDAR updates that flag the " + axis +
                                   " axis weak (gamma below the estimator's threshold)";
    out["flag_latency_" + axis + "_s"] =
        "time from the window's start to the first LiDAR update flagging the " + axis +
        " axis weak, s (NaN when none does)";
  }
  for (std::string_view e : kEngines) {
    for (std::string_view a : kAxes) {
      out[std::string(e) + "_weight_" + std::string(a)] =
          e == "learned_imu"
              ? "mean weight of the learned inertial engine's velocity on the " + std::string(a) +
                    " axis (the share of its 1 s windows the LiDAR and vision left uncovered), over the updates "
                    "that report it, [0, 1]"
              : "mean share of the exteroceptive information on the " + std::string(a) + " axis that " +
                    std::string(e == "lidar" ? "the LiDAR" : "vision") +
                    " brings (adaptive engine selection), over the updates that report it, [0, 1]";
    }
  }
  out["weak_fraction"] = "fraction of registered LiDAR updates that flag any axis weak";
  out["obscurant_fraction"] =
      "mean fraction of in-range LiDAR returns the estimator removed as airborne obscurants, per update";
  out["flag_precision"] =
      "of the (LiDAR update, axis) pairs flagged weak, the fraction the scan's noise-free Gelfand matrix at "
      "the true pose also calls weak";
  out["flag_recall"] =
      "of the (LiDAR update, axis) pairs the scan's noise-free Gelfand matrix at the true pose calls weak, the "
      "fraction flagged";
  return out;
}

std::map<std::string, double> DiagnosticsMetrics(const DiagnosticsTable& table,
                                                 const std::vector<Interval>& window,
                                                 const DiagnosticsTable* reference) {
  std::map<std::string, double> out;
  for (const std::string& name : DiagnosticsMetricNames()) out[name] = kNaN;
  // The engines' weights: the mean of each column over the updates in the
  // window that carry a value (NaN: the estimator has no such engine).
  for (std::string_view e : kEngines) {
    for (std::string_view a : kAxes) {
      const std::string name = std::string(e) + "_weight_" + std::string(a);
      const int column = table.Column(name);
      if (column < 0) continue;
      double sum = 0.0, count = 0.0;
      for (std::size_t r = 0; r < table.rows.size(); ++r) {
        const double v = table.rows[r][static_cast<std::size_t>(column)];
        if (!Inside(table.t[r], window) || std::isnan(v)) continue;
        sum += v;
        count += 1.0;
      }
      if (count > 0.0) out[name] = sum / count;
    }
  }
  const int gamma = table.Column("gamma_x");
  const int weak = table.Column("weak_x");
  const int registration = table.Column("registration");
  const int obscurant = table.Column("obscurant_fraction");
  if (gamma < 0 || weak < 0 || registration < 0) return out;
  std::array<double, 6> gamma_sum{}, weak_count{};
  std::array<Timestamp, 6> first_flag;
  first_flag.fill(-1);
  double any_weak = 0.0, registered = 0.0, obscurant_sum = 0.0, updates = 0.0;
  // Flags against the reference: both, flagged, reference-weak pairs.
  const int reference_weak = reference != nullptr ? reference->Column("weak_x") : -1;
  double both = 0.0, flagged_pairs = 0.0, reference_pairs = 0.0;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    if (!Inside(table.t[r], window)) continue;
    const std::vector<double>& row = table.rows[r];
    updates += 1.0;
    if (obscurant >= 0) obscurant_sum += row[static_cast<std::size_t>(obscurant)];
    if (row[static_cast<std::size_t>(registration)] != 0.0) continue;
    registered += 1.0;
    bool any = false;
    for (std::size_t a = 0; a < 6; ++a) {
      gamma_sum[a] += row[static_cast<std::size_t>(gamma) + a];
      const bool flagged = row[static_cast<std::size_t>(weak) + a] > 0.0;
      weak_count[a] += flagged ? 1.0 : 0.0;
      if (flagged && first_flag[a] < 0) first_flag[a] = table.t[r];
      any = any || flagged;
    }
    any_weak += any ? 1.0 : 0.0;
    if (reference_weak < 0) continue;
    const auto match = std::lower_bound(reference->t.begin(), reference->t.end(), table.t[r] - kMatchNs);
    if (match == reference->t.end() || *match > table.t[r] + kMatchNs) continue;
    const std::vector<double>& ref = reference->rows[static_cast<std::size_t>(match - reference->t.begin())];
    for (std::size_t a = 0; a < 6; ++a) {
      const bool flagged = row[static_cast<std::size_t>(weak) + a] > 0.0;
      const bool truly = ref[static_cast<std::size_t>(reference_weak) + a] > 0.0;
      both += flagged && truly ? 1.0 : 0.0;
      flagged_pairs += flagged ? 1.0 : 0.0;
      reference_pairs += truly ? 1.0 : 0.0;
    }
  }
  if (flagged_pairs > 0.0) out["flag_precision"] = both / flagged_pairs;
  if (reference_pairs > 0.0) out["flag_recall"] = both / reference_pairs;
  if (updates > 0.0 && obscurant >= 0) out["obscurant_fraction"] = obscurant_sum / updates;
  if (registered == 0.0) return out;
  const Timestamp start = window.empty() ? table.t.front() : window.front().from;
  for (std::size_t a = 0; a < 6; ++a) {
    const std::string axis(kAxes[a]);
    out["confidence_" + axis] = gamma_sum[a] / registered;
    out["weak_fraction_" + axis] = weak_count[a] / registered;
    if (first_flag[a] >= 0) out["flag_latency_" + axis + "_s"] = ToSeconds(first_flag[a] - start);
  }
  out["weak_fraction"] = any_weak / registered;
  return out;
}

}  // namespace gauntlet::eval
