#include "eval/localization_report.h"

#include <doctest/doctest.h>

#include <string>

namespace whiteout::eval {
namespace {

TEST_CASE("the localization report shows RMSEs per sequence, the mean and consistency") {
  LocalizationBenchmarkResult r;
  LocalizationResult a;
  a.sequence = "boreas-2021-09-02-11-42";
  a.num_estimates = 499;
  a.rmse = {0.032, 0.039, 0.05, 0.01, 0.02, 0.042};
  a.consistency = 0.9;
  r.sequences = {a};
  r.rmse = a.rmse;
  r.consistency = 0.9;
  const std::string text = FormatLocalizationReport(r, ReportFormat::kText);
  CHECK(text.find("lateral (m)") != std::string::npos);
  CHECK(text.find("0.0320") != std::string::npos);
  CHECK(text.find("0.900") != std::string::npos);
  const std::string csv = FormatLocalizationReport(r, ReportFormat::kCsv);
  CHECK(csv.find("boreas-2021-09-02-11-42,499,0.032000,0.039000,0.050000,0.010000,0.020000,"
                 "0.042000,0.900\n") != std::string::npos);
  r.consistency.reset();
  const std::string md = FormatLocalizationReport(r, ReportFormat::kMarkdown);
  CHECK(md.find("| **mean** | **0.032** | **0.039** | **0.042** | - |") != std::string::npos);
}

}  // namespace
}  // namespace whiteout::eval
