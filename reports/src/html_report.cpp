#include "gauntlet/reports/html_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gauntlet/reports/seed_stats.h"
#include "text_util.h"

namespace gauntlet::reports {

namespace {

using internal::EscapeXml;
using internal::EscapeXmlAttribute;
using internal::FormatDouble;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// An estimate farther than this from every true pose is not compared.
constexpr Timestamp kMaxAssociationGap = 100'000'000;  // ns
// Estimators are drawn in these colours (Tableau 10 without its grey), in
// scenario order; ground truth is drawn in kTruthColour.
constexpr std::array<const char*, 9> kPalette = {"#1f77b4", "#d62728", "#2ca02c",
                                                 "#9467bd", "#ff7f0e", "#8c564b",
                                                 "#e377c2", "#17becf", "#bcbd22"};
constexpr const char* kTruthColour = "#222222";
// Timeline spans are shaded by kind; zones always in kZoneColour.
constexpr std::array<const char*, 7> kSpanPalette = {"#f58518", "#e45756", "#54a24b", "#b279a2",
                                                     "#eeca3b", "#9d755d", "#72b7b2"};
constexpr const char* kZoneColour = "#4c78a8";
// Per-seed metric columns are shown up to this many seeds.
constexpr std::size_t kMaxSeedColumns = 8;

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

// A line on a plot. A point with a NaN coordinate breaks the line.
struct Line {
  std::string label;
  std::string colour;
  std::string dash;  // SVG stroke-dasharray, empty for solid
  double width = 1.5;
  std::vector<Point2> points;
};

// A legend entry: a line sample or, when `swatch`, a filled square.
struct LegendEntry {
  std::string label;
  std::string colour;
  std::string dash;
  bool swatch = false;
};

// Affine map from data units to pixels.
struct Scale {
  double data_lo = 0.0;
  double data_hi = 1.0;
  double px_lo = 0.0;
  double px_hi = 1.0;
  double Map(double v) const {
    return px_lo + (v - data_lo) * (px_hi - px_lo) / (data_hi - data_lo);
  }
};

// Pixel coordinate text: two decimals are plenty and keep files small.
std::string Px(double v) { return FormatDouble("%.2f", v); }

// A value in a table: 4 significant digits, "n/a" for NaN.
std::string Value(double v) { return std::isnan(v) ? "n/a" : FormatDouble("%.4g", v); }

bool IsFinite(const Point2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// 1, 2 or 5 times a power of ten, the smallest not below `raw`.
double NiceStep(double raw) {
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw * (1.0 - 1e-9)) return m * magnitude;
  }
  return 10.0 * magnitude;
}

// Multiples of `step` inside [lo, hi].
std::vector<double> Ticks(double lo, double hi, double step) {
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9);
  for (double k = first; k * step <= hi + 1e-9 * step && ticks.size() < 64; k += 1.0) {
    const double v = k * step;
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return ticks;
}

// A tick label with as many decimals as the step needs.
std::string TickLabel(double v, double step) {
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  char format[16];
  std::snprintf(format, sizeof(format), "%%.%df", std::min(decimals, 9));
  return FormatDouble(format, v);
}

// Keeps every k-th point (and the last) so that at most max_points remain.
std::vector<Point2> Thin(const std::vector<Point2>& points, std::size_t max_points) {
  if (points.size() <= max_points) return points;
  const std::size_t stride = (points.size() + max_points - 2) / (max_points - 1);
  std::vector<Point2> out;
  for (std::size_t i = 0; i < points.size(); i += stride) out.push_back(points[i]);
  if ((points.size() - 1) % stride != 0) out.push_back(points.back());
  return out;
}

// Thins runs between breaks (NaN points) alike, keeping every break and
// each run's ends.
std::vector<Point2> ThinKeepingBreaks(const std::vector<Point2>& points, std::size_t max_points) {
  if (points.size() <= max_points) return points;
  const std::size_t stride = (points.size() + max_points - 1) / max_points;
  std::vector<Point2> out;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool end_of_run = i + 1 == points.size() || !IsFinite(points[i + 1]) || !IsFinite(points[i]) ||
                            i == 0 || !IsFinite(points[i - 1]);
    if (end_of_run || i % stride == 0) out.push_back(points[i]);
  }
  return out;
}

// Splits the points into max_points / 2 equal index buckets and keeps each
// bucket's lowest and highest y in time order, so peaks survive. A bucket
// holding a break (NaN) keeps the break.
std::vector<Point2> ThinKeepingExtremes(const std::vector<Point2>& points, std::size_t max_points) {
  if (points.size() <= max_points) return points;
  const std::size_t buckets = max_points / 2;
  std::vector<Point2> out;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t begin = b * points.size() / buckets;
    const std::size_t end = (b + 1) * points.size() / buckets;
    std::size_t lo = end;
    std::size_t hi = end;
    bool has_break = false;
    for (std::size_t i = begin; i < end; ++i) {
      if (!IsFinite(points[i])) {
        has_break = true;
        continue;
      }
      if (lo == end || points[i].y < points[lo].y) lo = i;
      if (hi == end || points[i].y > points[hi].y) hi = i;
    }
    if (lo == end) {
      if (has_break) out.push_back({kNaN, kNaN});
      continue;
    }
    out.push_back(points[std::min(lo, hi)]);
    if (lo != hi) out.push_back(points[std::max(lo, hi)]);
    if (has_break) out.push_back({kNaN, kNaN});
  }
  return out;
}

// An SVG path through the points; NaN points start a new sub-path.
std::string PathElement(const Line& line, const Scale& x, const Scale& y,
                        const std::string& clip_id) {
  std::string d;
  bool pen_down = false;
  for (const Point2& p : line.points) {
    if (!IsFinite(p)) {
      pen_down = false;
      continue;
    }
    d += pen_down ? " L" : (d.empty() ? "M" : " M");
    d += Px(x.Map(p.x)) + " " + Px(y.Map(p.y));
    pen_down = true;
  }
  if (d.empty()) return "";
  std::string out = "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + line.colour +
                    "\" stroke-width=\"" + Px(line.width) + "\" stroke-linejoin=\"round\"";
  if (!line.dash.empty()) out += " stroke-dasharray=\"" + line.dash + "\"";
  out +=
      " clip-path=\"url(#" + clip_id + ")\"><title>" + EscapeXml(line.label) + "</title></path>\n";
  return out;
}

