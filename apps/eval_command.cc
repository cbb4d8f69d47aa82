// whiteout eval odometry --pred DIR --gt ROOT [--dim 2|3] [--out FILE.csv|FILE.md|FILE.txt]
//     [--crop]
// whiteout eval localization --pred DIR --gt ROOT --ref SEQUENCE
//     [--ref-sensor lidar|radar] [--test-sensor lidar|radar] [--dim 2|3] [--out FILE]
//     [--errors FILE.csv]
// The Boreas devkit's metrics: odometry drift (t_err %, r_err deg/100 m) and metric
// localization RMSE (lateral, longitudinal, heading) for every <sequence>.txt in DIR
// against ROOT/<sequence>.
#include <fmt/core.h>

#include <filesystem>
#include <string>
#include <string_view>

#include "apps/cli_args.h"
#include "core/base/atomic_file.h"
#include "eval/localization_report.h"
#include "eval/odometry_benchmark.h"
#include "eval/odometry_report.h"

namespace whiteout::apps {
namespace {

constexpr char kEvalUsage[] =
    "usage: whiteout eval <metric> [options]\n\n"
    "metrics:\n"
    "  odometry       KITTI-style drift of devkit prediction files (t_err %, r_err deg/100 m)\n"
    "  localization   RMSE of devkit localization files against a map sequence\n";

eval::ReportFormat FormatOf(const std::filesystem::path& path) {
  return path.extension() == ".csv"  ? eval::ReportFormat::kCsv
         : path.extension() == ".md" ? eval::ReportFormat::kMarkdown
                                     : eval::ReportFormat::kText;
}

int RunEvalOdometry(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"pred", true, true, "folder of prediction files, one <sequence>.txt per sequence"},
      {"gt", true, true, "folder holding the Boreas sequence folders named like the files"},
      {"dim", true, false, "3 (SE(3), lidar ground truth; default) or 2 (SE(2), radar)"},
      {"out", true, false, "also write the table: .csv, .md (Markdown) or text otherwise"},
      {"crop", false, false,
       "evaluate only the ground truth inside each prediction file's time span (partial runs; "
       "not a benchmark figure)"},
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
  eval::OdometryEvalOptions options;
  options.crop_to_predictions = args->Has("crop");
  auto result = eval::EvaluateOdometryFolder(*args->Get("pred"), *args->Get("gt"), dim, options);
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
    if (s.cropped_to_predictions) {
      fmt::print("note: {}: ground truth cropped to the predictions' time span ({} frames); "
                 "not a benchmark figure\n",
                 s.sequence, s.num_frames);
    }
    if (dim == eval::OdometryDim::kSE3 && !s.cropped_to_camera) {
      fmt::print("note: {}: no camera stamps, the lidar ground truth was not cropped\n",
                 s.sequence);
    }
  }
  if (auto out = args->Get("out")) {
    const std::filesystem::path path(*out);
    const Status written =
        WriteFileAtomically(path, eval::FormatOdometryReport(*result, FormatOf(path)));
    if (!written.ok()) {
      fmt::print(stderr, "eval odometry: {}\n", written.error().message);
      return 1;
    }
  }
  return 0;
}

int RunEvalLocalization(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"pred", true, true, "folder of boreas-*.txt localization files, one per repeat sequence"},
      {"gt", true, true, "folder holding the Boreas sequence folders (map and repeats)"},
      {"ref", true, true, "the map (teach) sequence, e.g. boreas-2020-11-26-13-58"},
      {"ref-sensor", true, false, "sensor of the map: lidar (default) or radar"},
      {"test-sensor", true, false, "sensor of the live frames: lidar (default) or radar"},
      {"dim", true, false, "3 (SE(3)) or 2 (SE(2)); default 2 when a radar is involved"},
      {"out", true, false, "also write the table: .csv, .md (Markdown) or text otherwise"},
      {"errors", true, false, "also write every estimate's error (CSV, one row an estimate)"},
  };
  auto args = CliArgs::Parse(argc, argv, specs);
  if (!args.ok()) {
    fmt::print(stderr, "eval localization: {}\n", args.error().message);
    return 2;
  }
  if (args->help_requested()) {
    fmt::print("{}", CliArgs::Usage("eval localization", specs));
    return 0;
  }
  eval::LocalizationOptions options;
  options.ref_sequence = *args->Get("ref");
  for (const auto& [name, sensor] :
       {std::pair{"ref-sensor", &options.ref_sensor}, std::pair{"test-sensor", &options.test_sensor}}) {
    const std::string v = args->GetOr(name, "lidar");
    if (v != "lidar" && v != "radar") {
      fmt::print(stderr, "eval localization: --{} must be lidar or radar, not '{}'\n", name, v);
      return 2;
    }
    *sensor = v == "radar" ? eval::LocalizationSensor::kRadar : eval::LocalizationSensor::kLidar;
  }
  const bool radar = options.ref_sensor == eval::LocalizationSensor::kRadar ||
                     options.test_sensor == eval::LocalizationSensor::kRadar;
  auto dim = args->GetInt("dim", radar ? 2 : 3);
  if (!dim.ok() || (*dim != 2 && *dim != 3)) {
    fmt::print(stderr, "eval localization: --dim must be 2 or 3\n");
    return 2;
  }
  options.se2 = *dim == 2;
  auto result = eval::EvaluateLocalizationFolder(*args->Get("pred"), *args->Get("gt"), options);
  if (!result.ok()) {
    fmt::print(stderr, "eval localization: {}\n", result.error().message);
    return 1;
  }
  fmt::print("{}", eval::FormatLocalizationReport(*result, eval::ReportFormat::kText));
  if (auto out = args->Get("out")) {
    const std::filesystem::path path(*out);
    const Status written =
        WriteFileAtomically(path, eval::FormatLocalizationReport(*result, FormatOf(path)));
    if (!written.ok()) {
      fmt::print(stderr, "eval localization: {}\n", written.error().message);
      return 1;
    }
  }
  if (auto errors = args->Get("errors")) {
    const Status written = WriteFileAtomically(*errors, eval::FormatEstimateErrors(*result));
    if (!written.ok()) {
      fmt::print(stderr, "eval localization: {}\n", written.error().message);
      return 1;
    }
  }
  return 0;
}

}  // namespace

int RunEvalCommand(int argc, char** argv) {
  const std::string_view metric = argc > 1 ? argv[1] : "";
  if (metric == "odometry") return RunEvalOdometry(argc - 1, argv + 1);
  if (metric == "localization") return RunEvalLocalization(argc - 1, argv + 1);
  if (metric.empty() || metric == "help" || metric == "--help" || metric == "-h") {
    fmt::print("{}", kEvalUsage);
    return metric.empty() ? 2 : 0;
  }
  fmt::print(stderr, "eval: unknown metric '{}'\n{}", metric, kEvalUsage);
  return 2;
}

}  // namespace whiteout::apps
