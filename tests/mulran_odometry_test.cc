// End to end on the MulRan layout: a simulated window of the real 2021-08-05 drive
// re-encoded as a MulRan sequence folder (sensor_data/radar/polar/<t_ns>.png as bare range
// x azimuth images, sensor_data/Ouster/<t_ns>.bin as KITTI-style float32 x y z intensity
// stamped at the sweep's start, global_pose.csv of the base frame, calib/T_base_*.txt),
// then opened by OpenSequence and run through the odometry exactly as `whiteout odometry`
// does: lidar and radar must follow the written ground truth.
#include <doctest/doctest.h>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "apps/runner/odometry_runner.h"
#include "sensors/boreas/calib_file.h"
#include "sensors/model/sensors_yaml.h"
#include "sensors/mulran/mulran_polar_png.h"
#include "sensors/sequence/open_sequence.h"
#include "tests/support/simulated_window.h"
#include "tests/support/test_dir.h"

namespace whiteout {
namespace {

namespace fs = std::filesystem;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Writes `seq` in MulRan's layout; the simulator's CIR304-H bins (not MulRan's CIR204-H)
// are declared in sensors.yaml, as a user would for a radar other than the default.
void WriteMulranFolder(const sensors::Sequence& seq, const fs::path& dir) {
  const auto& calib = seq.Calibration();
  const geometry::SE3 T_base_lidar = boreas::ApplanixFromVehicleFrame().Inverse() * calib.T_applanix_lidar;
  const geometry::SE3 T_base_radar = T_base_lidar * calib.T_radar_lidar.Inverse();
  REQUIRE(boreas::WriteTransform(T_base_lidar, dir / "calib/T_base_lidar.txt").ok());
  REQUIRE(boreas::WriteTransform(T_base_radar, dir / "calib/T_base_radar.txt").ok());
  std::map<int64_t, geometry::SE3> base_poses;  // ns -> T_world_base
  sensors::RadarModel radar_model;
  const auto radar_gt = seq.GroundTruth(sensors::Sensor::kRadar);
  for (size_t i = 0; i < seq.FrameTimes(sensors::Sensor::kRadar).size(); ++i) {
    auto scan = seq.Radar(i);
    REQUIRE_MESSAGE(scan.ok(), scan.error().message);
    const int64_t ns = scan->stamp_us * 1000;
    REQUIRE(mulran::WriteMulranPolarPng(*scan, dir / "sensor_data/radar/polar" / (std::to_string(ns) + ".png")).ok());
    radar_model.resolution_m = scan->resolution_m;
    radar_model.range_offset_m = scan->range_offset_m;
    radar_model.num_bins = scan->num_bins;
    radar_model.num_azimuths = scan->num_azimuths();
    base_poses[ns] = radar_gt[i].T_enu_sensor * T_base_radar.Inverse();
  }
  const auto lidar_gt = seq.GroundTruth(sensors::Sensor::kLidar);
  for (size_t i = 0; i < lidar_gt.size(); ++i)
    base_poses[lidar_gt[i].t_us * 1000] = lidar_gt[i].T_enu_sensor * T_base_lidar.Inverse();
  fs::create_directories(dir / "sensor_data/Ouster");
  // The first sweep starts before the first pose: left out, so that the poses span the frames.
  for (size_t i = 1; i < seq.FrameTimes(sensors::Sensor::kLidar).size(); ++i) {
    auto scan = seq.Lidar(i);
    REQUIRE_MESSAGE(scan.ok(), scan.error().message);
    auto points = scan->points;
    std::stable_sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
    std::vector<float> xyzi;
    for (const auto& p : points) xyzi.insert(xyzi.end(), {p.x, p.y, p.z, p.intensity});
    // MulRan stamps an Ouster sweep at its first column.
    const int64_t ns = (scan->stamp_us + std::llround(double(points.front().t) * 1e6)) * 1000;
    std::ofstream(dir / "sensor_data/Ouster" / (std::to_string(ns) + ".bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(xyzi.data()), std::streamsize(xyzi.size() * 4));
  }
  std::ofstream gt(dir / "global_pose.csv");
  for (const auto& [ns, T] : base_poses) {
    const Eigen::Matrix4d m = T.Matrix();
    gt << ns;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) gt << fmt::format(",{:.9f}", m(r, c));
    gt << "\n";
  }
  sensors::SensorModels models;
  radar_model.name = "Navtech CIR304-H (simulated)";
  models.radar = radar_model;
  std::ofstream(dir / "sensors.yaml") << sensors::SensorsYamlText(models);
}

struct Motion {
  double distance_m = 0, heading_deg = 0;
};

// First to last frame of the sensor: estimated and true, in the sensor's own frame.
std::pair<Motion, Motion> EstimatedAndTrue(const sensors::Sequence& seq, const runner::OdometryRun& run,
                                           sensors::Sensor sensor) {
  const auto gt = seq.GroundTruth(sensor);
  REQUIRE(gt.size() == run.frames.size());
  const geometry::SE3 T_0N_est = run.T_rs.Inverse() * run.frames.front().T_r0 *
                                 run.frames.back().T_r0.Inverse() * run.T_rs;
  const geometry::SE3 T_0N_gt = gt.front().T_enu_sensor.Inverse() * gt.back().T_enu_sensor;
  auto motion = [](const geometry::SE3& T) {
    return Motion{T.Translation().head<2>().norm(), T.Rotation().Log().norm() * kRadToDeg};
  };
  return {motion(T_0N_est), motion(T_0N_gt)};
}

TEST_CASE("odometry runs unchanged on a MulRan folder (simulated scans in MulRan's layout)") {
  const fs::path dir = testing::FreshTestDir("mulran_e2e") / "Sim01";
  const auto sim = testing::SimulatedWindow(600.0, 40.0);
  WriteMulranFolder(*sim, dir);
  auto opened = sensors::OpenSequenceDescribed(dir);
  REQUIRE_MESSAGE(opened.ok(), opened.error().message);
  REQUIRE(opened->layout == sensors::DatasetLayout::kMulran);
  CHECK(opened->warnings.empty());
  const sensors::Sequence& seq = *opened->sequence;
  for (auto [sensor, name] : {std::pair{sensors::Sensor::kLidar, "lidar"}, std::pair{sensors::Sensor::kRadar, "radar"}}) {
    auto config = sensor == sensors::Sensor::kLidar ? runner::OdometryRunConfig::Lidar()
                                                    : runner::OdometryRunConfig::Radar();
    auto run = runner::RunOdometry(seq, config);
    REQUIRE_MESSAGE(run.ok(), run.error().message);
    const auto [est, truth] = EstimatedAndTrue(seq, *run, sensor);
    fmt::print("MulRan layout, {}: {} frames, {} failed; {:.2f} m (true {:.2f}), heading change "
               "{:.2f} deg (true {:.2f})\n",
               name, run->frames.size(), run->num_failed, est.distance_m, truth.distance_m,
               est.heading_deg, truth.heading_deg);
    CHECK(run->num_failed == 0);
    CHECK(truth.distance_m > 30.0);
    CHECK(std::abs(est.distance_m - truth.distance_m) < 0.03 * truth.distance_m);
    CHECK(std::abs(est.heading_deg - truth.heading_deg) < 1.0);
    if (sensor == sensors::Sensor::kRadar) {
      // The same scans read from the simulator directly (per-azimuth times and encoders
      // as rendered): MulRan's layout, with evenly spaced azimuths and times from the file
      // stamp, must give the same odometry; the error above is the radar's own start-up.
      auto direct = runner::RunOdometry(*sim, config);
      REQUIRE(direct.ok());
      const auto [direct_est, direct_truth] = EstimatedAndTrue(*sim, *direct, sensor);
      fmt::print("  the same radar scans read from the simulator: {:.2f} m, {:.2f} deg\n",
                 direct_est.distance_m, direct_est.heading_deg);
      CHECK(std::abs(est.distance_m - direct_est.distance_m) < 0.01 * truth.distance_m);
      CHECK(std::abs(est.heading_deg - direct_est.heading_deg) < 0.3);
    }
  }
}

}  // namespace
}  // namespace whiteout