// Label text shortened to `max_chars` code points (UTF-8 aware).
std::string Shorten(const std::string& text, std::size_t max_chars) {
  std::size_t chars = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) continue;
    if (chars == max_chars) return text.substr(0, i) + "\xE2\x80\xA6";  // "…"
    ++chars;
  }
  return text;
}

std::string Legend(const std::vector<LegendEntry>& entries, double left, double top) {
  std::string out;
  double y = top;
  for (const LegendEntry& e : entries) {
    if (e.swatch) {
      out += "<rect x=\"" + Px(left) + "\" y=\"" + Px(y - 6) +
             "\" width=\"22\" height=\"10\" fill=\"" + e.colour + "\" fill-opacity=\"0.35\"/>";
    } else {
      out += "<line x1=\"" + Px(left) + "\" y1=\"" + Px(y - 1) + "\" x2=\"" + Px(left + 22) +
             "\" y2=\"" + Px(y - 1) + "\" stroke=\"" + e.colour + "\" stroke-width=\"2.5\"" +
             (e.dash.empty() ? "" : " stroke-dasharray=\"" + e.dash + "\"") + "/>";
    }
    out += "<text x=\"" + Px(left + 28) + "\" y=\"" + Px(y + 3) + "\">" +
           EscapeXml(Shorten(e.label, 26)) + "<title>" + EscapeXml(e.label) + "</title></text>\n";
    y += 18;
  }
  return out;
}

