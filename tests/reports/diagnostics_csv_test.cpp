// Tests for reports/src/diagnostics_csv.cpp: the layout of
// diagnostics.<estimator>.csv, exact round trip of every value (NaN and
// infinities included), and clear errors on malformed files.
#include "gauntlet/reports/diagnostics_csv.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gauntlet/core/error.h"

namespace gauntlet::reports {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

DiagnosticsTable Sample() {
  DiagnosticsTable t;
  t.columns = {"gamma_x", "weak_x", "gelfand_condition"};
  t.Add(100000000, {0.1, 1.0, std::numeric_limits<double>::infinity()});
  t.Add(200000000, {std::numeric_limits<double>::quiet_NaN(), 0.0, 12.5});
  return t;
}

TEST(DiagnosticsCsvTest, HeaderThenOneRowPerUpdate) {
  EXPECT_EQ(DiagnosticsCsv(Sample()),
            "t_ns,gamma_x,weak_x,gelfand_condition\n"
            "100000000,0.1,1,inf\n"
            "200000000,nan,0,12.5\n");
}

TEST(DiagnosticsCsvTest, RoundTripsEveryValueExactly) {
  const fs::path path = fs::temp_directory_path() / ("gauntlet_diag_" + std::to_string(getpid()) + ".csv");
  DiagnosticsTable t = Sample();
  t.Add(300000000, {1.0 / 3.0, -0.0, 1e-300});
  WriteDiagnosticsCsv(path, t);
  const DiagnosticsTable back = ReadDiagnosticsCsv(path);
  fs::remove(path);
  EXPECT_EQ(back.columns, t.columns);
  EXPECT_EQ(back.t, t.t);
  ASSERT_EQ(back.rows.size(), t.rows.size());
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      const double a = t.rows[r][c], b = back.rows[r][c];
      if (std::isnan(a)) {
        EXPECT_TRUE(std::isnan(b));
      } else {
        EXPECT_EQ(a, b) << r << "," << c;
      }
    }
  }
  EXPECT_EQ(back.Column("weak_x"), 1);
  EXPECT_EQ(back.Column("missing"), -1);
}

TEST(DiagnosticsCsvTest, MalformedFilesNameLineAndField) {
  const fs::path path = fs::temp_directory_path() / ("gauntlet_diag_bad_" + std::to_string(getpid()) + ".csv");
  const auto expect_error = [&](const std::string& text, const std::string& what) {
    std::ofstream(path) << text;
    try {
      ReadDiagnosticsCsv(path);
      ADD_FAILURE() << "expected InputError for " << text;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(path.string()));
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  expect_error("time,a\n", ":1: header must start with 't_ns'");
  expect_error("t_ns,a\n1,2,3\n", ":2: 3 fields: must have 2");
  expect_error("t_ns,a\n1,x\n", ":2: a = x: must be a number");
  expect_error("t_ns,a\n1.5,2\n", ":2: t_ns = 1.5: must be an integer");
  fs::remove(path);
}

}  // namespace
}  // namespace gauntlet::reports
