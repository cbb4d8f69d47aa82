// whiteout teach --sequence DIR --sensor lidar|radar --out MAP_DIR [--config YAML]
// Odometry over the teach sequence builds the topometric map (a vertex every 10 m or
// 30 deg, the last 3 motion-compensated scans as its submap) and saves it, complete or
// not at all; the effective odometry configuration is written beside the map directory.
#include <fmt/core.h>

#include <filesystem>

#include "apps/cli_args.h"
#include "apps/thread_limit.h"
#include "apps/runner/teach_runner.h"
#include "apps/progress_printer.h"
#include "core/base/atomic_file.h"
#include "core/map/map_io.h"
#include "core/map/map_storage.h"
#include "sensors/sequence/open_sequence.h"

namespace whiteout::apps {

int RunTeachCommand(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"sequence", true, true, "sequence folder to teach along: Boreas (real or simulated), RADIATE or Oxford"},
      {"sensor", true, true, "lidar | radar: what the map is built from"},
      {"out", true, true, "map directory to write"},
      {"config", true, false, "YAML file overriding the odometry's defaults"},
      {"threads", true, false, kThreadsHelp},
  };
  auto args = CliArgs::Parse(argc, argv, specs);
  if (!args.ok()) {
    fmt::print(stderr, "{}\n", args.error().message);
    return 2;
  }
  if (args->help_requested()) {
    fmt::print("{}", CliArgs::Usage("teach", specs));
    return 0;
  }
  auto thread_limit = LimitThreads(args->Get("threads"));
  if (!thread_limit.ok()) {
    fmt::print(stderr, "teach: {}\n", thread_limit.error().message);
    return 2;
  }
  const std::string sensor_name = *args->Get("sensor");
  if (sensor_name != "lidar" && sensor_name != "radar") {
    fmt::print(stderr, "teach: --sensor must be lidar or radar, not '{}'\n", sensor_name);
    return 2;
  }
  const bool lidar = sensor_name == "lidar";
  runner::TeachRunConfig config = lidar ? runner::TeachRunConfig::Lidar() : runner::TeachRunConfig::Radar();
  std::optional<std::filesystem::path> config_path;
  if (auto c = args->Get("config")) config_path = *c;
  auto odometry = runner::LoadOdometryConfig(config.odometry.sensor, config_path);
  if (!odometry.ok()) {
    fmt::print(stderr, "teach: {}\n", odometry.error().message);
    return 1;
  }
  config.odometry = *odometry;
  auto seq = sensors::OpenSequence(*args->Get("sequence"));
  if (!seq.ok()) {
    fmt::print(stderr, "teach: {}\n", seq.error().message);
    return 1;
  }
  ProgressPrinter progress("teach");
  auto taught = runner::RunTeach(**seq, config, [&progress](const runner::OdometryProgress& p) {
    progress.Update(p.done, p.total);
  });
  progress.Finish();
  if (!taught.ok()) {
    fmt::print(stderr, "teach: {}\n", taught.error().message);
    return 1;
  }
  const std::filesystem::path out = *args->Get("out");
  if (Status s = map::SaveMap(taught->graph, out); !s.ok()) {
    fmt::print(stderr, "teach: {}\n", s.error().message);
    return 1;
  }
  std::filesystem::path config_out = out;
  config_out += ".config.yaml";
  if (Status s = WriteFileAtomically(config_out, runner::OdometryConfigYaml(config.odometry));
      !s.ok()) {
    fmt::print(stderr, "teach: {}\n", s.error().message);
    return 1;
  }
  auto storage = map::MeasureMapStorage(out);
  fmt::print("{} map of {} vertices over {:.0f} m", sensor_name, taught->graph.num_vertices(),
             storage.ok() ? storage->teach_path_length_m : 0.0);
  if (storage.ok() && storage->teach_path_length_m > 0.0)
    fmt::print(", {:.1f} MB/km", storage->MegabytesPerKm());
  fmt::print("; {} of {} frames registered\nwrote {} and {}\n",
             taught->odometry.frames.size() - taught->odometry.num_failed,
             taught->odometry.frames.size(), out.string(), config_out.string());
  return 0;
}

}  // namespace whiteout::apps
