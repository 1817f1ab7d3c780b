// Scenario loading: YAML text -> a document tree that keeps every node's
// location (duplicate keys detected) -> `--set` overrides -> strict validation
// against the schema (docs/scenario-format.md) and the Catalog -> Scenario.
// And the way back: Scenario -> JSON that loads to the same Scenario.
#include "gauntlet/harness/scenario_loader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>
#include <variant>

#include <yaml-cpp/yaml.h>

#include "gauntlet/core/error.h"
#include "gauntlet/core/time.h"
#include "gauntlet/eval/engine_metrics.h"

namespace gauntlet::harness {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kSchemaVersion = 1;
constexpr double kMaxDurationS = 86400.0;     // one day of simulated time
constexpr double kMaxSpeedMps = 50.0;         // faster than any platform we model
constexpr int kMaxDepth = 64;                 // nesting of the document tree
constexpr std::size_t kMaxNodes = 1'000'000;  // nodes after expanding aliases
constexpr std::size_t kShownChars = 60;       // a value is cut to this in messages
// A listed route point may differ this much from the one the route gives (m,
// m/s, s): far below any physical effect, far above JSON round-off.
constexpr double kWaypointTolerance = 1e-6;
constexpr const char* kDefaultEstimatorType = "imu_dead_reckoning";
constexpr const char* kDefaultEstimatorName = "dr";

// ---------------------------------------------------------------------------
// The document tree.

struct Member;

// A YAML node and where it was written. Scalars keep their text: whether one
// is a number, a boolean or a string is decided by the field that reads it.
struct Value {
  enum class Type { kNull, kScalar, kList, kMap };
  Type type = Type::kNull;
  std::string text;             // kScalar
  bool quoted = false;          // kScalar written quoted (or !!str): never a number
  std::vector<Value> items;     // kList
  std::vector<Member> members;  // kMap, in file order
  SourceLocation where;
};

struct Member {
  std::string key;
  SourceLocation key_where;
  Value value;
};

std::string Child(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}

std::string Index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string PathOrRoot(const std::string& path) { return path.empty() ? "scenario" : path; }

// Shortest text that reads back as the same double ("86400", "0.17", "1e-09").
std::string FormatNumber(double x) {
  char buffer[32];
  if (x == std::trunc(x) && std::abs(x) < 1e15) {  // whole numbers without an exponent
    std::snprintf(buffer, sizeof buffer, "%.0f", x);
    return buffer;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, x);
    if (std::strtod(buffer, nullptr) == x) break;
  }
  return buffer;
}

// "line:col" of a location in the file, or the override that wrote it.
std::string Describe(const SourceLocation& where) {
  if (where.line <= 0) return where.file;
  return std::to_string(where.line) + ":" + std::to_string(where.column);
}

void AppendShown(const Value& v, std::string& out) {
  if (out.size() > kShownChars) return;
  switch (v.type) {
    case Value::Type::kNull:
      out += "null";
      break;
    case Value::Type::kScalar:
      if (v.text.empty()) {
        out += "\"\"";
      } else {
        for (char c : v.text) out += (c == '\n') ? std::string("\\n") : std::string(1, c);
      }
      break;
    case Value::Type::kList:
      out += "[";
      for (std::size_t i = 0; i < v.items.size() && out.size() <= kShownChars; ++i) {
        if (i > 0) out += ", ";
        AppendShown(v.items[i], out);
      }
      out += "]";
      break;
    case Value::Type::kMap:
      out += "{";
      for (std::size_t i = 0; i < v.members.size() && out.size() <= kShownChars; ++i) {
        if (i > 0) out += ", ";
        out += v.members[i].key + ": ";
        AppendShown(v.members[i].value, out);
      }
      out += "}";
      break;
  }
}

// The value as the user wrote it, compact and cut to about kShownChars.
std::string Show(const Value& v) {
  std::string out;
  AppendShown(v, out);
  if (out.size() > kShownChars) out = out.substr(0, kShownChars - 3) + "...";
  return out;
}

std::string Join(std::vector<std::string> names, bool sorted = true) {
  if (names.empty()) return "(none)";
  if (sorted) std::sort(names.begin(), names.end());
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) out += (i > 0 ? ", " : "") + names[i];
  return out;
}

bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

// Throws "where: path = value: rule" for a value that breaks a rule.
[[noreturn]] void Fail(const Value& v, const std::string& path, const std::string& rule) {
  throw InputError(v.where, PathOrRoot(path), Show(v), rule);
}

// Builds the tree from yaml-cpp nodes. Locations come from the nodes' marks
// (0-based, reported 1-based), or are all `fixed` for a `--set` value.
class TreeBuilder {
 public:
  TreeBuilder(std::string file, std::optional<SourceLocation> fixed)
      : file_(std::move(file)), fixed_(std::move(fixed)) {}

  Value Build(const YAML::Node& node, const std::string& path, int depth) {
    Value v;
    v.where = Where(node.Mark());
    if (++nodes_ > kMaxNodes) {
      throw InputError(v.where, PathOrRoot(path), "",
                       "the document expands to more than " + std::to_string(kMaxNodes) + " nodes");
    }
    if (depth > kMaxDepth) {
      throw InputError(v.where, PathOrRoot(path), "",
                       "nested deeper than " + std::to_string(kMaxDepth) + " levels");
    }
    switch (node.Type()) {
      case YAML::NodeType::Scalar:
        v.type = Value::Type::kScalar;
        v.text = node.Scalar();
        v.quoted = node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str";
        break;
      case YAML::NodeType::Sequence:
        v.type = Value::Type::kList;
        for (std::size_t i = 0; i < node.size(); ++i) {
          v.items.push_back(Build(node[i], Index(path, i), depth + 1));
        }
        break;
      case YAML::NodeType::Map:
        v.type = Value::Type::kMap;
        BuildMembers(node, path, depth, v);
        break;
      case YAML::NodeType::Null:
      case YAML::NodeType::Undefined:
        v.type = Value::Type::kNull;
        break;
    }
    return v;
  }

 private:
  SourceLocation Where(const YAML::Mark& mark) const {
    if (fixed_) return *fixed_;
    if (mark.is_null()) return {file_, 0, 0};
    return {file_, mark.line + 1, mark.column + 1};
  }

  // yaml-cpp keeps every pair of a map, in order, but looks keys up by the
  // first one: a repeated key would be ignored silently, so it is an error.
  void BuildMembers(const YAML::Node& node, const std::string& path, int depth, Value& map) {
    std::map<std::string, SourceLocation> seen;
    for (const auto& pair : node) {
      const SourceLocation key_where = Where(pair.first.Mark());
      if (!pair.first.IsScalar()) {
        throw InputError(key_where, PathOrRoot(path), "", "map keys must be plain names");
      }
      const std::string key = pair.first.Scalar();
      Member member{key, key_where, Build(pair.second, Child(path, key), depth + 1)};
      // An empty value's mark points past it (often at the next line): report
      // it at its key instead.
      if (!fixed_ && member.value.type == Value::Type::kNull &&
          member.value.where.line != key_where.line) {
        member.value.where = key_where;
      }
      const auto [first, inserted] = seen.emplace(key, key_where);
      if (!inserted) {
        throw InputError(key_where, Child(path, key), Show(member.value),
                         "duplicate key; first given at " + Describe(first->second));
      }
      map.members.push_back(std::move(member));
    }
  }

  std::string file_;
  std::optional<SourceLocation> fixed_;
  std::size_t nodes_ = 0;
};

// Parses scenario text into the tree; syntax errors name file, line, column.
Value ParseDocument(const std::string& text, const std::string& file) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    const SourceLocation where = e.mark.is_null()
                                     ? SourceLocation{file, 0, 0}
                                     : SourceLocation{file, e.mark.line + 1, e.mark.column + 1};
    throw InputError(FormatLocation(where) + "invalid YAML: " + e.msg);
  }
  if (documents.empty() || documents[0].IsNull()) {
    throw InputError(SourceLocation{file, 1, 1}, "scenario", "",
                     "is empty; expected a map of scenario fields");
  }
  if (documents.size() > 1) {
    const YAML::Mark mark = documents[1].Mark();
    throw InputError(SourceLocation{file, mark.line + 1, mark.column + 1}, "scenario", "",
                     "holds " + std::to_string(documents.size()) + " YAML documents; expected one");
  }
  Value root = TreeBuilder(file, std::nullopt).Build(documents[0], "", 0);
  if (root.type != Value::Type::kMap) Fail(root, "", "must be a map of scenario fields");
  return root;
}

// ---------------------------------------------------------------------------
// `--set path=value` overrides.

// One step of an override path: a map key or a list index.
using PathStep = std::variant<std::string, std::size_t>;

bool IsKeyChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

// Parses `a.b[2].c`; nullopt when malformed.
std::optional<std::vector<PathStep>> ParsePath(std::string_view path) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (true) {
    const std::size_t key_start = i;
    while (i < path.size() && IsKeyChar(path[i])) ++i;
    if (i == key_start) return std::nullopt;
    steps.emplace_back(std::string(path.substr(key_start, i - key_start)));
    while (i < path.size() && path[i] == '[') {
      const std::size_t digits_start = ++i;
      while (i < path.size() && path[i] >= '0' && path[i] <= '9') ++i;
      if (i == digits_start || i >= path.size() || path[i] != ']') return std::nullopt;
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(path.data() + digits_start, path.data() + i, index);
      if (ec != std::errc() || end != path.data() + i) return std::nullopt;
      steps.emplace_back(index);
      ++i;  // ']'
    }
    if (i == path.size()) return steps;
    if (path[i] != '.') return std::nullopt;
    ++i;
  }
}

// Applies one "path=value" to the tree. Every node it writes is located at
// the override itself, so errors about them name `--set`.
void ApplyOverride(Value& root, const std::string& assignment) {
  const SourceLocation where{"--set " + assignment, 0, 0};
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError(FormatLocation(where) + "must be PATH=VALUE, e.g. sensors.imu.rate_hz=400");
  }
  const std::string path = assignment.substr(0, equals);
  const std::string text = assignment.substr(equals + 1);
  const std::optional<std::vector<PathStep>> steps = ParsePath(path);
  if (!steps) {
    throw InputError(where, path, "", "malformed path; expected keys and indices like a.b[2].c");
  }
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(where, path, text, "invalid YAML: " + e.msg);
  }
  Value replacement = TreeBuilder(where.file, where).Build(node, path, 0);

  Value* current = &root;
  std::string current_path;
  bool created = false;  // `current` was added by this override
  for (const PathStep& step : *steps) {
    if (const auto* key = std::get_if<std::string>(&step)) {
      if (current->type == Value::Type::kNull) {
        current->type = Value::Type::kMap;  // created on the way
        current->where = where;
      }
      if (current->type != Value::Type::kMap) {
        throw InputError(where, PathOrRoot(current_path), Show(*current),
                         "is not a map; cannot set " + Child(current_path, *key));
      }
      auto member = std::find_if(current->members.begin(), current->members.end(),
                                 [&](const Member& m) { return m.key == *key; });
      if (member == current->members.end()) {
        current->members.push_back(Member{*key, where, Value{}});
        member = current->members.end() - 1;
        member->value.where = where;
        created = true;
      }
      current = &member->value;
      current_path = Child(current_path, *key);
    } else {
      const std::size_t index = std::get<std::size_t>(step);
      if (created) {
        throw InputError(where, current_path, "", "does not exist; only map keys can be created");
      }
      if (current->type != Value::Type::kList) {
        throw InputError(where, PathOrRoot(current_path), Show(*current),
                         "is not a list; cannot set " + Index(current_path, index));
      }
      if (index >= current->items.size()) {
        throw InputError(
            where, Index(current_path, index), "",
            "index out of range; the list has " + std::to_string(current->items.size()) + " items");
      }
      current = &current->items[index];
      current_path = Index(current_path, index);
    }
  }
  *current = std::move(replacement);
}

