#include "eval/odometry_report.h"

#include <doctest/doctest.h>

#include <string>

namespace whiteout::eval {
namespace {

OdometryBenchmarkResult TwoSequences() {
  OdometryBenchmarkResult r;
  r.dim = OdometryDim::kSE2;
  SequenceOdometryResult a;
  a.sequence = "boreas-2021-08-05-13-34";
  a.num_frames = 4477;
  a.path_length_m = 7962.08;
  a.error.t_err_percent = 2.0;
  a.error.r_err_deg_per_m = 0.0058;
  a.error.num_segments = 8392;
  SequenceOdometryResult b = a;
  b.sequence = "boreas-2021-09-02-11-42";
  b.error.t_err_percent = 2.04;
  b.error.r_err_deg_per_m = 0.0058;
  r.sequences = {a, b};
  r.t_err_percent = 2.02;
  r.r_err_deg_per_m = 0.0058;
  return r;
}

TEST_CASE("the report lists every sequence and the mean in deg/100 m") {
  const auto r = TwoSequences();
  const std::string text = FormatOdometryReport(r, ReportFormat::kText);
  CHECK(text.find("r_err (deg/100 m)") != std::string::npos);
  CHECK(text.find("boreas-2021-09-02-11-42") != std::string::npos);
  CHECK(text.find("mean") != std::string::npos);
  CHECK(text.find("2.0200") != std::string::npos);
  CHECK(text.find("0.5800") != std::string::npos);
  CHECK(text.find("[SE(2)]") != std::string::npos);

  const std::string csv = FormatOdometryReport(r, ReportFormat::kCsv);
  CHECK(csv.find("sequence,dim,frames,interpolated,path_m,segments,t_err_percent,"
                 "r_err_deg_per_100m\n") == 0);
  CHECK(csv.find("boreas-2021-08-05-13-34,SE(2),4477,0,7962.080,8392,2.000000,0.580000\n") !=
        std::string::npos);
  CHECK(csv.find("mean,SE(2),,,,,2.020000,0.580000\n") != std::string::npos);

  const std::string md = FormatOdometryReport(r, ReportFormat::kMarkdown);
  CHECK(md.find("| boreas-2021-09-02-11-42 | 4477 | 7.96 | 2.04 | 0.58 |") != std::string::npos);
  CHECK(md.find("| **mean** | | | **2.02** | **0.58** |") != std::string::npos);
}

}  // namespace
}  // namespace whiteout::eval
