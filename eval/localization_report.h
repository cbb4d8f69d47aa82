// The localization benchmark as a table: per sequence and mean RMSE of lateral,
// longitudinal, vertical (m) and roll, pitch, heading (deg), and consistency.
#pragma once

#include <string>

#include "eval/localization_metric.h"
#include "eval/odometry_report.h"

namespace whiteout::eval {

std::string FormatLocalizationReport(const LocalizationBenchmarkResult& result,
                                     ReportFormat format);

}  // namespace whiteout::eval