// ---------------------------------------------------------------------------
// Typed reads of tree values.

// Allowed values of a number; open ends exclusive, infinite ends absent.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  bool Contains(double x) const {
    return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string Rule() const {
    if (hi == kInf) return std::string(lo_open ? "must be > " : "must be >= ") + FormatNumber(lo);
    if (lo == -kInf) return std::string(hi_open ? "must be < " : "must be <= ") + FormatNumber(hi);
    return std::string("must be in ") + (lo_open ? "(" : "[") + FormatNumber(lo) + ", " +
           FormatNumber(hi) + (hi_open ? ")" : "]");
  }
};

Range AtLeast(double lo) { return {lo, kInf, false, false}; }
Range Above(double lo) { return {lo, kInf, true, false}; }
Range Closed(double lo, double hi) { return {lo, hi, false, false}; }
Range AboveUpTo(double lo, double hi) { return {lo, hi, true, false}; }

std::optional<double> ParseDouble(std::string_view text) {
  // YAML allows a leading '+'; std::from_chars does not.
  if (!text.empty() && text[0] == '+') {
    text.remove_prefix(1);
    if (!text.empty() && (text[0] == '+' || text[0] == '-')) return std::nullopt;
  }
  if (text.empty()) return std::nullopt;
  double x = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(x)) {
    return std::nullopt;
  }
  return x;
}

std::optional<std::int64_t> ParseInteger(std::string_view text) {
  if (!text.empty() && text[0] == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text[0] == '-') return std::nullopt;
  }
  if (text.empty()) return std::nullopt;
  std::int64_t x = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return x;
}

bool IsPlainScalar(const Value& v) { return v.type == Value::Type::kScalar && !v.quoted; }

double ReadNumber(const Value& v, const std::string& path) {
  if (IsPlainScalar(v)) {
    if (const std::optional<double> x = ParseDouble(v.text)) return *x;
  }
  Fail(v, path, "must be a number");
}

double ReadNumber(const Value& v, const std::string& path, const Range& range) {
  const double x = ReadNumber(v, path);
  if (!range.Contains(x)) Fail(v, path, range.Rule());
  return x;
}

std::int64_t ReadInteger(const Value& v, const std::string& path) {
  if (IsPlainScalar(v)) {
    if (const std::optional<std::int64_t> x = ParseInteger(v.text)) return *x;
  }
  Fail(v, path, "must be an integer");
}

// Precondition: `range` lies within the range of int.
int ReadInt(const Value& v, const std::string& path, const Range& range) {
  const std::int64_t x = ReadInteger(v, path);
  if (!range.Contains(static_cast<double>(x))) Fail(v, path, range.Rule());
  return static_cast<int>(x);
}

std::uint64_t ReadUnsigned(const Value& v, const std::string& path) {
  const std::string_view text = v.text;
  std::uint64_t x = 0;
  if (IsPlainScalar(v) && !text.empty()) {
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (ec == std::errc() && end == text.data() + text.size()) return x;
    if (text[0] == '-' && ParseDouble(text)) Fail(v, path, "must be >= 0");
  }
  Fail(v, path, "must be an integer in [0, 18446744073709551615]");
}

bool ReadBool(const Value& v, const std::string& path) {
  if (IsPlainScalar(v)) {
    if (v.text == "true" || v.text == "True" || v.text == "TRUE") return true;
    if (v.text == "false" || v.text == "False" || v.text == "FALSE") return false;
  }
  Fail(v, path, "must be true or false");
}

std::string ReadString(const Value& v, const std::string& path) {
  if (v.type != Value::Type::kScalar) Fail(v, path, "must be a string");
  return v.text;
}

// Reads a name of [a-z0-9_]+ (or [a-z0-9_-]+ with `allow_dash`).
std::string ReadName(const Value& v, const std::string& path, bool allow_dash) {
  const std::string name = ReadString(v, path);
  const bool valid = !name.empty() && std::all_of(name.begin(), name.end(), [&](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || (allow_dash && c == '-');
  });
  if (!valid) Fail(v, path, allow_dash ? "must match [a-z0-9_-]+" : "must match [a-z0-9_]+");
  return name;
}

Eigen::Vector3d ReadVector3(const Value& v, const std::string& path) {
  if (v.type != Value::Type::kList || v.items.size() != 3) {
    Fail(v, path, "must be a list of 3 numbers [x, y, z]");
  }
  return {ReadNumber(v.items[0], Index(path, 0)), ReadNumber(v.items[1], Index(path, 1)),
          ReadNumber(v.items[2], Index(path, 2))};
}

// A scalar standing for a default that was not written, located at `at`.
Value DefaultValue(const std::string& text, const Value& at) {
  Value v;
  v.type = Value::Type::kScalar;
  v.text = text;
  v.where = at.where;
  return v;
}

// A map of the schema: checks its keys and reads its fields by name.
class MapView {
 public:
  MapView(const Value& v, std::string path, const std::string& rule = "must be a map")
      : v_(v), path_(std::move(path)) {
    if (v.type != Value::Type::kMap) Fail(v, path_, rule);
  }

  // Fails on the first key not in `keys` (listed in the message in this order).
  void AllowOnly(const std::vector<std::string>& keys) const {
    for (const Member& m : v_.members) {
      if (!Contains(keys, m.key)) {
        throw InputError(m.key_where, PathOf(m.key), Show(m.value),
                         "unknown key; valid: " + Join(keys, /*sorted=*/false));
      }
    }
  }

  const Value* Find(std::string_view key) const {
    for (const Member& m : v_.members) {
      if (m.key == key) return &m.value;
    }
    return nullptr;
  }

  const Value& Require(std::string_view key) const {
    if (const Value* v = Find(key)) return *v;
    throw InputError(v_.where, PathOf(key), "", "is required");
  }

  std::string PathOf(std::string_view key) const { return Child(path_, key); }
  const Value& value() const { return v_; }
  const std::string& path() const { return path_; }

  double Number(std::string_view key, const Range& range, double fallback) const {
    const Value* v = Find(key);
    return v ? ReadNumber(*v, PathOf(key), range) : fallback;
  }
  double RequiredNumber(std::string_view key, const Range& range) const {
    return ReadNumber(Require(key), PathOf(key), range);
  }
  int Int(std::string_view key, const Range& range, int fallback) const {
    const Value* v = Find(key);
    return v ? ReadInt(*v, PathOf(key), range) : fallback;
  }
  bool Bool(std::string_view key, bool fallback) const {
    const Value* v = Find(key);
    return v ? ReadBool(*v, PathOf(key)) : fallback;
  }
  std::string String(std::string_view key, const std::string& fallback) const {
    const Value* v = Find(key);
    return v ? ReadString(*v, PathOf(key)) : fallback;
  }
  Eigen::Vector3d Vector3(std::string_view key, const Eigen::Vector3d& fallback) const {
    const Value* v = Find(key);
    return v ? ReadVector3(*v, PathOf(key)) : fallback;
  }

 private:
  const Value& v_;
  std::string path_;
};

const Value& RequireList(const Value& v, const std::string& path, const std::string& rule) {
  if (v.type != Value::Type::kList) Fail(v, path, rule);
  return v;
}

// ---------------------------------------------------------------------------
// Tables shared by the reader and the writer.

struct NoiseField {
  const char* key;
  double sensors::ImuNoiseParams::*member;
};

// Every ImuNoiseParams field, by its scenario key (the field name).
constexpr NoiseField kNoiseFields[] = {
    {"gyro_noise_density", &sensors::ImuNoiseParams::gyro_noise_density},
    {"gyro_random_walk", &sensors::ImuNoiseParams::gyro_random_walk},
    {"accel_noise_density", &sensors::ImuNoiseParams::accel_noise_density},
    {"accel_random_walk", &sensors::ImuNoiseParams::accel_random_walk},
    {"gyro_bias_tau_s", &sensors::ImuNoiseParams::gyro_bias_tau_s},
    {"accel_bias_tau_s", &sensors::ImuNoiseParams::accel_bias_tau_s},
    {"gyro_turn_on_bias", &sensors::ImuNoiseParams::gyro_turn_on_bias},
    {"accel_turn_on_bias", &sensors::ImuNoiseParams::accel_turn_on_bias},
    {"gyro_scale_error", &sensors::ImuNoiseParams::gyro_scale_error},
    {"accel_scale_error", &sensors::ImuNoiseParams::accel_scale_error},
    {"misalignment", &sensors::ImuNoiseParams::misalignment},
    {"gyro_g_sensitivity", &sensors::ImuNoiseParams::gyro_g_sensitivity},
    {"gyro_saturation", &sensors::ImuNoiseParams::gyro_saturation},
    {"accel_saturation", &sensors::ImuNoiseParams::accel_saturation},
    {"gyro_quantization", &sensors::ImuNoiseParams::gyro_quantization},
    {"accel_quantization", &sensors::ImuNoiseParams::accel_quantization},
    {"bandwidth_hz", &sensors::ImuNoiseParams::bandwidth_hz},
    {"clock_jitter_s", &sensors::ImuNoiseParams::clock_jitter_s},
};

struct RouteKindInfo {
  RouteSpec::Kind kind;
  const char* type;
};

constexpr RouteKindInfo kRouteKinds[] = {
    {RouteSpec::Kind::kNamed, "named"},
    {RouteSpec::Kind::kWaypoints, "waypoints"},
    {RouteSpec::Kind::kLoop, "loop"},
    {RouteSpec::Kind::kFigure8, "figure8"},
    {RouteSpec::Kind::kLine, "line"},
    {RouteSpec::Kind::kStairs, "stairs"},
    {RouteSpec::Kind::kStopAndGo, "stop_and_go"},
};

struct StatInfo {
  eval::Stat stat;
  const char* name;
};

constexpr StatInfo kStats[] = {
    {eval::Stat::kMedian, "median"},
    {eval::Stat::kP90, "p90"},
    {eval::Stat::kMax, "max"},
    {eval::Stat::kPassRate, "pass_rate"},
};

const char* RouteTypeName(RouteSpec::Kind kind) {
  for (const RouteKindInfo& info : kRouteKinds) {
    if (info.kind == kind) return info.type;
  }
  return "named";
}

