#include "gauntlet/reports/report_json.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "gauntlet/core/error.h"
#include "gauntlet/reports/seed_stats.h"
#include "text_util.h"

namespace gauntlet::reports {

namespace {

using nlohmann::json;

// A number, or null when it is not finite (JSON has neither NaN nor inf).
json Number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json MetricsObject(const std::map<std::string, double>& metrics) {
  json out = json::object();
  for (const auto& [name, value] : metrics) out[name] = Number(value);
  return out;
}

json EstimatorJson(const EstimatorResult& estimator) {
  json out;
  out["type"] = estimator.type;
  json by_seed = json::object();
  for (const EstimatorSeedResult& seed : estimator.seeds) {
    by_seed[std::to_string(seed.seed)] = MetricsObject(seed.metrics);
  }
  json medians = json::object();
  json stats = json::object();
  for (const auto& [name, s] : MetricStatsOverSeeds(estimator)) {
    medians[name] = Number(s.summary.median);
    stats[name] = {{"median", Number(s.summary.median)},
                   {"p90", Number(s.summary.p90)},
                   {"max", Number(s.summary.max)}};
  }
  out["metrics"] = std::move(medians);
  out["metrics_by_seed"] = std::move(by_seed);
  // How many published estimates carried each status, per seed.
  json status = json::object();
  for (const EstimatorSeedResult& seed : estimator.seeds) {
    json counts = json::object();
    for (const EstimatorStatus st : {EstimatorStatus::kNotInitialized, EstimatorStatus::kOk,
                                     EstimatorStatus::kDegraded, EstimatorStatus::kDiverged}) {
      counts[ToString(st)] = std::count_if(seed.estimate.begin(), seed.estimate.end(),
                                           [st](const StateEstimate& e) { return e.status == st; });
    }
    status[std::to_string(seed.seed)] = std::move(counts);
  }
  out["status_counts_by_seed"] = std::move(status);
  // Engine switches (adaptive engine selection), per seed, in time order.
  json events = json::object();
  for (const EstimatorSeedResult& seed : estimator.seeds) {
    json list = json::array();
    for (const EngineEvent& e : seed.engine_events) {
      list.push_back({{"t_s", ToSeconds(e.t)}, {"engine", e.engine}, {"switch", e.on ? "on" : "off"},
                      {"reason", e.reason}});
    }
    events[std::to_string(seed.seed)] = std::move(list);
  }
  if (!estimator.seeds.empty() && estimator.seeds.front().engine_selection) {
    out["engine_events_by_seed"] = std::move(events);
  }
  out["metric_stats"] = std::move(stats);
  return out;
}

}  // namespace

json ToJson(const RunReport& report) {
  json out;
  out["schema"] = kReportSchema;
  out["scenario"] = report.scenario_name;
  out["scenario_file"] = report.scenario_file;
  out["description"] = report.description;
  out["seed"] = report.seeds.empty() ? json(nullptr) : json(report.seeds.front());
  out["seeds"] = report.seeds;
  out["passed"] = report.passed();
  out["config"] = report.config;
  out["timing"] = {{"wall_s", Number(report.timing.wall_s)},
                   {"sim_s", Number(report.timing.sim_s)},
                   {"realtime_factor", Number(report.timing.realtime_factor())}};
  json assertions = json::array();
  for (const AssertionResult& a : report.assertions) {
    assertions.push_back({{"expression", a.expression},
                          {"metric", a.metric},
                          {"estimator", a.estimator},
                          {"comparison", a.comparison},
                          {"value", Number(a.value)},
                          {"bound", Number(a.bound)},
                          {"passed", a.passed},
                          {"message", a.message}});
  }
  out["assertions"] = std::move(assertions);
  json estimators = json::object();
  for (const EstimatorResult& estimator : report.estimators) {
    if (estimators.contains(estimator.name)) {
      throw RunError("report for scenario '" + report.scenario_name + "': estimator name '" +
                     estimator.name + "' appears twice; names must be unique");
    }
    estimators[estimator.name] = EstimatorJson(estimator);
  }
  out["estimators"] = std::move(estimators);
  json sensor_metrics = json::object();
  for (std::size_t i = 0; i < report.sensor_metrics.size() && i < report.seeds.size(); ++i) {
    sensor_metrics[std::to_string(report.seeds[i])] = MetricsObject(report.sensor_metrics[i]);
  }
  out["sensor_metrics_by_seed"] = std::move(sensor_metrics);
  json timeline = json::array();
  for (const TimelineSpan& span : report.timeline) {
    timeline.push_back({{"label", span.label},
                        {"kind", span.kind},
                        {"from_s", Number(span.from_s)},
                        {"to_s", Number(span.to_s)}});
  }
  out["timeline"] = std::move(timeline);
  json definitions = json::object();
  for (const auto& [name, text] : report.metric_definitions) definitions[name] = text;
  out["metric_definitions"] = std::move(definitions);
  out["evaluation"] = MetricsObject(report.evaluation);
  return out;
}

std::string ReportJsonText(const RunReport& report) {
  std::string text = ToJson(report).dump(2, ' ', false, json::error_handler_t::replace);
  text += '\n';
  return text;
}

void WriteReportJson(const std::filesystem::path& path, const RunReport& report) {
  internal::WriteFileAtomically(path, ReportJsonText(report));
}

}  // namespace gauntlet::reports
