#include "gauntlet/estimator/engine_selection.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

namespace gauntlet::estimator {
namespace {

void Require(bool ok, std::string_view path, const char* field, double value, const char* rule) {
  if (!ok) {
    std::ostringstream s;
    s << path << "." << field << " = " << value << ": " << rule;
    throw InputError(s.str());
  }
}

std::string Fixed(double x, int digits) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(digits);
  s << x;
  return s.str();
}

}  // namespace

void EngineSelectionParams::Validate(std::string_view path) const {
  Require(min_contribution > 0 && min_contribution < 1, path, "engine_min_contribution", min_contribution,
          "must be in (0, 1)");
  Require(off_window_s > 0 && std::isfinite(off_window_s), path, "engine_off_window_s", off_window_s,
          "must be finite and > 0");
  Require(on_window_s > 0 && std::isfinite(on_window_s), path, "engine_on_window_s", on_window_s,
          "must be finite and > 0");
}

Vector6d Contribution(const Vector6d& engine_information, const Vector6d& other_information) {
  Vector6d c = Vector6d::Zero();
  for (int i = 0; i < 6; ++i) {
    const double e = std::max(engine_information(i), 0.0);
    const double total = e + std::max(other_information(i), 0.0);
    c(i) = total > 0.0 && std::isfinite(total) ? e / total : 0.0;
  }
  return c;
}

EngineSwitch::EngineSwitch(std::string engine, const EngineSelectionParams& params)
    : engine_(std::move(engine)), params_(params) {}

std::optional<EngineEvent> EngineSwitch::Update(Timestamp t, double contribution) {
  const double threshold = params_.min_contribution;
  // A run against the state: below the threshold while on, at or above it
  // while off.
  const bool against = on_ ? contribution < threshold : contribution >= threshold;
  if (!against) {
    since_.reset();
    return std::nullopt;
  }
  if (!since_) {
    since_ = t;
    extreme_ = contribution;
  }
  extreme_ = on_ ? std::max(extreme_, contribution) : std::min(extreme_, contribution);
  const double window = on_ ? params_.off_window_s : params_.on_window_s;
  const double run_s = ToSeconds(t - *since_);
  if (run_s < window) return std::nullopt;
  EngineEvent event;
  event.t = t;
  event.engine = engine_;
  event.on = !on_;
  event.reason = on_ ? "contribution at most " + Fixed(extreme_, 3) + " < " + FormatNumber(threshold) + " for " +
                           Fixed(run_s, 1) + " s"
                     : "contribution at least " + Fixed(extreme_, 3) + " >= " + FormatNumber(threshold) + " for " +
                           Fixed(run_s, 1) + " s";
  on_ = !on_;
  since_.reset();
  return event;
}

}  // namespace gauntlet::estimator