const char* StatName(eval::Stat stat) {
  for (const StatInfo& info : kStats) {
    if (info.stat == stat) return info.name;
  }
  return "median";
}

// ---------------------------------------------------------------------------
// Validation, one function per section of the schema.

WorldPlacement ReadWorld(const Value& v, const Catalog& catalog) {
  WorldPlacement world;
  const Value* name_value = &v;
  std::string name_path = "world";
  if (v.type == Value::Type::kScalar) {
    world.name = ReadString(v, "world");
  } else {
    const MapView m(v, "world", "must be a world name or a map {name, offset_m, yaw_deg}");
    m.AllowOnly({"name", "offset_m", "yaw_deg"});
    name_value = &m.Require("name");
    name_path = m.PathOf("name");
    world.name = ReadString(*name_value, name_path);
    world.offset_m = m.Vector3("offset_m", Eigen::Vector3d::Zero());
    world.yaw_deg = m.Number("yaw_deg", Closed(-360.0, 360.0), 0.0);
  }
  if (catalog.worlds.count(world.name) == 0) {
    std::vector<std::string> names;
    for (const auto& [known, info] : catalog.worlds) names.push_back(known);
    Fail(*name_value, name_path, "unknown world; valid: " + Join(names));
  }
  return world;
}

std::string ReadPlatform(const Value& v, const Catalog& catalog) {
  const std::string platform = ReadString(v, "platform");
  if (!Contains(catalog.platforms, platform)) {
    Fail(v, "platform", "unknown platform; valid: " + Join(catalog.platforms));
  }
  return platform;
}

// [x, y, z, speed_mps] or [x, y, z, speed_mps, dwell_s].
Waypoint ReadWaypoint(const Value& v, const std::string& path) {
  if (v.type != Value::Type::kList || (v.items.size() != 4 && v.items.size() != 5)) {
    Fail(v, path, "must be [x, y, z, speed_mps] or [x, y, z, speed_mps, dwell_s]");
  }
  Waypoint w;
  for (int i = 0; i < 3; ++i) w.p_W[i] = ReadNumber(v.items[i], Index(path, i));
  w.speed_mps = ReadNumber(v.items[3], Index(path, 3), AboveUpTo(0.0, kMaxSpeedMps));
  if (v.items.size() == 5) {
    w.dwell_s = ReadNumber(v.items[4], Index(path, 4), Closed(0.0, kMaxDurationS));
  }
  return w;
}

std::string FormatWaypoint(const Waypoint& w) {
  return "[" + FormatNumber(w.p_W.x()) + ", " + FormatNumber(w.p_W.y()) + ", " +
         FormatNumber(w.p_W.z()) + ", " + FormatNumber(w.speed_mps) + ", " +
         FormatNumber(w.dwell_s) + "]";
}

// A route written with its waypoints listed (as ScenarioToJson writes it) must
// list the points the route itself gives, so an edited list is not ignored.
void CheckListedWaypoints(const Value& v, const std::string& path,
                          const std::vector<Waypoint>& expected) {
  RequireList(v, path, "must be a list of [x, y, z, speed_mps, dwell_s]");
  if (v.items.size() != expected.size()) {
    Fail(v, path,
         "lists " + std::to_string(v.items.size()) + " points but the route gives " +
             std::to_string(expected.size()) + "; remove it to use the route's own");
  }
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Waypoint listed = ReadWaypoint(v.items[i], Index(path, i));
    const Waypoint& want = expected[i];
    const bool same = (listed.p_W - want.p_W).cwiseAbs().maxCoeff() <= kWaypointTolerance &&
                      std::abs(listed.speed_mps - want.speed_mps) <= kWaypointTolerance &&
                      std::abs(listed.dwell_s - want.dwell_s) <= kWaypointTolerance;
    if (!same) {
      Fail(v.items[i], Index(path, i),
           "differs from the route's point " + FormatWaypoint(want) +
               "; remove the list to use the route's own");
    }
  }
}

// A route of the world's catalog entry, placed into the scenario's frame.
std::vector<Waypoint> NamedRoute(const Value& name_value, const std::string& name_path,
                                 const std::string& name, const WorldPlacement& world,
                                 const std::string& platform, const Catalog& catalog) {
  const WorldInfo& info = catalog.worlds.at(world.name);
  const auto route = info.routes.find(name);
  if (route == info.routes.end()) {
    std::vector<std::string> names;
    for (const auto& [known, unused] : info.routes) names.push_back(known);
    Fail(name_value, name_path, "unknown route of world " + world.name + "; valid: " + Join(names));
  }
  if (!route->second.platforms.empty() && !Contains(route->second.platforms, platform)) {
    Fail(name_value, name_path,
         "does not allow platform " + platform + "; allowed: " + Join(route->second.platforms));
  }
  std::vector<Waypoint> placed = route->second.waypoints;
  for (Waypoint& w : placed) w.p_W = PlacePoint(world, w.p_W);
  return placed;
}

bool NamedRouteClosed(const std::string& name, const WorldPlacement& world,
                      const Catalog& catalog) {
  return catalog.worlds.at(world.name).routes.at(name).closed;
}

RouteSpec ReadRoute(const Value& v, const WorldPlacement& world, const std::string& platform,
                    const Catalog& catalog) {
  RouteSpec route;
  if (v.type == Value::Type::kScalar) {
    route.kind = RouteSpec::Kind::kNamed;
    route.name = ReadString(v, "route");
    route.waypoints = NamedRoute(v, "route", route.name, world, platform, catalog);
    route.closed = NamedRouteClosed(route.name, world, catalog);
    return route;
  }
  const MapView m(v, "route", "must be a route name or a map with a type");
  const Value& type_value = m.Require("type");
  const std::string type = ReadString(type_value, m.PathOf("type"));
  const RouteKindInfo* kind = nullptr;
  std::vector<std::string> types;
  for (const RouteKindInfo& info : kRouteKinds) {
    types.push_back(info.type);
    if (type == info.type) kind = &info;
  }
  if (kind == nullptr) {
    Fail(type_value, m.PathOf("type"), "unknown route type; valid: " + Join(types, false));
  }
  route.kind = kind->kind;
  // The keys each kind takes (`waypoints`: the resolved points, checked below).
  // The generator branch reads every generator field; those this kind does
  // not take were rejected here, so they keep their defaults.
  switch (route.kind) {
    case RouteSpec::Kind::kNamed:
      m.AllowOnly({"type", "name", "waypoints"});
      break;
    case RouteSpec::Kind::kWaypoints:
      m.AllowOnly({"type", "points", "closed"});
      break;
    case RouteSpec::Kind::kLoop:
    case RouteSpec::Kind::kFigure8:
      m.AllowOnly({"type", "center", "radius_m", "speed_mps", "laps", "heading_deg", "waypoints"});
      break;
    case RouteSpec::Kind::kLine:
      m.AllowOnly({"type", "start", "heading_deg", "length_m", "speed_mps", "waypoints"});
      break;
    case RouteSpec::Kind::kStairs:
      m.AllowOnly({"type", "start", "heading_deg", "steps", "step_rise_m", "step_run_m",
                   "speed_mps", "waypoints"});
      break;
    case RouteSpec::Kind::kStopAndGo:
      m.AllowOnly({"type", "start", "heading_deg", "length_m", "speed_mps", "stop_every_m",
                   "stop_s", "waypoints"});
      break;
  }

  if (route.kind == RouteSpec::Kind::kNamed) {
    const Value& name_value = m.Require("name");
    route.name = ReadString(name_value, m.PathOf("name"));
    route.waypoints =
        NamedRoute(name_value, m.PathOf("name"), route.name, world, platform, catalog);
    route.closed = NamedRouteClosed(route.name, world, catalog);
  } else if (route.kind == RouteSpec::Kind::kWaypoints) {
    const Value& points = RequireList(m.Require("points"), m.PathOf("points"),
                                      "must be a list of [x, y, z, speed_mps(, dwell_s)]");
    if (points.items.empty()) Fail(points, m.PathOf("points"), "must list at least one point");
    for (std::size_t i = 0; i < points.items.size(); ++i) {
      route.waypoints.push_back(ReadWaypoint(points.items[i], Index(m.PathOf("points"), i)));
    }
    route.closed = m.Bool("closed", false);
    return route;
  } else {
    const bool centred =
        route.kind == RouteSpec::Kind::kLoop || route.kind == RouteSpec::Kind::kFigure8;
    route.start_m = m.Vector3(centred ? "center" : "start", Eigen::Vector3d::Zero());
    route.heading_deg = m.Number("heading_deg", Closed(-360.0, 360.0), route.heading_deg);
    route.speed_mps = m.Number("speed_mps", AboveUpTo(0.0, kMaxSpeedMps), route.speed_mps);
    route.radius_m = m.Number("radius_m", AboveUpTo(0.0, 1000.0), route.radius_m);
    route.laps = m.Int("laps", Closed(1, 1000), route.laps);
    route.length_m = m.Number("length_m", AboveUpTo(0.0, 100000.0), route.length_m);
    route.steps = m.Int("steps", Closed(1, 1000), route.steps);
    route.step_rise_m = m.Number("step_rise_m", AboveUpTo(0.0, 0.5), route.step_rise_m);
    route.step_run_m = m.Number("step_run_m", AboveUpTo(0.0, 2.0), route.step_run_m);
    route.stop_s = m.Number("stop_s", AboveUpTo(0.0, 3600.0), route.stop_s);
    route.stop_every_m = m.Number("stop_every_m", Closed(0.1, 100000.0), route.stop_every_m);
    if (route.kind == RouteSpec::Kind::kStopAndGo && !(route.stop_every_m < route.length_m)) {
      const Value* every = m.Find("stop_every_m");
      const Value shown = DefaultValue(FormatNumber(route.stop_every_m), v);
      Fail(every ? *every : shown, m.PathOf("stop_every_m"),
           "must be < length_m (" + FormatNumber(route.length_m) + ")");
    }
    route.waypoints = GenerateRouteWaypoints(route);
  }
  if (const Value* listed = m.Find("waypoints")) {
    CheckListedWaypoints(*listed, m.PathOf("waypoints"), route.waypoints);
  }
  return route;
}

