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

TEST_CASE("the estimate errors file has one row an estimate, in file order") {
  LocalizationBenchmarkResult r;
  LocalizationResult a;
  a.sequence = "boreas-2021-09-02-11-42";
  a.errors = {{100, 7, {0.01, -0.02, 0.0, 0.0, 0.0, 0.5}}, {200, 8, {-0.03, 0.04, 0, 0, 0, -1}}};
  r.sequences = {a};
  const std::string csv = FormatEstimateErrors(r);
  CHECK(csv.rfind("sequence,t_test_us,t_ref_us,lateral_m,", 0) == 0);
  CHECK(csv.find("boreas-2021-09-02-11-42,100,7,0.010000,-0.020000,0.000000,0.000000,0.000000,"
                 "0.500000\nboreas-2021-09-02-11-42,200,8,-0.030000,0.040000,") !=
        std::string::npos);
}

}  // namespace
}  // namespace whiteout::eval
