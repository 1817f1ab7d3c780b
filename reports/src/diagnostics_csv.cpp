#include "gauntlet/reports/diagnostics_csv.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "gauntlet/core/error.h"
#include "text_util.h"

namespace gauntlet::reports {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double ParseNumber(const std::string& text, bool& ok) {
  ok = true;
  if (text == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  double value = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), value);
  ok = r.ec == std::errc() && r.ptr == text.data() + text.size();
  return value;
}

}  // namespace

std::string DiagnosticsCsv(const DiagnosticsTable& table) {
  std::string out = "t_ns";
  for (const std::string& c : table.columns) {
    out += ',';
    out += c;
  }
  out += '\n';
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    out += std::to_string(table.t[r]);
    for (double v : table.rows[r]) {
      out += ',';
      out += internal::ShortestRoundTrip(v);
    }
    out += '\n';
  }
  return out;
}

void WriteDiagnosticsCsv(const std::filesystem::path& path, const DiagnosticsTable& table) {
  internal::WriteFileAtomically(path, DiagnosticsCsv(table));
}

DiagnosticsTable ReadDiagnosticsCsv(const std::filesystem::path& path) {
  const std::string text = internal::ReadWholeFile(path);
  std::istringstream in(text);
  std::string line;
  DiagnosticsTable table;
  const auto fail = [&](int line_no, const std::string& what) {
    throw InputError(path.string() + ":" + std::to_string(line_no) + ": " + what);
  };
  if (!std::getline(in, line)) fail(1, "missing header: the file is empty, expected 't_ns,...'");
  std::vector<std::string> header = SplitCsv(line);
  if (header.empty() || header.front() != "t_ns") fail(1, "header must start with 't_ns'");
  table.columns.assign(header.begin() + 1, header.end());
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<std::string> fields = SplitCsv(line);
    if (fields.size() != header.size()) {
      fail(line_no, std::to_string(fields.size()) + " fields: must have " + std::to_string(header.size()) +
                        ", one per header column");
    }
    Timestamp t = 0;
    const auto r = std::from_chars(fields[0].data(), fields[0].data() + fields[0].size(), t);
    if (r.ec != std::errc() || r.ptr != fields[0].data() + fields[0].size()) {
      fail(line_no, "t_ns = " + fields[0] + ": must be an integer (ns)");
    }
    std::vector<double> values(fields.size() - 1);
    for (std::size_t i = 1; i < fields.size(); ++i) {
      bool ok = false;
      values[i - 1] = ParseNumber(fields[i], ok);
      if (!ok) fail(line_no, header[i] + " = " + fields[i] + ": must be a number, nan or inf");
    }
    table.Add(t, std::move(values));
  }
  return table;
}

}  // namespace gauntlet::reports
