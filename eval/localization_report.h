// The localization benchmark as a table: per sequence and mean RMSE of lateral,
// longitudinal, vertical (m) and roll, pitch, heading (deg), and consistency.
#pragma once

#include <string>

#include "eval/localization_metric.h"
#include "eval/odometry_report.h"

namespace whiteout::eval {

std::string FormatLocalizationReport(const LocalizationBenchmarkResult& result,
                                     ReportFormat format);

// Every estimate's error as CSV, one row an estimate: sequence, t_test_us, t_ref_us and the
// six components (m, deg) as the devkit computes them, for plotting error against time.
std::string FormatEstimateErrors(const LocalizationBenchmarkResult& result);

}  // namespace whiteout::eval
