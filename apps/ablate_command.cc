// whiteout ablate --route GT_FOLDER [--start-m M] [--length-m L] [--sensors lidar,radar]
//                 [--conditions clear,snow-blocked,no-doppler,no-motion-comp] [--seed N]
//                 [--out FILE.md]
// Odometry drift on a simulated window of a real drive under controlled conditions, all
// in memory: weather and blockage change the data, the ablations change the estimator.
#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/cli_args.h"
#include "apps/runner/cached_sequence.h"
#include "apps/runner/simulated_odometry.h"
#include "core/base/atomic_file.h"
#include "sim/route/route.h"
#include "sim/sequence/simulated_sequence.h"
#include "sim/weather/weather.h"

namespace whiteout::apps {
namespace {

namespace fs = std::filesystem;

struct Condition {
  std::string name;
  std::string description;
  sim::Weather weather;
  bool doppler = true;
  bool motion_compensation = true;
  bool lidar = true, radar = true;  // which sensors the condition applies to
};

// The lidar's forward direction on Boreas is about +47 deg in the lidar frame, so the
// blocked quarter 2..92 deg is the front of the car, as on the paper's snowstorm drive.
std::vector<Condition> KnownConditions() {
  std::vector<Condition> c;
  c.push_back({"clear", "clear weather", {}, true, true, true, true});
  sim::Weather snow;
  snow.snow_mm_h = 2.5;
  snow.blocked_from_deg = 2.0;
  snow.blocked_width_deg = 90.0;
  c.push_back({"snow-blocked", "snow 2.5 mm/h, front 90 deg of the lidar blocked", snow, true,
               true, true, true});
  c.push_back({"no-doppler", "clear; radar CT-ICP without the Doppler term", {}, false, true,
               false, true});
  c.push_back({"no-motion-comp", "clear; every point at its scan's stamp (no undistortion)", {},
               true, false, true, true});
  return c;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= s.size()) {
    const size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

int RunAblateCommand(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"route", true, true, "ground-truth folder of a real drive (applanix/*_poses.csv)"},
      {"calib", true, false, "folder with T_applanix_lidar.txt and T_radar_lidar.txt "
                             "(default: boreas-calib beside the route's folder)"},
      {"start-m", true, false, "window start along the path, metres (default 1000)"},
      {"length-m", true, false, "window length, metres (default 1000)"},
      {"sensors", true, false, "lidar,radar | lidar | radar (default lidar,radar)"},
      {"conditions", true, false, "comma list of clear, snow-blocked, no-doppler, "
                                  "no-motion-comp (default: all)"},
      {"seed", true, false, "sensor noise seed (default 1)"},
      {"out", true, false, "Markdown file for the results table"},
  };
  auto args = CliArgs::Parse(argc, argv, specs);
  auto fail = [](const std::string& m, int code) {
    fmt::print(stderr, "ablate: {}\n", m);
    return code;
  };
  if (!args.ok()) return fail(args.error().message, 2);
  if (args->help_requested()) {
    fmt::print("{}", CliArgs::Usage("ablate", specs));
    return 0;
  }
  auto start_m = args->GetDouble("start-m", 1000.0);
  auto length_m = args->GetDouble("length-m", 1000.0);
  auto seed = args->GetInt("seed", 1);
  if (!start_m.ok()) return fail(start_m.error().message, 2);
  if (!length_m.ok()) return fail(length_m.error().message, 2);
  if (!seed.ok() || *seed < 0) return fail("--seed must be a non-negative integer", 2);
  const std::string sensors_arg = args->GetOr("sensors", "lidar,radar");
  bool want_lidar = false, want_radar = false;
  for (const auto& s : Split(sensors_arg)) {
    if (s == "lidar") want_lidar = true;
    else if (s == "radar") want_radar = true;
    else return fail("--sensors: '" + s + "' is not lidar or radar", 2);
  }
  std::vector<Condition> conditions;
  const auto known = KnownConditions();
  if (!args->Has("conditions")) {
    conditions = known;
  } else {
    for (const auto& name : Split(*args->Get("conditions"))) {
      auto it = std::find_if(known.begin(), known.end(),
                             [&](const Condition& c) { return c.name == name; });
      if (it == known.end())
        return fail("--conditions: unknown condition '" + name +
                        "' (clear, snow-blocked, no-doppler, no-motion-comp)",
                    2);
      conditions.push_back(*it);
    }
  }

