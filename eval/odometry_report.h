// The odometry benchmark as a table: per sequence and mean, t_err (%) and
// r_err (deg/100 m, the paper's unit).
#pragma once

#include <string>

#include "eval/odometry_benchmark.h"

namespace whiteout::eval {

enum class ReportFormat { kText, kCsv, kMarkdown };

std::string FormatOdometryReport(const OdometryBenchmarkResult& result, ReportFormat format);

}  // namespace whiteout::eval
