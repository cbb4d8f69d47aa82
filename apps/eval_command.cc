// whiteout eval odometry --pred DIR --gt ROOT [--dim 2|3] [--out FILE.csv|FILE.md|FILE.txt]
// The Boreas devkit's odometry metric: per-sequence and mean t_err (%) and
// r_err (deg/100 m) for every <sequence>.txt in DIR against ROOT/<sequence>.
#include <fmt/core.h>

#include <filesystem>
#include <string>
#include <string_view>

#include "apps/cli_args.h"
#include "core/base/atomic_file.h"
#include "eval/odometry_benchmark.h"
#include "eval/odometry_report.h"

namespace whiteout::apps {
namespace {

constexpr char kEvalUsage[] =
    "usage: whiteout eval <metric> [options]\n\n"
    "metrics:\n"
    "  odometry   KITTI-style drift of devkit prediction files (t_err %, r_err deg/100 m)\n";

int RunEvalOdometry(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"pred", true, true, "folder of prediction files, one <sequence>.txt per sequence"},
      {"gt", true, true, "folder holding the Boreas sequence folders named like the files"},
      {"dim", true, false, "3 (SE(3), lidar ground truth; default) or 2 (SE(2), radar)"},
      {"out", true, false, "also write the table: .csv, .md (Markdown) or text otherwise"},
  };
  auto args = CliArgs::Parse(argc, argv, specs);
  if (!args.ok()) {
    fmt::print(stderr, "eval odometry: {}\n", args.error().message);
    return 2;
  }
  if (args->help_requested()) {
    fmt::print("{}", CliArgs::Usage("eval odometry", specs));
    return 0;
  }
  auto dim_value = args->GetInt("dim", 3);
  if (!dim_value.ok() || (*dim_value != 2 && *dim_value != 3)) {
    fmt::print(stderr, "eval odometry: --dim must be 2 or 3{}\n",
               dim_value.ok() ? "" : " (" + dim_value.error().message + ")");
    return 2;
  }
  const auto dim = *dim_value == 2 ? eval::OdometryDim::kSE2 : eval::OdometryDim::kSE3;
  auto result = eval::EvaluateOdometryFolder(*args->Get("pred"), *args->Get("gt"), dim);
  if (!result.ok()) {
    fmt::print(stderr, "eval odometry: {}\n", result.error().message);
    return 1;
  }
  fmt::print("{}", eval::FormatOdometryReport(*result, eval::ReportFormat::kText));
  for (const auto& s : result->sequences) {
    if (s.num_interpolated > 0) {
      fmt::print("note: {}: {} of {} ground-truth stamps had no prediction and were "
                 "WNOA-interpolated\n",
                 s.sequence, s.num_interpolated, s.num_frames);
    }
    if (dim == eval::OdometryDim::kSE3 && !s.cropped_to_camera) {
      fmt::print("note: {}: no camera stamps, the lidar ground truth was not cropped\n",
                 s.sequence);
    }
  }
  if (auto out = args->Get("out")) {
    const std::filesystem::path path(*out);
    const auto format = path.extension() == ".csv"  ? eval::ReportFormat::kCsv
                        : path.extension() == ".md" ? eval::ReportFormat::kMarkdown
                                                    : eval::ReportFormat::kText;
    const Status written = WriteFileAtomically(path, eval::FormatOdometryReport(*result, format));
    if (!written.ok()) {
      fmt::print(stderr, "eval odometry: {}\n", written.error().message);
      return 1;
    }
  }
  return 0;
}

}  // namespace

int RunEvalCommand(int argc, char** argv) {
  const std::string_view metric = argc > 1 ? argv[1] : "";
  if (metric == "odometry") return RunEvalOdometry(argc - 1, argv + 1);
  if (metric.empty() || metric == "help" || metric == "--help" || metric == "-h") {
    fmt::print("{}", kEvalUsage);
    return metric.empty() ? 2 : 0;
  }
  fmt::print(stderr, "eval: unknown metric '{}'\n{}", metric, kEvalUsage);
  return 2;
}

}  // namespace whiteout::apps