  const fs::path route_dir = *args->Get("route");
  const fs::path calib_dir =
      args->Has("calib") ? fs::path(*args->Get("calib"))
                         : route_dir.lexically_normal().parent_path().parent_path() / "boreas-calib";
  auto route = sim::LoadBoreasRoute(route_dir, calib_dir, *start_m, *length_m);
  if (!route.ok()) return fail(route.error().message, 1);

  std::string table =
      "| condition | sensor | frames | not registered | drift % | deg/100 m | segments | ms a "
      "frame (rendering included) |\n|---|---|---|---|---|---|---|---|\n";
  // Conditions that share weather share one simulated drive (and its radar scans).
  for (size_t i = 0; i < conditions.size();) {
    const sim::Weather weather = conditions[i].weather;
    size_t j = i;
    std::vector<const Condition*> group;
    while (j < conditions.size() && conditions[j].weather.snow_mm_h == weather.snow_mm_h &&
           conditions[j].weather.blocked_width_deg == weather.blocked_width_deg &&
           conditions[j].weather.rain_mm_h == weather.rain_mm_h &&
           conditions[j].weather.fog_alpha == weather.fog_alpha)
      group.push_back(&conditions[j++]);
    i = j;

    sim::SimulationOptions options;
    options.weather = weather;
    options.seed = static_cast<uint64_t>(*seed);
    auto seq = sim::SimulatedSequence::Create(*route, options);
    if (!seq.ok()) return fail(seq.error().message, 1);
    const runner::CachingSequence cached(**seq, /*cache_lidar=*/false, /*cache_radar=*/true);

    for (const Condition* c : group) {
      for (const bool lidar : {true, false}) {
        if (lidar ? !(want_lidar && c->lidar) : !(want_radar && c->radar)) continue;
        auto config = lidar ? runner::OdometryRunConfig::Lidar() : runner::OdometryRunConfig::Radar();
        config.odometry.ct_icp.doppler = config.odometry.ct_icp.doppler && c->doppler;
        config.odometry.motion_compensation = c->motion_compensation;
        const auto t0 = std::chrono::steady_clock::now();
        fmt::print(stderr, "ablate: {} {} on {} ({:.0f} m from {:.0f} m) ...\n", c->name,
                   lidar ? "lidar" : "radar", route->name, *length_m, *start_m);
        auto score = runner::ScoreOdometry(cached, config);
        if (!score.ok()) return fail(c->name + ": " + score.error().message, 1);
        const auto& e = score->metric.error;
        const std::string row = fmt::format(
            "| {} | {} ({}) | {} | {} | {:.2f} | {:.3f} | {} | {:.1f} |\n", c->name,
            lidar ? "lidar" : "radar", lidar ? "SE3" : "SE2", score->num_frames,
            score->num_failed, e.t_err_percent, e.r_err_deg_per_100m(), e.num_segments,
            1e3 * score->seconds_per_frame);
        fmt::print("{}", row);
        fmt::print(stderr, "ablate: done in {:.0f} s\n",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        table += row;
      }
    }
  }
  const std::string doc = fmt::format(
      "# Odometry ablation: {} from {:.0f} m, {:.0f} m, sensor seed {}\n\n{}\n"
      "Conditions: {}.\n",
      route->name, *start_m, *length_m, *seed, table,
      [&] {
        std::string s;
        for (const auto& c : conditions) s += (s.empty() ? "" : "; ") + c.name + " = " + c.description;
        return s;
      }());
  if (auto out = args->Get("out")) {
    const Status st = WriteFileAtomically(*out, doc);
    if (!st.ok()) return fail(st.error().message, 1);
    fmt::print(stderr, "ablate: wrote {}\n", *out);
  }
  return 0;
}

}  // namespace whiteout::apps