sensors::ImuConfig ReadImu(const Value& v, const std::string& path, double physics_rate_hz,
                           const Catalog& catalog) {
  const MapView m(v, path);
  std::vector<std::string> keys = {"name", "preset", "rate_hz"};
  for (const NoiseField& field : kNoiseFields) keys.push_back(field.key);
  m.AllowOnly(keys);

  sensors::ImuConfig imu;
  if (const Value* name = m.Find("name")) imu.name = ReadName(*name, m.PathOf("name"), false);

  const Value default_preset = DefaultValue(imu.preset, v);
  const Value& preset = m.Find("preset") ? *m.Find("preset") : default_preset;
  imu.preset = ReadString(preset, m.PathOf("preset"));
  // An empty preset starts every noise field at 0 (noise given in full).
  if (!imu.preset.empty()) {
    const auto found = catalog.imu_presets.find(imu.preset);
    if (found == catalog.imu_presets.end()) {
      std::vector<std::string> names;
      for (const auto& [known, params] : catalog.imu_presets) names.push_back(known);
      Fail(preset, m.PathOf("preset"),
           "unknown IMU preset; valid: " + Join(names) + ", or \"\" for none");
    }
    imu.noise = found->second;
  }

  const Value default_rate = DefaultValue(FormatNumber(imu.rate_hz), v);
  const Value& rate = m.Find("rate_hz") ? *m.Find("rate_hz") : default_rate;
  imu.rate_hz = ReadNumber(rate, m.PathOf("rate_hz"), Above(0.0));
  if (imu.rate_hz < 1.0) Fail(rate, m.PathOf("rate_hz"), "must be at least 1 Hz");
  // Sensors sample on physics steps, so the IMU period must be whole steps.
  const double steps_per_sample = physics_rate_hz / imu.rate_hz;
  const double whole = std::round(steps_per_sample);
  if (whole < 1.0 || std::abs(steps_per_sample - whole) > 1e-9 * steps_per_sample) {
    Fail(rate, m.PathOf("rate_hz"),
         "must divide physics_rate_hz (" + FormatNumber(physics_rate_hz) + ") exactly");
  }

  for (const NoiseField& field : kNoiseFields) {
    if (const Value* value = m.Find(field.key)) {
      imu.noise.*field.member = ReadNumber(*value, m.PathOf(field.key), AtLeast(0.0));
    }
  }
  return imu;
}

// The numeric fields of a LiDAR a scenario may set after its preset.
struct LidarNumberField {
  const char* key;
  double sensors::LidarConfig::*member;
  Range range;
};

const LidarNumberField kLidarNumberFields[] = {
    {"beam_fire_interval_s", &sensors::LidarConfig::beam_fire_interval_s, {0.0, kInf, false, false}},
    {"rosette_points_per_s", &sensors::LidarConfig::rosette_points_per_s, {0.0, kInf, true, false}},
    {"rosette_fov_deg", &sensors::LidarConfig::rosette_fov_deg, {0.0, 180.0, true, true}},
    {"min_range_m", &sensors::LidarConfig::min_range_m, {0.0, kInf, false, false}},
    {"max_range_m", &sensors::LidarConfig::max_range_m, {0.0, kInf, true, false}},
    {"range_noise_m", &sensors::LidarConfig::range_noise_m, {0.0, kInf, false, false}},
    {"intensity_scale", &sensors::LidarConfig::intensity_scale, {0.0, kInf, true, false}},
    {"detection_threshold", &sensors::LidarConfig::detection_threshold, {0.0, kInf, true, false}},
    {"receiver_noise", &sensors::LidarConfig::receiver_noise, {0.0, kInf, false, false}},
    {"medium_range_jitter_m", &sensors::LidarConfig::medium_range_jitter_m, {0.0, kInf, false, false}},
    {"dropout_probability", &sensors::LidarConfig::dropout_probability, {0.0, 1.0, false, false}},
    {"default_reflectivity", &sensors::LidarConfig::default_reflectivity, {0.0, 1.0, false, false}},
};

const std::pair<const char*, sensors::ReturnMode> kReturnModes[] = {
    {"strongest", sensors::ReturnMode::kStrongest},
    {"last", sensors::ReturnMode::kLast},
    {"dual", sensors::ReturnMode::kDual},
};

std::string ReturnModeName(sensors::ReturnMode mode) {
  for (const auto& [name, value] : kReturnModes) {
    if (value == mode) return name;
  }
  return "strongest";
}

// A LiDAR: its preset, then the fields written over it.
sensors::LidarConfig ReadLidar(const Value& v, const std::string& path, const std::string& default_name,
                               double physics_rate_hz, const Catalog& catalog,
                               const std::vector<std::string>& materials) {
  const MapView m(v, path, "must be a map of LiDAR fields, or a list of them");
  std::vector<std::string> keys = {"name", "preset", "mount", "rate_hz", "elevations_deg", "columns",
                                   "return_mode", "reflectivity"};
  for (const LidarNumberField& field : kLidarNumberFields) keys.push_back(field.key);
  m.AllowOnly(keys);

  const Value default_preset = DefaultValue("os1_64", v);
  const Value& preset = m.Find("preset") ? *m.Find("preset") : default_preset;
  const std::string preset_name = ReadString(preset, m.PathOf("preset"));
  const auto found = catalog.lidar_presets.find(preset_name);
  if (found == catalog.lidar_presets.end()) {
    std::vector<std::string> names;
    for (const auto& [known, config] : catalog.lidar_presets) names.push_back(known);
    Fail(preset, m.PathOf("preset"), "unknown LiDAR preset; valid: " + Join(names));
  }
  sensors::LidarConfig lidar = found->second;
  lidar.name = default_name;
  if (const Value* name = m.Find("name")) lidar.name = ReadName(*name, m.PathOf("name"), false);
  lidar.mount = m.String("mount", "lidar0");
  if (lidar.mount.empty()) Fail(*m.Find("mount"), m.PathOf("mount"), "must not be empty");

  const Value default_rate = DefaultValue(FormatNumber(lidar.rate_hz), v);
  const Value& rate = m.Find("rate_hz") ? *m.Find("rate_hz") : default_rate;
  lidar.rate_hz = ReadNumber(rate, m.PathOf("rate_hz"), Above(0.0));
  // Scans start on physics steps, so the scan period must be whole steps.
  const double steps_per_scan = physics_rate_hz / lidar.rate_hz;
  if (std::round(steps_per_scan) < 1.0 ||
      std::abs(steps_per_scan - std::round(steps_per_scan)) > 1e-9 * steps_per_scan) {
    Fail(rate, m.PathOf("rate_hz"),
         "must divide physics_rate_hz (" + FormatNumber(physics_rate_hz) + ") exactly");
  }
  if (const Value* elevations = m.Find("elevations_deg")) {
    RequireList(*elevations, m.PathOf("elevations_deg"), "must be a list of beam elevations in degrees");
    lidar.elevations_deg.clear();
    for (std::size_t i = 0; i < elevations->items.size(); ++i) {
      lidar.elevations_deg.push_back(
          ReadNumber(elevations->items[i], Index(m.PathOf("elevations_deg"), i), Closed(-90.0, 90.0)));
    }
  }
  lidar.columns = m.Int("columns", Closed(1.0, 65536.0), lidar.columns);
  if (const Value* mode = m.Find("return_mode")) {
    const std::string text = ReadString(*mode, m.PathOf("return_mode"));
    const auto known = std::find_if(std::begin(kReturnModes), std::end(kReturnModes),
                                    [&](const auto& entry) { return text == entry.first; });
    if (known == std::end(kReturnModes)) {
      Fail(*mode, m.PathOf("return_mode"), "unknown return mode; valid: strongest, last, dual");
    }
    lidar.return_mode = known->second;
  }
  if (const Value* table = m.Find("reflectivity")) {
    const MapView r(*table, m.PathOf("reflectivity"), "must be a map of material kind to reflectivity");
    for (const Member& member : table->members) {
      lidar.reflectivity[member.key] = ReadNumber(member.value, r.PathOf(member.key), Closed(0.0, 1.0));
      // A kind names the materials whose name is it or ends in _<kind>. One
      // that is neither the preset's (the bundled worlds' kinds) nor any
      // material's here would be ignored: a misspelt kind.
      const std::string suffix = "_" + member.key;
      const bool known = found->second.reflectivity.count(member.key) > 0;
      const bool used = known || std::any_of(materials.begin(), materials.end(), [&](const std::string& name) {
        return name == member.key ||
               (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0);
      });
      if (!used) {
        std::vector<std::string> kinds;
        for (const std::string& name : materials) kinds.push_back(name.substr(name.rfind('_') + 1));
        std::sort(kinds.begin(), kinds.end());
        kinds.erase(std::unique(kinds.begin(), kinds.end()), kinds.end());
        throw InputError(member.key_where, r.PathOf(member.key), Show(member.value),
                         "not a kind of the preset's table, and no material of the world or the platform is of it "
                         "(its name is it or ends in " + suffix + "); kinds here: " + Join(kinds, false));
      }
    }
  }
  for (const LidarNumberField& field : kLidarNumberFields) {
    if (const Value* value = m.Find(field.key)) {
      lidar.*field.member = ReadNumber(*value, m.PathOf(field.key), field.range);
    }
  }
  // Fields of the other scan pattern would be ignored: they are errors.
  const bool rosette = lidar.pattern == sensors::ScanPattern::kRosette;
  for (const char* key : {"elevations_deg", "columns", "beam_fire_interval_s", "rosette_points_per_s",
                          "rosette_fov_deg"}) {
    const bool rosette_key = std::string_view(key).rfind("rosette_", 0) == 0;
    if (const Value* value = m.Find(key); value != nullptr && rosette_key != rosette) {
      Fail(*value, m.PathOf(key),
           std::string("applies to ") + (rosette ? "spinning" : "rosette") + " LiDARs only; preset " +
               preset_name + " is a " + (rosette ? "rosette" : "spinning") + " one");
    }
  }
  lidar.Validate(v.where, path);
  return lidar;
}

// The numeric fields of a camera a scenario may set after its preset;
// times are given in ms and stored in s.
struct CameraNumberField {
  const char* key;
  double (*get)(const sensors::CameraConfig&);
  void (*set)(sensors::CameraConfig&, double);
  Range range;
};

#define GAUNTLET_CAMERA_FIELD(key, expr, scale, range) \
  {key, [](const sensors::CameraConfig& c) { return c.expr / (scale); }, \
   [](sensors::CameraConfig& c, double x) { c.expr = x * (scale); }, range}
const CameraNumberField kCameraNumberFields[] = {
    GAUNTLET_CAMERA_FIELD("fovy_deg", intrinsics.fovy_deg, 1.0, AboveUpTo(0.0, 179.0)),
    GAUNTLET_CAMERA_FIELD("znear_m", intrinsics.znear_m, 1.0, Above(0.0)),
    GAUNTLET_CAMERA_FIELD("zfar_m", intrinsics.zfar_m, 1.0, Above(0.0)),
    GAUNTLET_CAMERA_FIELD("baseline_m", baseline_m, 1.0, AboveUpTo(0.0, 10.0)),
    GAUNTLET_CAMERA_FIELD("reference_exposure_ms", sensor.reference_exposure_s, 1e-3, AboveUpTo(0.0, 1000.0)),
    GAUNTLET_CAMERA_FIELD("full_well_e", sensor.full_well_e, 1.0, AtLeast(1.0)),
    GAUNTLET_CAMERA_FIELD("read_noise", sensor.read_noise, 1.0, Closed(0.0, 1.0)),
    GAUNTLET_CAMERA_FIELD("gamma", sensor.gamma, 1.0, Closed(0.1, 10.0)),
    GAUNTLET_CAMERA_FIELD("rolling_shutter_ms", rolling_shutter_s, 1e-3, AtLeast(0.0)),
    GAUNTLET_CAMERA_FIELD("airlight", airlight, 1.0, Closed(0.0, 10.0)),
    GAUNTLET_CAMERA_FIELD("frame_drop_probability", frame_drop_probability, 1.0, Closed(0.0, 1.0)),
};
const CameraNumberField kExposureFields[] = {
    GAUNTLET_CAMERA_FIELD("exposure_ms", fixed_exposure.exposure_s, 1e-3, Above(0.0)),
    GAUNTLET_CAMERA_FIELD("gain", fixed_exposure.gain, 1.0, Closed(1.0, 1024.0)),
    GAUNTLET_CAMERA_FIELD("target", auto_exposure_limits.target, 1.0, AboveUpTo(0.0, 0.999)),
    GAUNTLET_CAMERA_FIELD("min_exposure_ms", auto_exposure_limits.min_exposure_s, 1e-3, Above(0.0)),
    GAUNTLET_CAMERA_FIELD("max_exposure_ms", auto_exposure_limits.max_exposure_s, 1e-3, Above(0.0)),
    GAUNTLET_CAMERA_FIELD("max_gain", auto_exposure_limits.max_gain, 1.0, Closed(1.0, 1024.0)),
    GAUNTLET_CAMERA_FIELD("damping", auto_exposure_limits.damping, 1.0, AboveUpTo(0.0, 1.0)),
};
#undef GAUNTLET_CAMERA_FIELD

