// Per-update diagnostics of an estimator, as reports write and plot them.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gauntlet/core/time.h"

namespace gauntlet {

// Per-update diagnostics of an estimator: one row per exteroceptive update
// (a LiDAR scan for the LiDAR-inertial odometry), written to
// diagnostics.<estimator>.csv and plotted in the HTML report. Every value
// is a number (flags 0/1, an axis by its 6-axis index); every row has one
// value per column.
struct DiagnosticsTable {
  std::vector<std::string> columns;   // names, without the leading time column
  std::vector<Timestamp> t;           // ns, the update's time, one per row
  std::vector<std::vector<double>> rows;

  // Appends a row; `values` has one entry per column (precondition).
  void Add(Timestamp stamp, std::vector<double> values) {
    t.push_back(stamp);
    rows.push_back(std::move(values));
  }
  // Index of a column, or -1.
  int Column(std::string_view name) const {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
};

}  // namespace gauntlet
