// whiteout sim --route <gt folder | synthetic> --out DIR [--start-m M] [--length-m L]
//              [--weather clear|snow:<mm/h>|rain:<mm/h>|fog:<alpha>]
//              [--block-lidar <from_deg>:<width_deg>] [--season summer|winter] [--seed N]
//              [--world-seed N] [--change-seed N] [--calib DIR] [--sensors lidar,radar]
//              [--lateral-offset-m X] [--no-motion-distortion] [--no-doppler]
//              [--lidar alpha-prime|hdl32] [--radar cir304|cts350x]
//              [--gt-error] [--calib-error] [--time-offset-ms MS] [--far-scene] [--mixed-pixels]
//              [--traffic] [--cross-streets] [--beam-divergence] [--lidar-dropouts]
//              [--foliage-echoes] [--realism]
//              [--threads N]
// Writes one simulated Boreas sequence folder DIR/<boreas-YYYY-MM-DD-HH-MM>.
#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "apps/cli_args.h"
#include "apps/progress_printer.h"
#include "sensors/sequence/write_sequence.h"
#include "sim/route/route.h"
#include "sim/sequence/read_ahead_sequence.h"
#include "sim/sequence/simulated_sequence.h"
#include "sim/weather/weather.h"

namespace whiteout::apps {

namespace {

// --realism's radar clock offset: the Navtech streams over Ethernet with its clock set by
// NTP, which on a vehicle LAN keeps clocks within about 1 ms of each other.
constexpr double kRealismTimeOffsetMs = 1.0;

// A repeat drive keeps the frames within this distance of the teach drive (a lane or two).
constexpr double kFollowMaxOffsetM = 5.0;

namespace fs = std::filesystem;

// The synthetic route: about 1.1 km of streets with two right-angle turns and a bend.
sim::SyntheticRouteConfig SyntheticStreets(const boreas::Calibration& calib, double offset_m) {
  sim::SyntheticRouteConfig c;
  c.waypoints_en = {{0, 0},     {150, 0},   {220, 10},  {250, 60},  {250, 250},
                    {230, 300}, {150, 320}, {0, 320},   {-40, 300}};
  c.cruise_speed_mps = 10.0;
  c.accel_mps2 = 1.5;
  c.lateral_offset_m = offset_m;
  c.calibration = calib;
  return c;
}

// The calibration folder: --calib, else beside the ground truth (../shared/data layout),
// else ../shared/data/boreas-calib from the working directory.
fs::path DefaultCalib(const std::string& route) {
  if (route != "synthetic") {
    const fs::path beside = fs::path(route).lexically_normal().parent_path().parent_path() / "boreas-calib";
    if (fs::exists(beside / "T_radar_lidar.txt")) return beside;
  }
  return fs::path("../shared/data/boreas-calib");
}

}  // namespace

int RunSimCommand(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"route", true, true, "ground-truth folder of a real drive (applanix/*_poses.csv) or 'synthetic'"},
      {"out", true, true, "output root; the sequence is written to OUT/<sequence name>"},
      {"start-m", true, false, "window start along the path, metres (default 0)"},
      {"length-m", true, false, "window length, metres (default 200)"},
      {"weather", true, false, "clear | snow:<mm/h> | rain:<mm/h> | fog:<alpha 1/m> (default clear)"},
      {"block-lidar", true, false, "<from_deg>:<width_deg> lidar window blockage (default none)"},
      {"season", true, false, "summer | winter (default summer)"},
      {"seed", true, false, "sensor noise seed (default 1)"},
      {"world-seed", true, false, "layout seed of the surroundings (default 1)"},
      {"change-seed", true, false, "0: same layout; else parked cars moved etc. (default 0)"},
      {"calib", true, false, "folder with T_applanix_lidar.txt and T_radar_lidar.txt"},
      {"sensors", true, false, "lidar,radar | lidar | radar (default lidar,radar)"},
      {"lateral-offset-m", true, false, "synthetic route only: drive this far right of the path"},
      {"follow", true, false, "a repeat: the ground-truth folder of the teach drive; the world is "
                              "built along its --start-m/--length-m window and --route keeps the "
                              "frames that follow it"},
      {"lidar", true, false, "alpha-prime (Boreas, default) | hdl32 (RADIATE's Velodyne HDL-32E)"},
      {"radar", true, false, "cir304 (Boreas, default) | cts350x (RADIATE's Navtech CTS350-X)"},
      {"no-motion-distortion", false, false, "ablation: render each frame from its stamp pose"},
      {"no-doppler", false, false, "ablation: no Doppler range shift in the radar"},
      {"gt-error", false, false, "write poses with a post-processed GNSS/INS error (POS LV 220: "
                                 "2 cm per horizontal axis, 30 s correlation); render from the truth"},
      {"calib-error", false, false, "write extrinsics with the Boreas calibration's error "
                                    "(0.05 deg, 1 cm per axis); render with the true ones"},
      {"time-offset-ms", true, false, "the radar renders this late relative to its stamps (default 0)"},
      {"far-scene", false, false, "the city out to the radar's 200 m range: blocks behind the "
                                  "first row, streets continued past the window, distributed "
                                  "radar returns"},
      {"mixed-pixels", false, false, "lidar echoes straddling a depth edge closer than the pulse "
                                     "merge at an intermediate range"},
      {"traffic", false, false, "cars both ways in the travel lanes, pedestrians and cyclists on the "
                                "sidewalks, seen at each ray's time (radar with their Doppler); "
                                "parked cars drawn per drive from --seed"},
      {"beam-divergence", false, false, "lidar echoes on surfaces at grazing incidence spread in "
                                        "range with the beam's footprint (3.0 x 1.5 mrad)"},
      {"lidar-dropouts", false, false, "dark and wet surfaces (wet road in rain or snow, car paint) "
                                       "lose their specular share and drop below the lidar's "
                                       "detection threshold at grazing incidence"},
      {"foliage-echoes", false, false, "lidar beams entering a tree crown are stopped by a leaf "
                                       "anywhere inside it (Beer-Lambert, leaf area index 2) "
                                       "instead of at its outline"},
      {"cross-streets", false, false, "local cross streets every 180-460 m: gaps in the buildings "
                                      "and trees, their pavement out to the scene's edge; with "
                                      "--traffic, cars crossing at a two-way stop"},
      {"realism", false, false, "all realism effects on: --gt-error --calib-error --far-scene "
                                "--mixed-pixels --traffic --cross-streets --beam-divergence "
                                "--lidar-dropouts --foliage-echoes --time-offset-ms 1 (an "
                                "explicit --time-offset-ms wins)"},
      {"threads", true, false, "frames rendered at once while others are written (default: one "
                               "per core); the output is the same bytes for any count"},
  };
  auto args = CliArgs::Parse(argc, argv, specs);
  if (!args.ok()) {
    fmt::print(stderr, "sim: {}\n{}", args.error().message, CliArgs::Usage("sim", specs));
    return 2;
  }
  if (args->help_requested()) {
    fmt::print("{}", CliArgs::Usage("sim", specs));
    return 0;
  }
  auto fail = [](const std::string& msg, int code) {
    fmt::print(stderr, "sim: {}\n", msg);
    return code;
  };

  const std::string route_arg = *args->Get("route");
  auto start_m = args->GetDouble("start-m", 0.0);
  if (!start_m) return fail(start_m.error().message, 2);
  auto length_m = args->GetDouble("length-m", 200.0);
  if (!length_m) return fail(length_m.error().message, 2);
  if (*start_m < 0) return fail("--start-m must be >= 0, not " + fmt::format("{}", *start_m), 2);
  if (*length_m <= 0) return fail("--length-m must be > 0, not " + fmt::format("{}", *length_m), 2);
  auto offset_m = args->GetDouble("lateral-offset-m", 0.0);
  if (!offset_m) return fail(offset_m.error().message, 2);
  if (args->Has("follow") && route_arg == "synthetic")
    return fail("--follow needs a real drive as --route", 2);
  if (args->Has("lateral-offset-m") && route_arg != "synthetic")
    return fail("--lateral-offset-m applies to --route synthetic only", 2);

  sim::SimulationOptions options;
  auto weather = sim::ParseWeather(args->GetOr("weather", "clear"));
  if (!weather) return fail("--weather: " + weather.error().message, 2);
  options.weather = *weather;
  if (auto b = args->Get("block-lidar")) {
    auto sector = sim::ParseBlockedSector(*b);
    if (!sector) return fail("--block-lidar: " + sector.error().message, 2);
    options.weather.blocked_from_deg = sector->from_deg;
    options.weather.blocked_width_deg = sector->width_deg;
  }
  const std::string season = args->GetOr("season", "summer");
  if (season == "summer") options.season = sim::Season::kSummer;
  else if (season == "winter") options.season = sim::Season::kWinter;
  else return fail("--season must be summer or winter, not '" + season + "'", 2);
  for (auto [name, dst] : {std::pair{"seed", &options.seed}, std::pair{"world-seed", &options.world_seed},
                           std::pair{"change-seed", &options.change_seed}}) {
    auto v = args->GetInt(name, name == std::string("change-seed") ? 0 : 1);
    if (!v) return fail(v.error().message, 2);
    if (*v < 0) return fail(fmt::format("--{} must be >= 0, not {}", name, *v), 2);
    *dst = uint64_t(*v);
  }
  const std::string lidar_model = args->GetOr("lidar", "alpha-prime");
  if (lidar_model == "hdl32") options.lidar = sim::Hdl32eConfig();
  else if (lidar_model != "alpha-prime")
    return fail("--lidar must be alpha-prime or hdl32, not '" + lidar_model + "'", 2);
  const std::string radar_model = args->GetOr("radar", "cir304");
  if (radar_model == "cts350x") options.radar = sim::RadarConfig::RadiateCts350x();
  else if (radar_model != "cir304")
    return fail("--radar must be cir304 or cts350x, not '" + radar_model + "'", 2);
  const bool realism = args->Has("realism");
  options.lidar.mixed_pixels = realism || args->Has("mixed-pixels");
  options.lidar.beam_divergence = realism || args->Has("beam-divergence");
  options.lidar.dark_wet_dropouts = realism || args->Has("lidar-dropouts");
  options.lidar.foliage_echoes = realism || args->Has("foliage-echoes");
  options.motion_distortion = !args->Has("no-motion-distortion");
  if (args->Has("no-doppler")) options.radar.doppler_beta_s = 0.0;
  options.ground_truth_error = realism || args->Has("gt-error");
  options.calibration_error = realism || args->Has("calib-error");
  options.far_scene = realism || args->Has("far-scene");
  options.traffic = realism || args->Has("traffic");
  options.cross_streets = realism || args->Has("cross-streets");
  auto offset_ms = args->GetDouble("time-offset-ms", realism ? kRealismTimeOffsetMs : 0.0);
  if (!offset_ms) return fail(offset_ms.error().message, 2);
  if (std::abs(*offset_ms) > 1000)
    return fail(fmt::format("--time-offset-ms must be within +-1000, not {}", *offset_ms), 2);
  options.radar_time_offset_us = int64_t(std::llround(*offset_ms * 1000.0));
  auto threads = args->GetInt("threads", 0);
  if (!threads) return fail(threads.error().message, 2);
  if (*threads < 0 || *threads > 256)
    return fail(fmt::format("--threads must be in [0, 256] (0: one per core), not {}", *threads), 2);
  const std::string which = args->GetOr("sensors", "lidar,radar");
  if (which == "lidar,radar" || which == "radar,lidar") {
  } else if (which == "lidar") {
    options.with_radar = false;
  } else if (which == "radar") {
    options.with_lidar = false;
  } else {
    return fail("--sensors must be lidar,radar | lidar | radar, not '" + which + "'", 2);
  }

  const fs::path calib_dir = args->Has("calib") ? fs::path(*args->Get("calib")) : DefaultCalib(route_arg);
  Result<sim::Route> route = Error{""};
  if (route_arg == "synthetic") {
    auto calib = sim::LoadBoreasCalibration(calib_dir);
    if (!calib) return fail(calib.error().message + " (give --calib DIR)", 1);
    auto full = sim::MakeSyntheticRoute(SyntheticStreets(*calib, *offset_m));
    if (!full) return fail(full.error().message, 1);
    route = sim::CropRoute(*full, *start_m, *length_m);
  } else {
    if (!fs::is_directory(route_arg))
      return fail("--route: '" + route_arg + "' is neither a folder nor 'synthetic'", 2);
    if (auto follow = args->Get("follow")) {
      auto teach = sim::LoadBoreasRoute(*follow, calib_dir, *start_m, *length_m);
      if (!teach) return fail("--follow: " + teach.error().message, 1);
      auto whole = sim::LoadBoreasRoute(route_arg, calib_dir, 0.0, 1e9);
      if (!whole) return fail(whole.error().message, 1);
      // Along the teach's frames, so that the repeat starts at the map's first vertex.
      route = sim::CropRouteAlong(*whole, sim::LidarFramePath(*teach), kFollowMaxOffsetM);
      options.world_centerline_enu = teach->centerline_enu;
    } else {
      route = sim::LoadBoreasRoute(route_arg, calib_dir, *start_m, *length_m);
    }
  }
  if (!route) return fail(route.error().message, 1);

  const fs::path out_root = *args->Get("out");
  const std::string name = route->name;
  const fs::path out_dir = out_root / name;
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_empty(out_dir, ec))
    return fail(out_dir.string() + " already exists and is not empty", 1);
  fs::create_directories(out_root, ec);
  if (ec) return fail("cannot create " + out_root.string() + ": " + ec.message(), 1);

  fmt::print(stderr, "sim: {} from {:.0f} m, {:.0f} m: {} lidar + {} radar frames, {}, {}\n",
             route_arg == "synthetic" ? "synthetic route" : name, *start_m, *length_m,
             options.with_lidar ? route->lidar_times_us.size() : 0,
             options.with_radar ? route->radar_times_us.size() : 0, sim::Describe(options.weather),
             season);
  auto seq = sim::SimulatedSequence::Create(std::move(*route), options);
  if (!seq) return fail(seq.error().message, 1);
  if (options.cross_streets) {
    // The world's road starts before the window with --far-scene: its arc length at the
    // window's first point (the local origin) is the window's --start-m.
    const sim::World& world = (*seq)->world();
    const double s0 = world.RoadArcLength(Eigen::Vector2d::Zero(), 20.0).value_or(0.0);
    std::string where;
    for (double s : world.cross_street_s_m()) where += fmt::format(" {:.0f}", *start_m + s - s0);
    const size_t n = world.cross_street_s_m().size();
    if (n == 0) fmt::print(stderr, "sim: no cross street (the road bends or is too short)\n");
    else fmt::print(stderr, "sim: {} cross street{}, at about{} m of the path\n", n, n == 1 ? "" : "s", where);
  }
  ProgressPrinter progress("sim");
  // Frames are rendered ahead on every core while the previous ones are written.
  const sim::ReadAheadSequence ahead(**seq, int(*threads));
  const Status written = sensors::WriteSequence(
      ahead, out_dir, [&](size_t done, size_t total) { progress.Update(done, total); });
  progress.Finish();
  if (!written) return fail(written.error().message, 1);
  fmt::print("{}\n", out_dir.string());
  return 0;
}

}  // namespace whiteout::apps