// A camera or stereo pair: its preset, then the fields written over it.
sensors::CameraConfig ReadCamera(const Value& v, const std::string& path, const std::string& default_name,
                                 double physics_rate_hz, const Catalog& catalog) {
  const MapView m(v, path, "must be a map of camera fields, or a list of them");
  std::vector<std::string> keys = {"name",   "right_name", "preset",     "mount",         "rate_hz", "width",
                                   "height", "stereo",     "color",      "distortion",    "exposure",
                                   "max_subframes", "rolling_shutter_bands"};
  for (const CameraNumberField& field : kCameraNumberFields) keys.push_back(field.key);
  m.AllowOnly(keys);

  const Value default_preset = DefaultValue("mono_640x480", v);
  const Value& preset = m.Find("preset") ? *m.Find("preset") : default_preset;
  const std::string preset_name = ReadString(preset, m.PathOf("preset"));
  const auto found = catalog.camera_presets.find(preset_name);
  if (found == catalog.camera_presets.end()) {
    std::vector<std::string> names;
    for (const auto& [known, config] : catalog.camera_presets) names.push_back(known);
    Fail(preset, m.PathOf("preset"), "unknown camera preset; valid: " + Join(names));
  }
  sensors::CameraConfig camera = found->second;
  camera.name = default_name;
  if (const Value* name = m.Find("name")) camera.name = ReadName(*name, m.PathOf("name"), false);
  camera.right_name = camera.name + "_right";
  if (camera.name.size() > 3 && camera.name.rfind("cam", 0) == 0 &&
      std::all_of(camera.name.begin() + 3, camera.name.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
    // cam0 -> cam1: the number plus one, in decimal digits (any length).
    std::string digits = camera.name.substr(3);
    digits.erase(0, std::min(digits.find_first_not_of('0'), digits.size() - 1));
    int k = static_cast<int>(digits.size()) - 1;
    for (; k >= 0 && digits[static_cast<std::size_t>(k)] == '9'; --k) digits[static_cast<std::size_t>(k)] = '0';
    if (k < 0) {
      digits.insert(digits.begin(), '1');
    } else {
      ++digits[static_cast<std::size_t>(k)];
    }
    camera.right_name = "cam" + digits;
  }
  if (const Value* name = m.Find("right_name")) camera.right_name = ReadName(*name, m.PathOf("right_name"), false);
  camera.mount = m.String("mount", "cam0");
  if (camera.mount.empty()) Fail(*m.Find("mount"), m.PathOf("mount"), "must not be empty");

  const Value default_rate = DefaultValue(FormatNumber(camera.rate_hz), v);
  const Value& rate = m.Find("rate_hz") ? *m.Find("rate_hz") : default_rate;
  camera.rate_hz = ReadNumber(rate, m.PathOf("rate_hz"), AboveUpTo(0.0, 1000.0));
  // Frames are taken on physics steps, so the frame period must be whole steps.
  const double steps_per_frame = physics_rate_hz / camera.rate_hz;
  if (std::round(steps_per_frame) < 1.0 ||
      std::abs(steps_per_frame - std::round(steps_per_frame)) > 1e-9 * steps_per_frame) {
    Fail(rate, m.PathOf("rate_hz"),
         "must divide physics_rate_hz (" + FormatNumber(physics_rate_hz) + ") exactly");
  }
  camera.intrinsics.width = m.Int("width", Closed(16.0, 4096.0), camera.intrinsics.width);
  camera.intrinsics.height = m.Int("height", Closed(16.0, 4096.0), camera.intrinsics.height);
  camera.stereo = m.Bool("stereo", camera.stereo);
  if (const Value* color = m.Find("color")) {
    const std::string text = ReadString(*color, m.PathOf("color"));
    if (text != "grey" && text != "rgb") Fail(*color, m.PathOf("color"), "must be grey or rgb");
    camera.channels = text == "grey" ? 1 : 3;
  }
  if (const Value* d = m.Find("distortion")) {
    RequireList(*d, m.PathOf("distortion"), "must be a list [k1, k2, p1, p2] or [k1, k2, p1, p2, k3]");
    if (d->items.size() != 4 && d->items.size() != 5) {
      Fail(*d, m.PathOf("distortion"), "must list 4 or 5 coefficients: k1, k2, p1, p2[, k3]");
    }
    double* coefficient[] = {&camera.distortion.k1, &camera.distortion.k2, &camera.distortion.p1,
                             &camera.distortion.p2, &camera.distortion.k3};
    camera.distortion.k3 = 0.0;
    for (std::size_t i = 0; i < d->items.size(); ++i) {
      *coefficient[i] = ReadNumber(d->items[i], Index(m.PathOf("distortion"), i), Closed(-10.0, 10.0));
    }
  }
  if (const Value* e = m.Find("exposure")) {
    const MapView x(*e, m.PathOf("exposure"), "must be a map of exposure fields");
    std::vector<std::string> exposure_keys = {"mode"};
    for (const CameraNumberField& field : kExposureFields) exposure_keys.push_back(field.key);
    x.AllowOnly(exposure_keys);
    if (const Value* mode = x.Find("mode")) {
      const std::string text = ReadString(*mode, x.PathOf("mode"));
      if (text != "auto" && text != "fixed") Fail(*mode, x.PathOf("mode"), "must be auto or fixed");
      camera.auto_exposure = text == "auto";
    }
    for (const CameraNumberField& field : kExposureFields) {
      if (const Value* value = x.Find(field.key)) field.set(camera, ReadNumber(*value, x.PathOf(field.key), field.range));
    }
  }
  camera.max_subframes = m.Int("max_subframes", Closed(1.0, 64.0), camera.max_subframes);
  camera.rolling_shutter_bands = m.Int("rolling_shutter_bands", Closed(2.0, 4096.0), camera.rolling_shutter_bands);
  for (const CameraNumberField& field : kCameraNumberFields) {
    if (const Value* value = m.Find(field.key)) field.set(camera, ReadNumber(*value, m.PathOf(field.key), field.range));
  }
  for (const char* key : {"baseline_m", "right_name"}) {
    if (!camera.stereo && m.Find(key)) Fail(*m.Find(key), m.PathOf(key), "applies to stereo cameras only (stereo: true)");
  }
  // Rules between fields are reported where the file writes the field
  // they name ("exposure.max_exposure_ms" under `exposure`), else at the
  // camera.
  camera.ValidateFields(
      [&](std::string_view field) {
        const Value* at = &v;
        std::string_view rest = field;
        while (!rest.empty() && at->type == Value::Type::kMap) {
          const std::size_t dot = rest.find('.');
          const std::string_view key = rest.substr(0, dot);
          const auto member = std::find_if(at->members.begin(), at->members.end(),
                                           [&](const Member& mm) { return mm.key == key; });
          if (member == at->members.end()) break;
          at = &member->value;
          rest = dot == std::string_view::npos ? std::string_view() : rest.substr(dot + 1);
        }
        return at->where;
      },
      path);
  return camera;
}

SensorsSpec ReadSensors(const Value* v, const Value& root, double physics_rate_hz,
                        const Catalog& catalog, const std::vector<std::string>& materials) {
  Value empty;
  empty.type = Value::Type::kMap;
  empty.where = v ? v->where : root.where;
  const MapView m(v ? *v : empty, "sensors");
  m.AllowOnly({"imu", "lidar", "camera"});
  SensorsSpec sensors;
  const Value* imu = m.Find("imu");
  sensors.imu = ReadImu(imu ? *imu : empty, m.PathOf("imu"), physics_rate_hz, catalog);
  if (const Value* lidar = m.Find("lidar")) {
    // One LiDAR as a map, several as a list of maps.
    std::map<std::string, SourceLocation> names;
    const auto add = [&](const Value& item, const std::string& path, const std::string& default_name) {
      sensors::LidarConfig config = ReadLidar(item, path, default_name, physics_rate_hz, catalog, materials);
      const auto [first, inserted] = names.emplace(config.name, item.where);
      if (!inserted || config.name == sensors.imu.name) {
        Fail(item, path + ".name",
             "duplicate sensor name " + config.name +
                 (inserted ? " (the IMU's)" : "; first given at " + Describe(first->second)));
      }
      sensors.lidars.push_back(std::move(config));
    };
    if (lidar->type == Value::Type::kList) {
      for (std::size_t i = 0; i < lidar->items.size(); ++i) {
        add(lidar->items[i], Index(m.PathOf("lidar"), i), "lidar" + std::to_string(i));
      }
    } else {
      add(*lidar, m.PathOf("lidar"), "lidar0");
    }
  }
  if (const Value* camera = m.Find("camera")) {
    // Sensor names are unique across the IMU, LiDARs and camera streams,
    // a camera's depth stream (sensors/<name>/ with --record) included.
    std::map<std::string, std::string> names;  // name -> whose it is
    names.emplace(sensors.imu.name, "the IMU's");
    for (const auto& l : sensors.lidars) names.emplace(l.name, "a LiDAR's");
    const auto claim = [&](const std::string& name, const Value& item, const std::string& path,
                           const std::string& whose, const std::string& what = "duplicate sensor name ") {
      const auto [first, inserted] = names.emplace(name, whose);
      if (!inserted) Fail(item, path, what + name + " (" + first->second + ")");
    };
    int next_index = 0;
    const auto add = [&](const Value& item, const std::string& path) {
      sensors::CameraConfig config =
          ReadCamera(item, path, "cam" + std::to_string(next_index), physics_rate_hz, catalog);
      const std::string at = " at " + Describe(item.where);
      claim(config.name, item, path + ".name", "a camera's" + at);
      if (config.stereo) claim(config.right_name, item, path + ".right_name", "a right camera's" + at);
      claim(DepthStreamName(config.name), item, path + ".name",
            "the depth stream of camera " + config.name + at, "its depth stream's name is taken: ");
      next_index += config.stereo ? 2 : 1;
      sensors.cameras.push_back(std::move(config));
    };
    if (camera->type == Value::Type::kList) {
      for (std::size_t i = 0; i < camera->items.size(); ++i) add(camera->items[i], Index(m.PathOf("camera"), i));
    } else {
      add(*camera, m.PathOf("camera"));
    }
  }
  return sensors;
}

const estimator::EstimatorType* FindType(const Catalog& catalog, const std::string& type) {
  for (const estimator::EstimatorType& known : catalog.estimator_types) {
    if (known.type == type) return &known;
  }
  return nullptr;
}

// A numeric ParamSpec with min = max = 0 declares no bounds.
bool HasBounds(const estimator::ParamSpec& spec) { return !(spec.min == 0.0 && spec.max == 0.0); }

estimator::ParamMap ReadParams(const Value* v, const std::string& path,
                               const estimator::EstimatorType& type) {
  estimator::ParamMap params;
  for (const estimator::ParamSpec& spec : type.params) params[spec.name] = spec.default_value;
  if (v == nullptr) return params;
  const MapView m(*v, path);
  for (const Member& member : v->members) {
    const auto spec =
        std::find_if(type.params.begin(), type.params.end(),
                     [&](const estimator::ParamSpec& s) { return s.name == member.key; });
    const std::string param_path = m.PathOf(member.key);
    if (spec == type.params.end()) {
      std::vector<std::string> names;
      for (const estimator::ParamSpec& s : type.params) names.push_back(s.name);
      throw InputError(
          member.key_where, param_path, Show(member.value),
          "unknown parameter of estimator type " + type.type + "; valid: " + Join(names, false));
    }
    if (std::holds_alternative<bool>(spec->default_value)) {
      params[member.key] = ReadBool(member.value, param_path);
    } else if (std::holds_alternative<double>(spec->default_value)) {
      const Range range = HasBounds(*spec) ? Closed(spec->min, spec->max) : Range{};
      const double number = ReadNumber(member.value, param_path, range);
      if (spec->integer && number != std::trunc(number)) Fail(member.value, param_path, "must be a whole number");
      params[member.key] = number;
    } else {
      const std::string value = ReadString(member.value, param_path);
      if (!spec->choices.empty() && !Contains(spec->choices, value)) {
        Fail(member.value, param_path, "unknown choice; valid: " + Join(spec->choices, false));
      }
      params[member.key] = value;
    }
  }
  // Rules between two parameters: reported at the one the file sets (this
  // one when both are), naming both values.
  for (const estimator::ParamSpec& spec : type.params) {
    if (spec.at_least.empty()) continue;
    const double value = std::get<double>(params.at(spec.name));
    const double bound = std::get<double>(params.at(spec.at_least));
    if (value >= bound) continue;
    if (const Value* own = m.Find(spec.name)) {
      Fail(*own, m.PathOf(spec.name),
           "must be >= " + spec.at_least + " (" + FormatNumber(bound) + ")");
    }
    // Only the other one is set: this one keeps its default (the defaults
    // themselves keep every rule).
    const Value* other = m.Find(spec.at_least);
    if (other == nullptr) throw std::logic_error(type.type + ": defaults break " + spec.name + " >= " + spec.at_least);
    Fail(*other, m.PathOf(spec.at_least),
         "must be <= " + spec.name + " (" + FormatNumber(value) + ", its default)");
  }
  return params;
}

std::vector<EstimatorSpec> ReadEstimators(const Value* v, const Value& root, const SensorsSpec& sensors,
                                          const Catalog& catalog) {
  std::vector<EstimatorSpec> estimators;
  if (v == nullptr) {
    const estimator::EstimatorType* type = FindType(catalog, kDefaultEstimatorType);
    if (type == nullptr) {
      throw InputError(
          root.where, "estimators", "",
          std::string("is required (no ") + kDefaultEstimatorType + " type to default to)");
    }
    estimators.push_back(
        {kDefaultEstimatorName, type->type, ReadParams(nullptr, "", *type), root.where});
    return estimators;
  }
  RequireList(*v, "estimators", "must be a list of {name, type, params}");
  if (v->items.empty()) Fail(*v, "estimators", "must list at least one estimator");
  std::map<std::string, SourceLocation> seen;
  for (std::size_t i = 0; i < v->items.size(); ++i) {
    const MapView m(v->items[i], Index("estimators", i));
    m.AllowOnly({"name", "type", "params"});
    EstimatorSpec spec;
    const Value& name = m.Require("name");
    spec.name = ReadName(name, m.PathOf("name"), false);
    const auto [first, inserted] = seen.emplace(spec.name, name.where);
    if (!inserted) {
      Fail(name, m.PathOf("name"),
           "duplicate estimator name; first given at " + Describe(first->second));
    }
    const Value& type_value = m.Require("type");
    spec.type = ReadString(type_value, m.PathOf("type"));
    const estimator::EstimatorType* type = FindType(catalog, spec.type);
    if (type == nullptr) {
      std::vector<std::string> names;
      for (const estimator::EstimatorType& known : catalog.estimator_types) {
        names.push_back(known.type);
      }
      Fail(type_value, m.PathOf("type"), "unknown estimator type; valid: " + Join(names));
    }
    spec.params = ReadParams(m.Find("params"), m.PathOf("params"), *type);
    if (type->needs_lidar) {
      if (sensors.lidars.empty()) {
        Fail(type_value, m.PathOf("type"), "registers LiDAR scans: the scenario needs sensors.lidar");
      }
      const auto lidar = spec.params.find("lidar");
      if (lidar != spec.params.end()) {
        const std::string& wanted = std::get<std::string>(lidar->second);
        const bool known = wanted.empty() || std::any_of(sensors.lidars.begin(), sensors.lidars.end(),
                                                         [&](const auto& l) { return l.name == wanted; });
        if (!known) {
          std::vector<std::string> names;
          for (const auto& l : sensors.lidars) names.push_back(l.name);
          const MapView params(*m.Find("params"), m.PathOf("params"));
          Fail(params.Require("lidar"), params.PathOf("lidar"), "no such LiDAR; valid: " + Join(names));
        }
      }
    }
    if (type->needs_stereo_camera) {
      const auto stereo = [](const auto& c) { return c.stereo; };
      if (std::none_of(sensors.cameras.begin(), sensors.cameras.end(), stereo)) {
        Fail(type_value, m.PathOf("type"), "tracks stereo images: the scenario needs a stereo sensors.camera");
      }
    }
    // A `camera` parameter (vio, super_odometry's vision) names a stereo camera.
    {
      const auto camera = spec.params.find("camera");
      if (camera != spec.params.end()) {
        const std::string& wanted = std::get<std::string>(camera->second);
        const bool known = wanted.empty() || std::any_of(sensors.cameras.begin(), sensors.cameras.end(),
                                                         [&](const auto& c) { return c.stereo && c.name == wanted; });
        if (!known) {
          std::vector<std::string> names;
          for (const auto& c : sensors.cameras) {
            if (c.stereo) names.push_back(c.name);
          }
          const MapView params(*m.Find("params"), m.PathOf("params"));
          Fail(params.Require("camera"), params.PathOf("camera"), "no such stereo camera; valid: " + Join(names));
        }
      }
    }
    spec.where = v->items[i].where;
    estimators.push_back(std::move(spec));
  }
  return estimators;
}

std::vector<DegradationEvent> ReadDegradations(const Value* v, double duration_s,
                                               const Catalog& catalog) {
  std::vector<DegradationEvent> events;
  if (v == nullptr) return events;
  RequireList(*v, "degradations", "must be a list of {type, name, from_s, to_s, ...}");
  std::map<std::string, SourceLocation> seen;
  for (std::size_t i = 0; i < v->items.size(); ++i) {
    const Value& item = v->items[i];
    const MapView m(item, Index("degradations", i));
    DegradationEvent event;
    const Value& type_value = m.Require("type");
    event.type = ReadString(type_value, m.PathOf("type"));
    const auto spec =
        std::find_if(catalog.degradation_types.begin(), catalog.degradation_types.end(),
                     [&](const DegradationTypeSpec& s) { return s.type == event.type; });
    if (spec == catalog.degradation_types.end()) {
      std::vector<std::string> names;
      for (const DegradationTypeSpec& s : catalog.degradation_types) names.push_back(s.type);
      Fail(type_value, m.PathOf("type"), "unknown degradation type; valid: " + Join(names));
    }
    std::vector<std::string> keys = {"type", "name", "from_s", "to_s"};
    for (const DegradationParamSpec& param : spec->params) keys.push_back(param.name);
    m.AllowOnly(keys);

    const Value* name = m.Find("name");
    event.name =
        name ? ReadName(*name, m.PathOf("name"), false) : event.type + "_" + std::to_string(i);
    const auto [first, inserted] = seen.emplace(event.name, name ? name->where : item.where);
    if (!inserted) {
      if (name != nullptr) {
        Fail(*name, m.PathOf("name"),
             "duplicate degradation name; first given at " + Describe(first->second));
      }
      Fail(item, m.path(),
           "its default name " + event.name + " is taken (at " + Describe(first->second) +
               "); give it a name");
    }

    event.from_s = m.RequiredNumber("from_s", AtLeast(0.0));
    const Value& to = m.Require("to_s");
    event.to_s = ReadNumber(to, m.PathOf("to_s"));
    if (!(event.to_s > event.from_s)) {
      Fail(to, m.PathOf("to_s"), "must be > from_s (" + FormatNumber(event.from_s) + ")");
    }
    if (event.to_s > duration_s) {
      Fail(to, m.PathOf("to_s"), "must be <= duration_s (" + FormatNumber(duration_s) + ")");
    }
    std::vector<std::string> given_of_group;
    for (const DegradationParamSpec& param : spec->params) {
      const Value* value = m.Find(param.name);
      const bool in_group = Contains(spec->one_of, param.name);
      if (value != nullptr && in_group) given_of_group.push_back(param.name);
      switch (param.kind) {
        case DegradationParamSpec::Kind::kVector3: {
          Eigen::Vector3d x = param.default_vector;
          if (value != nullptr) {
            x = ReadVector3(*value, m.PathOf(param.name));
            for (int a = 0; a < 3; ++a) {
              if (x[a] < param.min || x[a] > param.max) {
                Fail(*value, m.PathOf(param.name),
                     "components must be in [" + FormatNumber(param.min) + ", " + FormatNumber(param.max) + "]");
              }
            }
          }
          event.vectors[param.name] = x;
          break;
        }
        case DegradationParamSpec::Kind::kChoice: {
          std::string choice = param.choices.front();
          if (value != nullptr) {
            choice = ReadString(*value, m.PathOf(param.name));
            if (!Contains(param.choices, choice)) {
              Fail(*value, m.PathOf(param.name), "unknown choice; valid: " + Join(param.choices, false));
            }
          }
          event.choices[param.name] = choice;
          break;
        }
        case DegradationParamSpec::Kind::kNumber:
          if (value != nullptr) {
            event.params[param.name] = ReadNumber(*value, m.PathOf(param.name), Closed(param.min, param.max));
            if (param.integer && event.params[param.name] != std::trunc(event.params[param.name])) {
              Fail(*value, m.PathOf(param.name), "must be a whole number");
            }
          } else if (param.default_value) {
            event.params[param.name] = *param.default_value;
          } else if (!in_group) {
            throw InputError(item.where, m.PathOf(param.name), "",
                             "is required by degradation type " + event.type);
          }
          break;
      }
    }
    if (!spec->one_of.empty() && given_of_group.size() != 1) {
      throw InputError(item.where, m.path(), Join(given_of_group, false),
                       "give exactly one of " + Join(spec->one_of, false));
    }
    // A parameter of another shape (or region) would be silently unused.
    for (const DegradationParamSpec& param : spec->params) {
      if (param.only_with.empty()) continue;
      const std::string& choice = event.choices.at(param.only_with);
      if (Contains(param.only_with_values, choice)) continue;
      event.inapplicable.insert(param.name);
      if (const Value* value = m.Find(param.name)) {
        Fail(*value, m.PathOf(param.name),
             "applies only with " + param.only_with + " " + Join(param.only_with_values, false) + "; this event's " +
                 param.only_with + " is " + choice);
      }
    }
    if (spec->check) {
      const std::string broken = spec->check(event);
      if (!broken.empty()) throw InputError(item.where, m.path(), "", broken);
    }
    event.where = item.where;
    events.push_back(std::move(event));
  }
  return events;
}

std::vector<std::string> EstimatorNames(const Scenario& s) {
  std::vector<std::string> names;
  for (const EstimatorSpec& e : s.estimators) names.push_back(e.name);
  return names;
}

std::string ReadEstimatorRef(const Value& v, const std::string& path, const Scenario& s) {
  const std::string name = ReadString(v, path);
  if (!Contains(EstimatorNames(s), name)) {
    Fail(v, path, "unknown estimator; valid: " + Join(EstimatorNames(s)));
  }
  return name;
}

eval::Window ReadWindow(const Value& v, const std::string& path, const Scenario& s,
                        const Catalog& catalog) {
  const std::string forms = "{from_s, to_s}, {during: EVENT} or {in_zone: ZONE}";
  const MapView m(v, path, "must be a map: " + forms);
  m.AllowOnly({"from_s", "to_s", "during", "in_zone"});
  const bool times = m.Find("from_s") || m.Find("to_s");
  const Value* during = m.Find("during");
  const Value* zone = m.Find("in_zone");
  const int forms_given = int{times} + int{during != nullptr} + int{zone != nullptr};
  if (forms_given != 1) Fail(v, path, "must be exactly one of " + forms);

  eval::Window window;
  if (times) {
    window.kind = eval::Window::Kind::kTimes;
    window.from_s = m.RequiredNumber("from_s", AtLeast(0.0));
    const Value& to = m.Require("to_s");
    window.to_s = ReadNumber(to, m.PathOf("to_s"));
    if (!(window.to_s > window.from_s)) {
      Fail(to, m.PathOf("to_s"), "must be > from_s (" + FormatNumber(window.from_s) + ")");
    }
    if (window.to_s > s.duration_s) {
      Fail(to, m.PathOf("to_s"), "must be <= duration_s (" + FormatNumber(s.duration_s) + ")");
    }
  } else if (during != nullptr) {
    window.kind = eval::Window::Kind::kDuring;
    window.name = ReadString(*during, m.PathOf("during"));
    std::vector<std::string> events;
    for (const DegradationEvent& e : s.degradations) events.push_back(e.name);
    if (!Contains(events, window.name)) {
      Fail(*during, m.PathOf("during"), "unknown event; valid: " + Join(events));
    }
  } else {
    window.kind = eval::Window::Kind::kInZone;
    window.name = ReadString(*zone, m.PathOf("in_zone"));
    const std::vector<std::string>& zones = catalog.worlds.at(s.world.name).zones;
    if (!Contains(zones, window.name)) {
      Fail(*zone, m.PathOf("in_zone"),
           "unknown zone of world " + s.world.name + "; valid: " + Join(zones));
    }
  }
  return window;
}

eval::Stat ReadStat(const Value& stat, const std::string& path) {
  const std::string name = ReadString(stat, path);
  const auto found = std::find_if(std::begin(kStats), std::end(kStats),
                                  [&](const StatInfo& info) { return name == info.name; });
  if (found == std::end(kStats)) {
    std::vector<std::string> names;
    for (const StatInfo& info : kStats) names.push_back(info.name);
    Fail(stat, path, "unknown stat; valid: " + Join(names, false));
  }
  return found->stat;
}

std::vector<eval::Assertion> ReadExpect(const Value* v, const Scenario& s, const Catalog& catalog) {
  std::vector<eval::Assertion> expect;
  if (v == nullptr) return expect;
  RequireList(*v, "expect", "must be a list of {metric, max | min, ...}");
  for (std::size_t i = 0; i < v->items.size(); ++i) {
    const Value& item = v->items[i];
    const MapView m(item, Index("expect", i));
    eval::Assertion a;
    if (const Value* event = m.Find("event")) {
      // An engine event: {event: engine_off | engine_on, engine, estimator,
      // within_s, after: <degradation>}, the delay from the degradation's
      // start (off) or end (on) bounded by within_s.
      m.AllowOnly({"event", "engine", "estimator", "within_s", "after", "stat", "min_rate"});
      const std::string kind = ReadString(*event, m.PathOf("event"));
      if (kind != "engine_off" && kind != "engine_on") {
        Fail(*event, m.PathOf("event"), "unknown event; valid: engine_off, engine_on");
      }
      a.metric = kind == "engine_off" ? "engine_off_delay_s" : "engine_on_delay_s";
      a.max = ReadNumber(m.Require("within_s"), m.PathOf("within_s"), AboveUpTo(0.0, kMaxDurationS));
      const Value& after = m.Require("after");
      a.window.kind = eval::Window::Kind::kDuring;
      a.window.name = ReadString(after, m.PathOf("after"));
      std::vector<std::string> events;
      for (const DegradationEvent& e : s.degradations) events.push_back(e.name);
      if (!Contains(events, a.window.name)) Fail(after, m.PathOf("after"), "unknown event; valid: " + Join(events));
    } else {
      m.AllowOnly({"metric", "estimator", "engine", "max", "min", "window", "stat", "max_ratio_to", "min_rate"});
      const Value& metric = m.Require("metric");
      a.metric = ReadString(metric, m.PathOf("metric"));
      if (!Contains(catalog.metrics, a.metric)) {
        Fail(metric, m.PathOf("metric"), "unknown metric; valid: " + Join(catalog.metrics));
      }
    }
    if (const Value* e = m.Find("estimator"))
      a.estimator = ReadEstimatorRef(*e, m.PathOf("estimator"), s);
    if (eval::IsEngineMetric(a.metric)) {
      // The engine of an engine metric, and an estimator that selects engines.
      const Value& engine = m.Require("engine");
      a.engine = ReadString(engine, m.PathOf("engine"));
      if (a.engine != "lidar" && a.engine != "vision" && a.engine != "learned_imu") {
        Fail(engine, m.PathOf("engine"), "unknown engine; valid: lidar, vision, learned_imu");
      }
      if (a.estimator.empty()) Fail(item, m.path(), "an engine metric must name its estimator (estimator: <name>)");
      const auto spec = std::find_if(s.estimators.begin(), s.estimators.end(),
                                     [&](const EstimatorSpec& e) { return e.name == a.estimator; });
      if (spec->type != "super_odometry") {
        Fail(*m.Find("estimator"), m.PathOf("estimator"),
             "estimator " + a.estimator + " is of type " + spec->type + ": only super_odometry selects engines");
      }
    } else if (const Value* engine = m.Find("engine")) {
      Fail(*engine, m.PathOf("engine"), "only valid with an engine metric (" + Join(eval::EngineMetricNames()) + ")");
    }
    if (m.Find("event") != nullptr) {
      a.where = item.where;
      if (const Value* stat = m.Find("stat")) a.stat = ReadStat(*stat, m.PathOf("stat"));
      if (const Value* rate = m.Find("min_rate")) {
        if (a.stat != eval::Stat::kPassRate) Fail(*rate, m.PathOf("min_rate"), "only valid with stat: pass_rate");
        a.min_rate = ReadNumber(*rate, m.PathOf("min_rate"), Closed(0.0, 1.0));
      }
      expect.push_back(std::move(a));
      continue;
    }

    const Value* max = m.Find("max");
    const Value* min = m.Find("min");
    if (max != nullptr && min != nullptr) {
      Fail(*min, m.PathOf("min"), "give exactly one of max and min");
    }
    if (max == nullptr && min == nullptr) Fail(item, m.path(), "must give max or min");
    if (max != nullptr) a.max = ReadNumber(*max, m.PathOf("max"));
    if (min != nullptr) a.min = ReadNumber(*min, m.PathOf("min"));

    if (const Value* w = m.Find("window"))
      a.window = ReadWindow(*w, m.PathOf("window"), s, catalog);

    if (const Value* stat = m.Find("stat")) a.stat = ReadStat(*stat, m.PathOf("stat"));

    if (const Value* other = m.Find("max_ratio_to")) {
      a.max_ratio_to = ReadEstimatorRef(*other, m.PathOf("max_ratio_to"), s);
      if (a.max_ratio_to == a.estimator) {
        Fail(*other, m.PathOf("max_ratio_to"), "must differ from estimator");
      }
    }

    if (const Value* rate = m.Find("min_rate")) {
      if (a.stat != eval::Stat::kPassRate) {
        Fail(*rate, m.PathOf("min_rate"), "only valid with stat: pass_rate");
      }
      a.min_rate = ReadNumber(*rate, m.PathOf("min_rate"), Closed(0.0, 1.0));
    }
    a.where = item.where;
    expect.push_back(std::move(a));
  }
  return expect;
}

Scenario ReadScenario(const Value& root, const Catalog& catalog) {
  const MapView m(root, "");
  m.AllowOnly({"gauntlet", "name", "description", "seed", "seeds", "duration_s", "physics_rate_hz",
               "world", "platform", "route", "sensors", "estimators", "degradations", "expect"});
  Scenario s;
  const Value& version = m.Require("gauntlet");
  if (ReadInteger(version, "gauntlet") != kSchemaVersion) {
    Fail(version, "gauntlet", "unsupported schema version; must be 1");
  }
  s.name = ReadName(m.Require("name"), "name", /*allow_dash=*/true);
  s.description = m.String("description", "");
  if (const Value* seed = m.Find("seed")) s.seed = ReadUnsigned(*seed, "seed");
  s.seeds = m.Int("seeds", Closed(1, 1000), 1);
  // Seeds run seed, seed + 1, ...: the last must not wrap past 2^64 − 1.
  if (s.seeds > 1 && s.seed > std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(s.seeds - 1)) {
    Fail(*m.Find("seed"), "seed", "with seeds = " + std::to_string(s.seeds) + " the last seed, seed + " +
                                      std::to_string(s.seeds - 1) + ", must not exceed 18446744073709551615");
  }
  s.duration_s = m.RequiredNumber("duration_s", AboveUpTo(0.0, kMaxDurationS));
  s.physics_rate_hz = m.Number("physics_rate_hz", Closed(100.0, 10000.0), 1000.0);
  // Time is integer nanoseconds: a physics step must be a whole number of them.
  if (const Value* rate = m.Find("physics_rate_hz");
      rate != nullptr && (s.physics_rate_hz != std::trunc(s.physics_rate_hz) ||
                          kNanosPerSecond % static_cast<std::int64_t>(s.physics_rate_hz) != 0)) {
    Fail(*rate, "physics_rate_hz",
         "must divide 1000000000 (a whole number of ns per step), e.g. 500, 1000, 2000, 4000");
  }
  if (s.duration_s < 1.0 / s.physics_rate_hz) {
    Fail(m.Require("duration_s"), "duration_s",
         "must be at least one physics step (1/physics_rate_hz = " + FormatNumber(1.0 / s.physics_rate_hz) + " s)");
  }
  s.world = ReadWorld(m.Require("world"), catalog);
  s.platform = ReadPlatform(m.Require("platform"), catalog);
  s.route = ReadRoute(m.Require("route"), s.world, s.platform, catalog);
  // The material names the LiDAR can hit: the world's and the platform's.
  std::vector<std::string> materials = catalog.worlds.at(s.world.name).materials;
  if (const auto it = catalog.platform_materials.find(s.platform); it != catalog.platform_materials.end()) {
    materials.insert(materials.end(), it->second.begin(), it->second.end());
  }
  s.sensors = ReadSensors(m.Find("sensors"), root, s.physics_rate_hz, catalog, materials);
  s.estimators = ReadEstimators(m.Find("estimators"), root, s.sensors, catalog);
  s.degradations = ReadDegradations(m.Find("degradations"), s.duration_s, catalog);
  s.expect = ReadExpect(m.Find("expect"), s, catalog);
  return s;
}

// ---------------------------------------------------------------------------
// Writing.

nlohmann::json VectorJson(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

nlohmann::json WaypointsJson(const std::vector<Waypoint>& waypoints) {
  nlohmann::json list = nlohmann::json::array();
  for (const Waypoint& w : waypoints) {
    list.push_back(
        nlohmann::json::array({w.p_W.x(), w.p_W.y(), w.p_W.z(), w.speed_mps, w.dwell_s}));
  }
  return list;
}

nlohmann::json RouteJson(const RouteSpec& route) {
  nlohmann::json j;
  j["type"] = RouteTypeName(route.kind);
  switch (route.kind) {
    case RouteSpec::Kind::kNamed:
      j["name"] = route.name;
      break;
    case RouteSpec::Kind::kWaypoints:
      j["points"] = WaypointsJson(route.waypoints);
      j["closed"] = route.closed;
      return j;
    case RouteSpec::Kind::kLoop:
    case RouteSpec::Kind::kFigure8:
      j["center"] = VectorJson(route.start_m);
      j["radius_m"] = route.radius_m;
      j["speed_mps"] = route.speed_mps;
      j["laps"] = route.laps;
      j["heading_deg"] = route.heading_deg;
      break;
    case RouteSpec::Kind::kLine:
      j["start"] = VectorJson(route.start_m);
      j["heading_deg"] = route.heading_deg;
      j["length_m"] = route.length_m;
      j["speed_mps"] = route.speed_mps;
      break;
    case RouteSpec::Kind::kStairs:
      j["start"] = VectorJson(route.start_m);
      j["heading_deg"] = route.heading_deg;
      j["steps"] = route.steps;
      j["step_rise_m"] = route.step_rise_m;
      j["step_run_m"] = route.step_run_m;
      j["speed_mps"] = route.speed_mps;
      break;
    case RouteSpec::Kind::kStopAndGo:
      j["start"] = VectorJson(route.start_m);
      j["heading_deg"] = route.heading_deg;
      j["length_m"] = route.length_m;
      j["speed_mps"] = route.speed_mps;
      j["stop_every_m"] = route.stop_every_m;
      j["stop_s"] = route.stop_s;
      break;
  }
  if (route.kind == RouteSpec::Kind::kNamed) {
    // Placing a named route needs the catalog; write what the loader placed.
    if (!route.waypoints.empty()) j["waypoints"] = WaypointsJson(route.waypoints);
  } else {
    // Generated from the parameters just written, so a scenario built in code
    // (waypoints not filled) still writes what the loader will check.
    j["waypoints"] = WaypointsJson(GenerateRouteWaypoints(route));
  }
  return j;
}

nlohmann::json WindowJson(const eval::Window& window) {
  switch (window.kind) {
    case eval::Window::Kind::kTimes:
      return {{"from_s", window.from_s}, {"to_s", window.to_s}};
    case eval::Window::Kind::kDuring:
      return {{"during", window.name}};
    case eval::Window::Kind::kInZone:
      return {{"in_zone", window.name}};
    case eval::Window::Kind::kWhole:
      break;
  }
  return nullptr;
}

}  // namespace

std::string DepthStreamName(const std::string& camera) {
  if (camera.size() > 3 && camera.rfind("cam", 0) == 0 &&
      std::all_of(camera.begin() + 3, camera.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return "depth" + camera.substr(3);
  }
  return camera + "_depth";
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& file_label,
                       const Catalog& catalog, const LoadOptions& options) {
  Value root = ParseDocument(yaml_text, file_label);
  for (const std::string& assignment : options.set_overrides) ApplyOverride(root, assignment);
  Scenario scenario = ReadScenario(root, catalog);
  scenario.file = file_label;
  if (options.seed) scenario.seed = *options.seed;
  return scenario;
}

Scenario LoadScenario(const std::string& path, const Catalog& catalog, const LoadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such scenario file");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": is not a file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in || in.bad()) throw InputError(path + ": cannot read the scenario file");
  return ParseScenario(text.str(), path, catalog, options);
}

nlohmann::json ScenarioToJson(const Scenario& s) {
  nlohmann::json j;
  j["gauntlet"] = kSchemaVersion;
  j["name"] = s.name;
  j["description"] = s.description;
  j["seed"] = s.seed;
  j["seeds"] = s.seeds;
  j["duration_s"] = s.duration_s;
  j["physics_rate_hz"] = s.physics_rate_hz;
  j["world"] = {{"name", s.world.name},
                {"offset_m", VectorJson(s.world.offset_m)},
                {"yaw_deg", s.world.yaw_deg}};
  j["platform"] = s.platform;
  j["route"] = RouteJson(s.route);

  nlohmann::json imu = {{"name", s.sensors.imu.name},
                        {"preset", s.sensors.imu.preset},
                        {"rate_hz", s.sensors.imu.rate_hz}};
  for (const NoiseField& field : kNoiseFields) imu[field.key] = s.sensors.imu.noise.*field.member;
  j["sensors"] = {{"imu", imu}};
  if (!s.sensors.lidars.empty()) {
    nlohmann::json lidars = nlohmann::json::array();
    for (const sensors::LidarConfig& l : s.sensors.lidars) {
      nlohmann::json lidar = {{"name", l.name},
                              {"preset", l.preset},
                              {"mount", l.mount},
                              {"rate_hz", l.rate_hz},
                              {"return_mode", ReturnModeName(l.return_mode)},
                              {"reflectivity", l.reflectivity}};
      if (l.pattern == sensors::ScanPattern::kSpinning) {
        lidar["elevations_deg"] = l.elevations_deg;
        lidar["columns"] = l.columns;
      }
      const bool rosette = l.pattern == sensors::ScanPattern::kRosette;
      for (const LidarNumberField& field : kLidarNumberFields) {
        const std::string_view key = field.key;
        const bool rosette_key = key.rfind("rosette_", 0) == 0;
        if ((rosette_key && !rosette) || (key == "beam_fire_interval_s" && rosette)) continue;
        lidar[field.key] = l.*field.member;
      }
      lidars.push_back(lidar);
    }
    j["sensors"]["lidar"] = lidars;
  }
  if (!s.sensors.cameras.empty()) {
    nlohmann::json cameras = nlohmann::json::array();
    for (const sensors::CameraConfig& c : s.sensors.cameras) {
      nlohmann::json camera = {{"name", c.name},
                               {"preset", c.preset},
                               {"mount", c.mount},
                               {"rate_hz", c.rate_hz},
                               {"width", c.intrinsics.width},
                               {"height", c.intrinsics.height},
                               {"stereo", c.stereo},
                               {"color", c.channels == 1 ? "grey" : "rgb"},
                               {"distortion", {c.distortion.k1, c.distortion.k2, c.distortion.p1,
                                               c.distortion.p2, c.distortion.k3}},
                               {"max_subframes", c.max_subframes},
                               {"rolling_shutter_bands", c.rolling_shutter_bands}};
      if (c.stereo) camera["right_name"] = c.right_name;
      for (const CameraNumberField& field : kCameraNumberFields) {
        if (std::string_view(field.key) == "baseline_m" && !c.stereo) continue;
        camera[field.key] = field.get(c);
      }
      nlohmann::json exposure = {{"mode", c.auto_exposure ? "auto" : "fixed"}};
      for (const CameraNumberField& field : kExposureFields) exposure[field.key] = field.get(c);
      camera["exposure"] = exposure;
      cameras.push_back(camera);
    }
    j["sensors"]["camera"] = cameras;
  }

  j["estimators"] = nlohmann::json::array();
  for (const EstimatorSpec& e : s.estimators) {
    nlohmann::json params = nlohmann::json::object();
    for (const auto& param : e.params) {
      const std::string& name = param.first;
      std::visit([&params, &name](const auto& v) { params[name] = v; }, param.second);
    }
    j["estimators"].push_back({{"name", e.name}, {"type", e.type}, {"params", params}});
  }

  j["degradations"] = nlohmann::json::array();
  for (const DegradationEvent& d : s.degradations) {
    nlohmann::json event = {
        {"type", d.type}, {"name", d.name}, {"from_s", d.from_s}, {"to_s", d.to_s}};
    for (const auto& [name, value] : d.params) {
      if (d.inapplicable.count(name) == 0) event[name] = value;
    }
    for (const auto& [name, value] : d.vectors) {
      if (d.inapplicable.count(name) == 0) event[name] = VectorJson(value);
    }
    for (const auto& [name, value] : d.choices) event[name] = value;
    j["degradations"].push_back(event);
  }

  j["expect"] = nlohmann::json::array();
  for (const eval::Assertion& a : s.expect) {
    nlohmann::json assertion = {{"metric", a.metric}, {"stat", StatName(a.stat)}};
    if (!a.estimator.empty()) assertion["estimator"] = a.estimator;
    if (a.max) assertion["max"] = *a.max;
    if (a.min) assertion["min"] = *a.min;
    if (a.window.kind != eval::Window::Kind::kWhole) assertion["window"] = WindowJson(a.window);
    if (!a.max_ratio_to.empty()) assertion["max_ratio_to"] = a.max_ratio_to;
    if (a.stat == eval::Stat::kPassRate) assertion["min_rate"] = a.min_rate;
    j["expect"].push_back(assertion);
  }
  return j;
}

}  // namespace gauntlet::harness
