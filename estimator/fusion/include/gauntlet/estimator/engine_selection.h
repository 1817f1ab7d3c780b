// Adaptive engine selection (Super Odometry's third level, DESIGN §4): each
// exteroceptive engine's contribution to the fused estimate, axis by axis,
// and the switch that turns an engine off when its contribution stays low
// and on again once it recovers.
//
// The weight of an engine over a period is, per body axis i, its share of
// the information the exteroceptive engines brought to that axis:
//   c_i = Λ_engine,ii / (Λ_engine,ii + Λ_others,ii)
// (the inertial prediction is not an engine here: it is always on and
// carries the estimate when the others are off). An engine that brings
// little on every axis adds nothing the others do not already give: its
// contribution is max_i c_i.
//
// Fusion stays soft and per axis (the information weights do that); the
// switch only removes an engine that has contributed under a threshold
// (default 10 %) for a whole window (default 3 s, 2-4 s in the paper), and
// brings it back once its would-be contribution (the engine keeps running
// while off) has stayed above the threshold for another window.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "gauntlet/core/axes.h"
#include "gauntlet/core/error.h"
#include "gauntlet/core/messages.h"
#include "gauntlet/core/time.h"

namespace gauntlet::estimator {

struct EngineSelectionParams {
  double min_contribution = 0.10;  // (0, 1)
  double off_window_s = 3.0;       // s, > 0: low this long switches an engine off
  double on_window_s = 1.0;        // s, > 0: recovered this long switches it on
  // Throws InputError naming the field, the value and the rule.
  void Validate(std::string_view path = "estimator.params") const;
};

// Per axis, an engine's share of the information: engine / (engine + others)
// (entries in [0, 1]; 0 where the engine has none, negative values count as
// none).
Vector6d Contribution(const Vector6d& engine_information, const Vector6d& other_information);

class EngineSwitch {
 public:
  EngineSwitch(std::string engine, const EngineSelectionParams& params);

  // Feeds the engine's contribution at an update at time t (0 when it gave
  // no measurement); returns the event when the engine switches.
  std::optional<EngineEvent> Update(Timestamp t, double contribution);
  bool on() const { return on_; }
  const std::string& engine() const { return engine_; }

 private:
  std::string engine_;
  EngineSelectionParams params_;
  bool on_ = true;
  std::optional<Timestamp> since_;  // start of the current run against the state
  double extreme_ = 0.0;            // the run's largest (off) or smallest (on) contribution
};

}  // namespace gauntlet::estimator