// Grid lines, tick labels and axis titles of a plot area.
std::string Axes(const Scale& x, const Scale& y, double x_step, double y_step,
                 const std::string& x_title, const std::string& y_title) {
  std::string out;
  const double left = x.px_lo, right = x.px_hi, top = y.px_hi, bottom = y.px_lo;
  for (const double v : Ticks(x.data_lo, x.data_hi, x_step)) {
    const std::string px = Px(x.Map(v));
    out += "<line class=\"grid\" x1=\"" + px + "\" y1=\"" + Px(top) + "\" x2=\"" + px + "\" y2=\"" +
           Px(bottom) + "\"/><text x=\"" + px + "\" y=\"" + Px(bottom + 16) +
           "\" text-anchor=\"middle\">" + TickLabel(v, x_step) + "</text>\n";
  }
  for (const double v : Ticks(y.data_lo, y.data_hi, y_step)) {
    const std::string py = Px(y.Map(v));
    out += "<line class=\"grid\" x1=\"" + Px(left) + "\" y1=\"" + py + "\" x2=\"" + Px(right) +
           "\" y2=\"" + py + "\"/><text x=\"" + Px(left - 6) + "\" y=\"" + Px(y.Map(v) + 4) +
           "\" text-anchor=\"end\">" + TickLabel(v, y_step) + "</text>\n";
  }
  out += "<rect class=\"frame\" fill=\"none\" stroke=\"#999\" x=\"" + Px(left) + "\" y=\"" + Px(top) + "\" width=\"" +
         Px(right - left) + "\" height=\"" + Px(bottom - top) + "\"/>\n";
  out += "<text x=\"" + Px((left + right) / 2) + "\" y=\"" + Px(bottom + 34) +
         "\" text-anchor=\"middle\">" + EscapeXml(x_title) + "</text>\n";
  out += "<text transform=\"translate(" + Px(left - 46) + " " + Px((top + bottom) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + EscapeXml(y_title) + "</text>\n";
  return out;
}

std::string ClipPath(const std::string& id, const Scale& x, const Scale& y) {
  return "<defs><clipPath id=\"" + id + "\"><rect x=\"" + Px(x.px_lo) + "\" y=\"" + Px(y.px_hi) +
         "\" width=\"" + Px(x.px_hi - x.px_lo) + "\" height=\"" + Px(y.px_lo - y.px_hi) +
         "\"/></clipPath></defs>\n";
}

const char* EstimatorColour(std::size_t index) { return kPalette[index % kPalette.size()]; }

// Past the palette, colours repeat with a dash pattern.
std::string EstimatorDash(std::size_t index) {
  return index < kPalette.size() ? "" : (index < 2 * kPalette.size() ? "6 3" : "2 2");
}

// Axis-aligned bounds of finite points.
struct Bounds {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();
  bool empty() const { return min_x > max_x; }
  void Add(const Point2& p) {
    if (!IsFinite(p)) return;
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
    min_y = std::min(min_y, p.y);
    max_y = std::max(max_y, p.y);
  }
};

std::vector<Point2> TopDown(const GroundTruthTrajectory& truth) {
  std::vector<Point2> points;
  points.reserve(truth.size());
  for (const GroundTruthState& s : truth) {
    points.push_back({s.X_WB.translation().x(), s.X_WB.translation().y()});
  }
  return points;
}

std::vector<Point2> TopDown(const Trajectory& estimate) {
  std::vector<Point2> points;
  points.reserve(estimate.size());
  for (const StateEstimate& s : estimate) {
    if (s.status == EstimatorStatus::kNotInitialized) continue;
    points.push_back({s.X_WB.translation().x(), s.X_WB.translation().y()});
  }
  return points;
}

const GroundTruthTrajectory* PrimaryTruth(const RunReport& report) {
  return report.truth.empty() || report.truth.front().empty() ? nullptr : &report.truth.front();
}

const Trajectory* PrimaryEstimate(const EstimatorResult& estimator) {
  return estimator.seeds.empty() || estimator.seeds.front().estimate.empty()
             ? nullptr
             : &estimator.seeds.front().estimate;
}

// A top-down (x-y) plot of the lines, one metre the same length on both
// axes. `lines[0]` is ground truth when `with_truth` (drawn first, under
// the rest, with a start marker); the view holds the truth and the lines
// within one truth extent of it.
std::string TopDownPlot(const std::vector<Line>& lines, const std::vector<LegendEntry>& legend, bool with_truth,
                        const std::string& title, const std::string& clip) {
  Bounds truth_bounds;
  if (with_truth) {
    for (const Point2& p : lines.front().points) truth_bounds.Add(p);
  }
  Bounds bounds = truth_bounds;
  // An estimate that runs away must not shrink the truth to a dot: the view
  // extends at most one truth extent (at least 1 m) beyond the truth.
  Bounds limit;
  if (!truth_bounds.empty()) {
    const double reach = std::max(
        {truth_bounds.max_x - truth_bounds.min_x, truth_bounds.max_y - truth_bounds.min_y, 1.0});
    limit.Add({truth_bounds.min_x - reach, truth_bounds.min_y - reach});
    limit.Add({truth_bounds.max_x + reach, truth_bounds.max_y + reach});
  }
  bool clipped = false;
  for (const Line& line : lines) {
    for (const Point2& p : line.points) {
      if (!IsFinite(p)) continue;
      if (!limit.empty() &&
          (p.x < limit.min_x || p.x > limit.max_x || p.y < limit.min_y || p.y > limit.max_y)) {
        clipped = true;
        continue;
      }
      bounds.Add(p);
    }
  }
  if (bounds.empty()) return "<p class=\"note\">No trajectory was recorded.</p>\n";

  constexpr double kLeft = 64, kTop = 12, kWidth = 640, kHeight = 480, kLegendWidth = 230;
  const double pad =
      0.05 * std::max({bounds.max_x - bounds.min_x, bounds.max_y - bounds.min_y, 0.5});
  const double cx = 0.5 * (bounds.min_x + bounds.max_x);
  const double cy = 0.5 * (bounds.min_y + bounds.max_y);
  const double dx = bounds.max_x - bounds.min_x + 2 * pad;
  const double dy = bounds.max_y - bounds.min_y + 2 * pad;
  const double m_per_px = std::max(dx / kWidth, dy / kHeight);  // equal scaling
  const Scale x{cx - 0.5 * kWidth * m_per_px, cx + 0.5 * kWidth * m_per_px, kLeft, kLeft + kWidth};
  const Scale y{cy - 0.5 * kHeight * m_per_px, cy + 0.5 * kHeight * m_per_px, kTop + kHeight, kTop};
  const double step = NiceStep(kWidth * m_per_px / 8);

  std::string svg = "<svg class=\"plot\" viewBox=\"0 0 " + Px(kLeft + kWidth + kLegendWidth) + " " +
                    Px(kTop + kHeight + 44) + "\" width=\"" + Px(kLeft + kWidth + kLegendWidth) +
                    "\" height=\"" + Px(kTop + kHeight + 44) + "\" role=\"img\">\n";
  svg += "<title>" + EscapeXml(title) + "</title>\n";
  svg += ClipPath(clip, x, y);
  svg += Axes(x, y, step, step, "x [m]", "y [m]");
  for (const Line& line : lines) svg += PathElement(line, x, y, clip);
  if (with_truth && !lines.front().points.empty() && IsFinite(lines.front().points.front())) {
    const Point2 start = lines.front().points.front();
    svg += "<circle cx=\"" + Px(x.Map(start.x)) + "\" cy=\"" + Px(y.Map(start.y)) +
           "\" r=\"4\" fill=\"" + kTruthColour + "\"><title>start</title></circle>\n";
  }
  svg += Legend(legend, kLeft + kWidth + 16, kTop + 12);
  svg += "</svg>\n";
  if (clipped) {
    svg += "<p class=\"note\">Estimates that leave the shown area are cut off at its edge.</p>\n";
  }
  return svg;
}

std::string PrimarySeed(const RunReport& report) {
  return report.seeds.empty() ? std::string("?") : std::to_string(report.seeds.front());
}

// Top-down (x-y) plot of every estimator's primary-seed trajectory against
// ground truth.
std::string TrajectoryPlot(const RunReport& report) {
  std::vector<Line> lines;
  std::vector<LegendEntry> legend;
  const GroundTruthTrajectory* truth = PrimaryTruth(report);
  if (truth != nullptr) {
    lines.push_back({"ground truth", kTruthColour, "", 2.5, Thin(TopDown(*truth), kMaxPlotPoints)});
    legend.push_back({lines.back().label, kTruthColour, "", false});
  }
  for (std::size_t i = 0; i < report.estimators.size(); ++i) {
    const EstimatorResult& estimator = report.estimators[i];
    const Trajectory* estimate = PrimaryEstimate(estimator);
    LegendEntry entry{estimator.name, EstimatorColour(i), EstimatorDash(i), false};
    if (estimate == nullptr) entry.label += " (no estimate)";
    legend.push_back(entry);
    if (estimate == nullptr) continue;
    lines.push_back(
        {estimator.name, entry.colour, entry.dash, 1.5, Thin(TopDown(*estimate), kMaxPlotPoints)});
  }
  if (lines.empty()) return "<p class=\"note\">No trajectory was recorded.</p>\n";
  return TopDownPlot(lines, legend, truth != nullptr, "Top-down trajectories, seed " + PrimarySeed(report),
                     "clip-xy");
}

// Which engines carry a LiDAR update's period (the engine selection's
// per-axis weights): an axis is carried by the switched-on engine with the
// larger share of its information, by the inertial engine when neither
// switched-on engine measures it. Periods are classed by their axes; an
// inertial period is the learned inertial engine's while it is on.
enum class Carrier { kLidar, kVision, kLidarAndVision, kInertial, kPartlyInertial, kLearnedInertial };
constexpr std::array<const char*, 6> kCarrierLabels = {"LiDAR", "vision", "LiDAR + vision",
                                                       "inertial", "partly inertial", "learned inertial"};
constexpr std::array<const char*, 6> kCarrierColours = {"#1f77b4", "#ff7f0e", "#2ca02c",
                                                        "#7f7f7f", "#d62728", "#9467bd"};

Carrier CarrierOf(const DiagnosticsTable& d, std::size_t r, int lidar_w, int vision_w, int lidar_on,
                  int vision_on, int learned_on) {
  const std::vector<double>& row = d.rows[r];
  const auto at = [&row](int c, int a = 0) { return c < 0 ? kNaN : row[static_cast<std::size_t>(c + a)]; };
  const bool l_on = lidar_on < 0 || at(lidar_on) != 0.0;
  const bool v_on = vision_on >= 0 && at(vision_on) == 1.0;
  int by_lidar = 0, by_vision = 0;
  for (int a = 0; a < 6; ++a) {
    const double l = l_on ? at(lidar_w, a) : 0.0;
    const double v = v_on && vision_w >= 0 ? at(vision_w, a) : 0.0;
    if (!(l > 0.0) && !(v > 0.0)) continue;
    (v > l ? by_vision : by_lidar) += 1;
  }
  if (by_lidar + by_vision < 6) {
    if (learned_on >= 0 && at(learned_on) == 1.0) return Carrier::kLearnedInertial;
    return by_lidar + by_vision == 0 ? Carrier::kInertial : Carrier::kPartlyInertial;
  }
  if (by_vision == 0) return Carrier::kLidar;
  return by_lidar == 0 ? Carrier::kVision : Carrier::kLidarAndVision;
}

// The primary seed's estimate of one estimator that weighs LiDAR against
// vision, top down, each stretch between two LiDAR updates coloured by the
// engines that carry it (CarrierOf); empty for an estimator without both
// engines' weights (a LiDAR-only estimate is the LiDAR's throughout).
std::string CarrierTrajectoryPlot(const RunReport& report, const EstimatorResult& estimator, std::size_t index) {
  if (estimator.seeds.empty()) return "";
  const DiagnosticsTable& d = estimator.seeds.front().diagnostics;
  const int lidar_w = d.Column("lidar_weight_x");
  const int vision_w = d.Column("vision_weight_x");
  if (lidar_w < 0 || vision_w < 0 || d.rows.empty()) return "";
  if (std::none_of(d.rows.begin(), d.rows.end(),
                   [vision_w](const std::vector<double>& row) { return std::isfinite(row[static_cast<std::size_t>(vision_w)]); })) {
    return "";
  }
  const Trajectory* estimate = PrimaryEstimate(estimator);
  if (estimate == nullptr) return "";
  const int lidar_on = d.Column("lidar_on");
  const int vision_on = d.Column("vision_on");
  const int learned_on = d.Column("learned_on");
  std::vector<Line> lines;
  std::vector<LegendEntry> legend;
  const GroundTruthTrajectory* truth = PrimaryTruth(report);
  if (truth != nullptr) {
    lines.push_back({"ground truth", "#bbbbbb", "", 4.0, Thin(TopDown(*truth), kMaxPlotPoints)});
    legend.push_back({"ground truth", "#bbbbbb", "", false});
  }
  std::array<Line, kCarrierLabels.size()> by_carrier;
  for (std::size_t c = 0; c < by_carrier.size(); ++c) by_carrier[c] = {kCarrierLabels[c], kCarrierColours[c], "", 2.0, {}};
  // Each estimate sample joins the line of the period it falls in (the
  // update that closes it); a line breaks wherever another carrier takes over.
  std::size_t r = 0;
  int previous = -1;
  for (const StateEstimate& s : *estimate) {
    if (s.status == EstimatorStatus::kNotInitialized) continue;
    while (r + 1 < d.rows.size() && d.t[r] < s.t) ++r;
    const int carrier = static_cast<int>(CarrierOf(d, r, lidar_w, vision_w, lidar_on, vision_on, learned_on));
    const Point2 p{s.X_WB.translation().x(), s.X_WB.translation().y()};
    if (carrier != previous && previous >= 0) {
      by_carrier[static_cast<std::size_t>(previous)].points.push_back(p);  // no gap between colours
      by_carrier[static_cast<std::size_t>(previous)].points.push_back({kNaN, kNaN});
    }
    by_carrier[static_cast<std::size_t>(carrier)].points.push_back(p);
    previous = carrier;
  }
  for (Line& line : by_carrier) {
    if (line.points.empty()) continue;
    legend.push_back({line.label, line.colour, "", false});
    line.points = ThinKeepingBreaks(line.points, kMaxPlotPoints);
    lines.push_back(std::move(line));
  }
  return TopDownPlot(lines, legend, truth != nullptr,
                     "Trajectory of " + estimator.name + " by the engines carrying it, seed " + PrimarySeed(report),
                     "clip-carrier-" + std::to_string(index));
}

// |p_est - p_true| over time (s) against the true pose nearest in time; a
// NaN point where an estimate had no true pose within kMaxAssociationGap.
std::vector<Point2> PositionError(const Trajectory& estimate, const GroundTruthTrajectory& truth) {
  std::vector<Point2> points;
  points.reserve(estimate.size());
  for (const StateEstimate& s : estimate) {
    if (s.status == EstimatorStatus::kNotInitialized) continue;
    auto it = std::lower_bound(truth.begin(), truth.end(), s.t,
                               [](const GroundTruthState& g, Timestamp t) { return g.t < t; });
    if (it == truth.end() || (it != truth.begin() && s.t - std::prev(it)->t < it->t - s.t)) {
      it = std::prev(it);
    }
    const Timestamp gap = it->t > s.t ? it->t - s.t : s.t - it->t;
    if (gap > kMaxAssociationGap) {
      if (!points.empty() && IsFinite(points.back())) points.push_back({kNaN, kNaN});
      continue;
    }
    points.push_back({ToSeconds(s.t), (s.X_WB.translation() - it->X_WB.translation()).norm()});
  }
  return points;
}

// Rows for the span labels above the error plot.
struct LabelLayout {
  std::vector<std::size_t> lane;  // row of each span's label, 0 = top
  std::size_t lanes = 0;          // rows used
};

// Puts each span label (spans in time order) in the first row where it does
// not overlap the previous label, using at most max_lanes rows.
LabelLayout LayoutLabels(const std::vector<TimelineSpan>& spans, const Scale& x,
                         std::size_t max_lanes) {
  LabelLayout layout;
  layout.lane.resize(spans.size(), 0);
  std::vector<double> lane_end;  // px where each row's last label ends
  for (std::size_t i = 0; i < spans.size(); ++i) {
    const double start = x.Map(std::max(spans[i].from_s, x.data_lo));
    // About 7 px per character at the label's 11 px font size.
    const double end =
        std::max(x.Map(std::min(spans[i].to_s, x.data_hi)),
                 start + 7.0 * static_cast<double>(Shorten(spans[i].label, 24).size()) + 8.0);
    std::size_t lane = 0;
    while (lane < lane_end.size() && lane_end[lane] > start) ++lane;
    lane = std::min(lane, max_lanes - 1);
    if (lane >= lane_end.size()) lane_end.resize(lane + 1, 0.0);
    lane_end[lane] = std::max(lane_end[lane], end);
    layout.lane[i] = lane;
  }
  layout.lanes = lane_end.size();
  return layout;
}

// Position error of every estimator's primary seed over time, with the
// timeline spans shaded and labelled.
// The degradation events and zone visits of a plot over time: shaded bands
// over the plot, their labels in lanes above it, and their legend entries.
class TimelineBands {
 public:
  static constexpr double kLaneHeight = 16;

  TimelineBands(const RunReport& report, double t_min, double t_max, const Scale& x) : x_(x) {
    for (const TimelineSpan& span : report.timeline) {
      if (!(span.to_s >= t_min) || !(span.from_s <= t_max)) continue;
      spans_.push_back(span);
      if (span.kind != "zone" && std::find(kinds_.begin(), kinds_.end(), span.kind) == kinds_.end()) {
        kinds_.push_back(span.kind);
      }
    }
    std::stable_sort(spans_.begin(), spans_.end(), [](const TimelineSpan& a, const TimelineSpan& b) {
      return a.from_s < b.from_s;
    });
    t_min_ = t_min;
    t_max_ = t_max;
    labels_ = LayoutLabels(spans_, x_, kMaxLanes);
  }

  // The plot's top edge, below the label lanes.
  double top() const { return 10 + kLaneHeight * static_cast<double>(labels_.lanes); }

  // The bands over a plot of this height, with their labels.
  std::string Svg(double height) const {
    std::string svg;
    for (std::size_t i = 0; i < spans_.size(); ++i) {
      const TimelineSpan& span = spans_[i];
      const double from = x_.Map(std::max(span.from_s, t_min_));
      const double to = x_.Map(std::min(span.to_s, t_max_));
      const std::string tip = span.label + " (" + span.kind + "), " + FormatDouble("%.2f", span.from_s) +
                              "–" + FormatDouble("%.2f", span.to_s) + " s";
      svg += "<g><title>" + EscapeXml(tip) + "</title><rect x=\"" + Px(from) + "\" y=\"" + Px(top()) +
             "\" width=\"" + Px(std::max(to - from, 1.0)) + "\" height=\"" + Px(height) + "\" fill=\"" +
             Colour(span.kind) + "\" fill-opacity=\"0.16\"/>";
      const double label_y = 10 + kLaneHeight * static_cast<double>(labels_.lane[i] + 1) - 4;
      svg += "<line x1=\"" + Px(from) + "\" y1=\"" + Px(label_y - 10) + "\" x2=\"" + Px(from) + "\" y2=\"" +
             Px(top() + height) + "\" stroke=\"" + Colour(span.kind) +
             "\" stroke-width=\"1\"/><text class=\"span\" x=\"" + Px(from + 3) + "\" y=\"" + Px(label_y) +
             "\" fill=\"" + Colour(span.kind) + "\">" + EscapeXml(Shorten(span.label, 24)) + "</text></g>\n";
    }
    return svg;
  }

  // Legend entries: one per degradation kind, then zones.
  void AddLegend(std::vector<LegendEntry>& legend) const {
    for (const std::string& kind : kinds_) legend.push_back({kind, Colour(kind), "", true});
    if (std::any_of(spans_.begin(), spans_.end(), [](const TimelineSpan& s) { return s.kind == "zone"; })) {
      legend.push_back({"zone", kZoneColour, "", true});
    }
  }

 private:
  static constexpr std::size_t kMaxLanes = 6;

  // Span kinds in order of first appearance get colours; zones are fixed.
  const char* Colour(const std::string& kind) const {
    if (kind == "zone") return kZoneColour;
    const auto k = static_cast<std::size_t>(std::find(kinds_.begin(), kinds_.end(), kind) - kinds_.begin());
    return kSpanPalette[k % kSpanPalette.size()];
  }

  Scale x_;
  double t_min_ = 0.0, t_max_ = 0.0;
  std::vector<std::string> kinds_;
  std::vector<TimelineSpan> spans_;
  LabelLayout labels_;
};

std::string ErrorPlot(const RunReport& report) {
  const GroundTruthTrajectory* truth = PrimaryTruth(report);
  if (truth == nullptr) return "<p class=\"note\">No ground truth was recorded.</p>\n";
  std::vector<Line> lines;
  std::vector<LegendEntry> legend;
  double t_min = ToSeconds(truth->front().t);
  double t_max = ToSeconds(truth->back().t);
  double e_max = 0.0;
  for (std::size_t i = 0; i < report.estimators.size(); ++i) {
    const EstimatorResult& estimator = report.estimators[i];
    const Trajectory* estimate = PrimaryEstimate(estimator);
    LegendEntry entry{estimator.name, EstimatorColour(i), EstimatorDash(i), false};
    if (estimate == nullptr) entry.label += " (no estimate)";
    legend.push_back(entry);
    if (estimate == nullptr) continue;
    Line line{estimator.name, entry.colour, entry.dash, 1.5,
              ThinKeepingExtremes(PositionError(*estimate, *truth), kMaxPlotPoints)};
    for (const Point2& p : line.points) {
      if (!IsFinite(p)) continue;
      t_min = std::min(t_min, p.x);
      t_max = std::max(t_max, p.x);
      e_max = std::max(e_max, p.y);
    }
    lines.push_back(std::move(line));
  }
  if (!(t_max > t_min)) t_max = t_min + 1.0;
  if (!(e_max > 0.0)) e_max = 1.0;
  // An estimate that is lost must not flatten the others: errors beyond twice
  // the route's extent (at least 1 m) are cut off at the top.
  Eigen::Vector3d lo = truth->front().X_WB.translation();
  Eigen::Vector3d hi = lo;
  for (const GroundTruthState& g : *truth) {
    lo = lo.cwiseMin(g.X_WB.translation());
    hi = hi.cwiseMax(g.X_WB.translation());
  }
  const double e_cap = 2.0 * std::max((hi - lo).maxCoeff(), 1.0);
  const bool clipped = e_max > e_cap;
  if (clipped) e_max = e_cap;

  constexpr double kLeft = 64, kWidth = 640, kHeight = 300, kLegendWidth = 230;
  Scale x{t_min, t_max, kLeft, kLeft + kWidth};
  const TimelineBands bands(report, t_min, t_max, x);
  const double top = bands.top();
  const double y_step = NiceStep(e_max * 1.05 / 6);
  const Scale y{0.0, y_step * std::ceil(e_max * 1.05 / y_step), top + kHeight, top};
  const double x_step = NiceStep((t_max - t_min) / 10);

  std::string svg = "<svg class=\"plot\" viewBox=\"0 0 " + Px(kLeft + kWidth + kLegendWidth) + " " +
                    Px(top + kHeight + 44) + "\" width=\"" + Px(kLeft + kWidth + kLegendWidth) +
                    "\" height=\"" + Px(top + kHeight + 44) + "\" role=\"img\">\n";
  svg += "<title>Position error over time, seed " +
         (report.seeds.empty() ? std::string("?") : std::to_string(report.seeds.front())) +
         "</title>\n";
  svg += ClipPath("clip-err", x, y);
  svg += bands.Svg(kHeight);
  svg += Axes(x, y, x_step, y_step, "time [s]", "position error [m]");
  for (const Line& line : lines) svg += PathElement(line, x, y, "clip-err");
  bands.AddLegend(legend);
  svg += Legend(legend, kLeft + kWidth + 16, top + 12);
  svg += "</svg>\n";
  if (clipped) {
    svg += "<p class=\"note\">Errors above " + FormatDouble("%.3g", e_cap) +
           " m (twice the route's extent) are cut off at the top.</p>\n";
  }
  return svg;
}

// Six per-axis series of one estimator's per-update diagnostics (primary
// seed), the columns <prefix>x … <prefix>yaw, over [0, 1], with the
// degradations and zone visits shaded. Empty when it reports none.
std::string AxisSeriesPlot(const RunReport& report, const EstimatorResult& estimator, const std::string& prefix,
                           const std::string& title, const std::string& y_title, const std::string& symbol,
                           const std::string& clip) {
  if (estimator.seeds.empty()) return "";
  const DiagnosticsTable& d = estimator.seeds.front().diagnostics;
  const int first = d.Column(prefix + "x");
  if (first < 0 || d.rows.empty()) return "";
  const GroundTruthTrajectory* truth = PrimaryTruth(report);
  double t_min = ToSeconds(d.t.front()), t_max = ToSeconds(d.t.back());
  if (truth != nullptr) {
    t_min = std::min(t_min, ToSeconds(truth->front().t));
    t_max = std::max(t_max, ToSeconds(truth->back().t));
  }
  if (!(t_max > t_min)) t_max = t_min + 1.0;
  static constexpr std::array<const char*, 6> kAxisColours = {"#4c78a8", "#f58518", "#54a24b",
                                                              "#e45756", "#b279a2", "#9d755d"};
  static constexpr std::array<const char*, 6> kAxisLabels = {"x", "y", "z", "roll", "pitch", "yaw"};
  std::vector<Line> lines;
  std::vector<LegendEntry> legend;
  for (int a = 0; a < 6; ++a) {
    Line line{kAxisLabels[static_cast<std::size_t>(a)], kAxisColours[static_cast<std::size_t>(a)],
              a < 3 ? "" : "5,3", 1.5, {}};
    for (std::size_t r = 0; r < d.rows.size(); ++r) {
      line.points.push_back({ToSeconds(d.t[r]), d.rows[r][static_cast<std::size_t>(first + a)]});
    }
    line.points = Thin(line.points, kMaxPlotPoints);
    legend.push_back({symbol + " " + kAxisLabels[static_cast<std::size_t>(a)], line.colour, line.dash, false});
    lines.push_back(std::move(line));
  }
  constexpr double kLeft = 64, kWidth = 640, kHeight = 200, kLegendWidth = 230;
  const Scale x{t_min, t_max, kLeft, kLeft + kWidth};
  const TimelineBands bands(report, t_min, t_max, x);
  const double top = bands.top();
  const Scale y{0.0, 1.05, top + kHeight, top};
  std::string svg = "<svg class=\"plot\" viewBox=\"0 0 " + Px(kLeft + kWidth + kLegendWidth) + " " +
                    Px(top + kHeight + 44) + "\" width=\"" + Px(kLeft + kWidth + kLegendWidth) +
                    "\" height=\"" + Px(top + kHeight + 44) + "\" role=\"img\">\n";
  svg += "<title>" + EscapeXml(title) + "</title>\n";
  svg += ClipPath(clip, x, y);
  svg += bands.Svg(kHeight);
  svg += Axes(x, y, NiceStep((t_max - t_min) / 10), 0.2, "time [s]", y_title);
  for (const Line& line : lines) svg += PathElement(line, x, y, clip);
  bands.AddLegend(legend);
  svg += Legend(legend, kLeft + kWidth + 16, top + 12);
  svg += "</svg>\n";
  return svg;
}

std::string AssertionTable(const RunReport& report) {
  if (report.assertions.empty())
    return "<p class=\"note\">The scenario states no assertions.</p>\n";
  std::string html =
      "<table>\n<tr><th>assertion</th><th>estimator</th><th>metric</th><th>value</th>"
      "<th></th><th>bound</th><th>result</th><th>message</th></tr>\n";
  for (const AssertionResult& a : report.assertions) {
    const std::string op =
        a.comparison == "max" ? "≤" : (a.comparison == "min" ? "≥" : a.comparison);
    const std::string definition =
        report.metric_definitions.count(a.metric) ? report.metric_definitions.at(a.metric) : "";
    html += std::string("<tr class=\"") + (a.passed ? "pass" : "fail") + "\"><td><code>" +
            EscapeXml(a.expression) + "</code></td><td>" + EscapeXml(a.estimator) +
            "</td><td title=\"" + EscapeXmlAttribute(definition) + "\">" + EscapeXml(a.metric) +
            "</td><td class=\"num\">" + Value(a.value) + "</td><td>" + EscapeXml(op) +
            "</td><td class=\"num\">" + Value(a.bound) + "</td><td>" +
            (a.passed ? "pass" : "FAIL") + "</td><td>" + EscapeXml(a.message) + "</td></tr>\n";
  }
  html += "</table>\n";
  return html;
}

std::string MetricTables(const RunReport& report) {
  if (report.estimators.empty()) return "<p class=\"note\">No estimator was run.</p>\n";
  std::string html;
  for (std::size_t i = 0; i < report.estimators.size(); ++i) {
    const EstimatorResult& estimator = report.estimators[i];
    html += "<h3><span class=\"dot\" style=\"background:" + std::string(EstimatorColour(i)) +
            "\"></span>" + EscapeXml(estimator.name) + " <small>" + EscapeXml(estimator.type) +
            "</small></h3>\n";
    const auto stats = MetricStatsOverSeeds(estimator);
    if (stats.empty()) {
      html += "<p class=\"note\">No metrics were computed.</p>\n";
      continue;
    }
    const bool per_seed = estimator.seeds.size() > 1 && estimator.seeds.size() <= kMaxSeedColumns;
    html += "<table>\n<tr><th>metric</th><th>median</th><th>p90</th><th>max</th><th>seeds</th>";
    if (per_seed) {
      for (const EstimatorSeedResult& seed : estimator.seeds) {
        html += "<th>seed " + std::to_string(seed.seed) + "</th>";
      }
    }
    html += "</tr>\n";
    for (const auto& [name, s] : stats) {
      const auto definition = report.metric_definitions.find(name);
      html += "<tr><td title=\"" +
              EscapeXmlAttribute(
                  definition == report.metric_definitions.end() ? "" : definition->second) +
              "\">" + EscapeXml(name) + "</td><td class=\"num\">" + Value(s.summary.median) +
              "</td><td class=\"num\">" + Value(s.summary.p90) + "</td><td class=\"num\">" +
              Value(s.summary.max) + "</td><td class=\"num\">" + std::to_string(s.count) + "/" +
              std::to_string(estimator.seeds.size()) + "</td>";
      if (per_seed) {
        for (const EstimatorSeedResult& seed : estimator.seeds) {
          const auto it = seed.metrics.find(name);
          html +=
              "<td class=\"num\">" + Value(it == seed.metrics.end() ? kNaN : it->second) + "</td>";
        }
      }
      html += "</tr>\n";
    }
    html += "</table>\n";
  }
  return html;
}

std::string TimelineTable(const RunReport& report) {
  if (report.timeline.empty()) return "<p class=\"note\">No degradations or zone visits.</p>\n";
  std::string html =
      "<table>\n<tr><th>span</th><th>kind</th><th>from [s]</th><th>to [s]</th></tr>\n";
  for (const TimelineSpan& span : report.timeline) {
    html += "<tr><td>" + EscapeXml(span.label) + "</td><td>" + EscapeXml(span.kind) +
            "</td><td class=\"num\">" + FormatDouble("%.3f", span.from_s) +
            "</td><td class=\"num\">" + FormatDouble("%.3f", span.to_s) + "</td></tr>\n";
  }
  html += "</table>\n";
  return html;
}

// Every engine switch of the first seed (adaptive engine selection).
std::string EngineEventTable(const RunReport& report) {
  std::string rows;
  for (const EstimatorResult& e : report.estimators) {
    if (e.seeds.empty()) continue;
    for (const EngineEvent& event : e.seeds.front().engine_events) {
      rows += "<tr><td>" + EscapeXml(e.name) + "</td><td class=\"num\">" + FormatDouble("%.2f", ToSeconds(event.t)) +
              "</td><td>" + EscapeXml(event.engine) + "</td><td>" + (event.on ? "on" : "off") + "</td><td>" +
              EscapeXml(event.reason) + "</td></tr>\n";
    }
  }
  if (rows.empty()) return "";
  return "<h3>Engine switches</h3>\n<table>\n<tr><th>estimator</th><th>t [s]</th><th>engine</th><th>switch</th>"
         "<th>reason</th></tr>\n" +
         rows + "</table>\n";
}

// RFC 4648 base64, for images inlined as data URIs.
std::string Base64(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t a = bytes[i];
    const std::uint32_t b = i + 1 < bytes.size() ? bytes[i + 1] : 0u;
    const std::uint32_t c = i + 2 < bytes.size() ? bytes[i + 2] : 0u;
    const std::uint32_t triple = (a << 16) | (b << 8) | c;
    out += kDigits[(triple >> 18) & 63];
    out += kDigits[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[triple & 63] : '=';
  }
  return out;
}

// The camera frames at the moments each degradation starts and ends.
std::string FrameStrip(const RunReport& report) {
  std::string html = "<div class=\"strip\">\n";
  for (const FrameThumbnail& f : report.frames) {
    html += "<figure><img alt=\"" + EscapeXmlAttribute(f.camera + " at " + FormatDouble("%.2f", f.t_s) + " s") +
            "\" src=\"data:image/png;base64," + Base64(f.png) + "\"><figcaption>" + EscapeXml(f.label) + "<br>" +
            EscapeXml(f.camera) + ", t = " + FormatDouble("%.2f", f.t_s) + " s</figcaption></figure>\n";
  }
  html += "</div>\n";
  return html;
}

std::string DefinitionTable(const RunReport& report) {
  if (report.metric_definitions.empty()) return "<p class=\"note\">None given.</p>\n";
  std::string html = "<table>\n<tr><th>metric</th><th>definition</th></tr>\n";
  for (const auto& [name, text] : report.metric_definitions) {
    html +=
        "<tr><td><code>" + EscapeXml(name) + "</code></td><td>" + EscapeXml(text) + "</td></tr>\n";
  }
  html += "</table>\n";
  return html;
}

std::string SeedList(const std::vector<std::uint64_t>& seeds) {
  std::string out;
  for (std::size_t i = 0; i < seeds.size(); ++i) out += (i ? ", " : "") + std::to_string(seeds[i]);
  return out.empty() ? "none" : out;
}

constexpr std::string_view kStyle = R"(
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:24px auto;max-width:1000px;color:#222;padding:0 16px}
h1{margin-bottom:4px}h2{margin-top:32px;border-bottom:1px solid #ddd;padding-bottom:4px}
h3 small{color:#666;font-weight:normal}
.badge{display:inline-block;padding:2px 10px;border-radius:4px;color:#fff;font-weight:bold;vertical-align:middle}
.badge.pass{background:#2e7d32}.badge.fail{background:#c62828}
table{border-collapse:collapse;margin:8px 0;font-size:14px}
th,td{border:1px solid #ddd;padding:3px 8px;text-align:left;vertical-align:top}
th{background:#f4f4f4}td.num{text-align:right;font-variant-numeric:tabular-nums}
tr.pass td:nth-child(7){color:#2e7d32;font-weight:bold}tr.fail td:nth-child(7){color:#c62828;font-weight:bold}
tr.fail{background:#fdecea}td[title]:not([title=""]){text-decoration:underline dotted;cursor:help}
.dot{display:inline-block;width:12px;height:12px;border-radius:6px;margin-right:6px}
.note{color:#666;font-style:italic}
svg.plot{max-width:100%;height:auto;font-size:12px;font-family:inherit}
svg .grid{stroke:#e6e6e6;stroke-width:1}svg .frame{fill:none;stroke:#999}
svg text.span{font-size:11px}
pre{background:#f7f7f7;padding:12px;overflow:auto;font-size:13px}
.strip{display:flex;flex-wrap:wrap;gap:8px}.strip figure{margin:0;font-size:12px;color:#444}
.strip img{display:block;width:200px;image-rendering:pixelated;border:1px solid #ccc}
)";

}  // namespace

std::string HtmlReportText(const RunReport& report) {
  const bool passed = report.passed();
  const std::string verdict = passed ? "PASS" : "FAIL";
  const std::string primary_seed =
      report.seeds.empty() ? std::string("?") : std::to_string(report.seeds.front());
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + EscapeXml(report.scenario_name) + " — " + verdict + " — Gauntlet</title>\n";
  html += "<style>" + std::string(kStyle) + "</style>\n</head>\n<body>\n";
  html += "<h1>" + EscapeXml(report.scenario_name) + " <span class=\"badge " +
          (passed ? "pass" : "fail") + "\">" + verdict + "</span></h1>\n";
  if (!report.description.empty()) html += "<p>" + EscapeXml(report.description) + "</p>\n";
  html += "<table>\n<tr><th>scenario file</th><td><code>" + EscapeXml(report.scenario_file) +
          "</code></td></tr>\n<tr><th>seeds</th><td>" + SeedList(report.seeds) +
          "</td></tr>\n<tr><th>assertions passed</th><td>" +
          std::to_string(std::count_if(report.assertions.begin(), report.assertions.end(),
                                       [](const AssertionResult& a) { return a.passed; })) +
          " / " + std::to_string(report.assertions.size()) +
          "</td></tr>\n<tr><th>simulated time</th><td>" +
          FormatDouble("%.2f", report.timing.sim_s) +
          " s (wall-clock time is in report.json)</td></tr>\n</table>\n";
  html += "<h2>Assertions</h2>\n" + AssertionTable(report);
  html += "<h2>Metrics over seeds</h2>\n" + MetricTables(report);
  html += "<h2>Trajectories, top-down (seed " + primary_seed + ")</h2>\n" + TrajectoryPlot(report);
  html += "<h2>Position error over time (seed " + primary_seed + ")</h2>\n";
  html +=
      "<p class=\"note\">Distance between estimated and true position at the true pose "
      "nearest in time, without alignment; shaded: degradations and zone visits.</p>\n";
  html += ErrorPlot(report);
  for (std::size_t i = 0; i < report.estimators.size(); ++i) {
    const EstimatorResult& e = report.estimators[i];
    const std::string name = EscapeXml(e.name);
    const std::string n = std::to_string(i);
    const std::string plot = AxisSeriesPlot(report, e, "gamma_", "Direction confidence of " + e.name + " over time",
                                            "confidence γ", "γ", "clip-gamma-" + n);
    if (!plot.empty()) {
      html += "<h2>Direction confidence of " + name + " (seed " + primary_seed + ")</h2>\n";
      html +=
          "<p class=\"note\">The six confidences γ of the adaptive state direction per LiDAR scan "
          "(translations solid, rotations dashed); an axis below the estimator's threshold is flagged "
          "weak. Shaded: degradations and zone visits.</p>\n";
      html += plot;
    }
    const std::string carriers = CarrierTrajectoryPlot(report, e, i);
    if (carriers.empty()) continue;
    html += "<h2>Engines carrying " + name + " (seed " + primary_seed + ")</h2>\n";
    html +=
        "<p class=\"note\">The estimate top down, each stretch between two LiDAR scans coloured by the "
        "engines that carry it: an axis is carried by the switched-on engine with the larger share of its "
        "information, by the inertial engine when no switched-on engine measures it. LiDAR + vision: the "
        "axes are split between the two; partly inertial: some axes are carried by the inertial engine "
        "alone.</p>\n";
    html += carriers;
    for (const auto& [engine, label] : {std::pair<std::string, std::string>{"lidar", "LiDAR"},
                                        std::pair<std::string, std::string>{"vision", "vision"}}) {
      const std::string weights =
          AxisSeriesPlot(report, e, engine + "_weight_", label + "'s weight in " + e.name + " over time",
                         label + "'s share", "w", "clip-" + engine + "-" + n);
      if (weights.empty()) continue;
      html += "<h3>" + label + "'s weight per axis</h3>\n";
      html +=
          "<p class=\"note\">Per LiDAR scan, the share of each axis's exteroceptive information that " +
          label +
          " brings over the scan period (the engine selection's contribution, measured whether the engine "
          "is switched on or not).</p>\n";
      html += weights;
    }
  }
  if (!report.frames.empty()) {
    html += "<h2>Camera frames (seed " + primary_seed + ")</h2>\n";
    html += "<p class=\"note\">The first frame at or after the start and the end of each degradation.</p>\n";
    html += FrameStrip(report);
  }
  html += "<h2>Timeline</h2>\n" + TimelineTable(report) + EngineEventTable(report);
  html += "<h2>Metric definitions</h2>\n" + DefinitionTable(report);
  html += "<details>\n<summary>Scenario configuration (resolved)</summary>\n<pre>" +
          EscapeXml(report.config.dump(2, ' ', false, nlohmann::json::error_handler_t::replace)) +
          "</pre>\n</details>\n";
  html += "</body>\n</html>\n";
  return html;
}

void WriteHtmlReport(const std::filesystem::path& path, const RunReport& report) {
  internal::WriteFileAtomically(path, HtmlReportText(report));
}

}  // namespace gauntlet::reports
