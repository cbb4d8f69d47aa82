// whiteout odometry --sequence DIR --sensor lidar|radar --out FILE [--config YAML]
//                   [--first N] [--count N]
// Writes the devkit prediction file and, beside it, the effective configuration.
#include <fmt/core.h>

#include <filesystem>

#include "apps/cli_args.h"
#include "apps/thread_limit.h"
#include "apps/runner/odometry_runner.h"
#include "apps/progress_printer.h"
#include "core/base/atomic_file.h"
#include "eval/odometry_file.h"
#include "sensors/sequence/open_sequence.h"

namespace whiteout::apps {

int RunOdometryCommand(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"sequence", true, true, "sequence folder: Boreas (real or simulated), RADIATE or Oxford Radar RobotCar"},
      {"sensor", true, true, "lidar | radar"},
      {"out", true, true, "prediction file to write (devkit odometry format, <sequence>.txt)"},
      {"config", true, false, "YAML file overriding the paper's defaults"},
      {"threads", true, false, kThreadsHelp},
      {"first", true, false, "first frame index (default 0)"},
      {"count", true, false, "number of frames (default: all)"},
  };
  auto args = CliArgs::Parse(argc, argv, specs);
  if (!args.ok()) {
    fmt::print(stderr, "{}\n", args.error().message);
    return 2;
  }
  if (args->help_requested()) {
    fmt::print("{}", CliArgs::Usage("odometry", specs));
    return 0;
  }
  auto thread_limit = LimitThreads(args->Get("threads"));
  if (!thread_limit.ok()) {
    fmt::print(stderr, "odometry: {}\n", thread_limit.error().message);
    return 2;
  }
  const std::string sensor_name = *args->Get("sensor");
  if (sensor_name != "lidar" && sensor_name != "radar") {
    fmt::print(stderr, "odometry: --sensor must be lidar or radar, not '{}'\n", sensor_name);
    return 2;
  }
  const auto sensor = sensor_name == "lidar" ? sensors::Sensor::kLidar : sensors::Sensor::kRadar;
  auto first = args->GetInt("first", 0);
  auto count = args->GetInt("count", 0);
  if (!first.ok() || !count.ok() || *first < 0 || *count < 0) {
    fmt::print(stderr, "odometry: {}\n",
               !first.ok() ? first.error().message
                           : !count.ok() ? count.error().message
                                         : std::string("--first and --count must be >= 0"));
    return 2;
  }
  std::optional<std::filesystem::path> config_path;
  if (auto c = args->Get("config")) config_path = *c;
  auto config = runner::LoadOdometryConfig(sensor, config_path);
  if (!config.ok()) {
    fmt::print(stderr, "odometry: {}\n", config.error().message);
    return 1;
  }
  auto seq = sensors::OpenSequence(*args->Get("sequence"));
  if (!seq.ok()) {
    fmt::print(stderr, "odometry: {}\n", seq.error().message);
    return 1;
  }
  ProgressPrinter progress("odometry");
  auto run = runner::RunOdometry(
      **seq, *config, static_cast<size_t>(*first), static_cast<size_t>(*count),
      [&progress](const runner::OdometryProgress& p) { progress.Update(p.done, p.total); });
  progress.Finish();
  if (!run.ok()) {
    fmt::print(stderr, "odometry: {}\n", run.error().message);
    return 1;
  }
  const std::filesystem::path out = *args->Get("out");
  const Status written = eval::WriteOdometryFile(out, runner::ToDevkitPoses(*run, sensor));
  if (!written.ok()) {
    fmt::print(stderr, "odometry: {}\n", written.error().message);
    return 1;
  }
  std::filesystem::path config_out = out;
  config_out.replace_extension(".config.yaml");
  const Status cfg = WriteFileAtomically(config_out, runner::OdometryConfigYaml(*config));
  if (!cfg.ok()) {
    fmt::print(stderr, "odometry: {}\n", cfg.error().message);
    return 1;
  }
  const size_t n = run->frames.size();
  fmt::print("{} {} frames, {} not registered; preprocessing {:.1f} ms, CT-ICP {:.1f} ms, "
             "map {:.1f} ms a frame\nwrote {} and {}\n",
             n, sensor_name, run->num_failed, 1e3 * run->seconds_preprocess / n,
             1e3 * run->seconds_icp / n, 1e3 * run->seconds_map / n, out.string(),
             config_out.string());
  return 0;
}

}  // namespace whiteout::apps
