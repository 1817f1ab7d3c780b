// diagnostics.<estimator>.csv and timing.<estimator>.csv: an estimator's
// per-update diagnostics, one row per update with a header.
//
//   t_ns,<column>,<column>,...
//   100000000,0.5,1,...
//
// Numbers in the shortest form that reads back exactly; "nan" where a value
// was not computed for that update, "inf" for an unbounded one.
#pragma once

#include <filesystem>
#include <string>

#include "gauntlet/core/diagnostics.h"

namespace gauntlet::reports {

// The file's text.
std::string DiagnosticsCsv(const DiagnosticsTable& table);

// Writes the file atomically; throws RunError naming the path on failure.
void WriteDiagnosticsCsv(const std::filesystem::path& path, const DiagnosticsTable& table);

// Reads a file written by WriteDiagnosticsCsv. Throws InputError naming the
// file, line and field when it is malformed.
DiagnosticsTable ReadDiagnosticsCsv(const std::filesystem::path& path);

}  // namespace gauntlet::reports
