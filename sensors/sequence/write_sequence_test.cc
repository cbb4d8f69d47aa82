#include "sensors/sequence/write_sequence.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <cstring>
#include <random>

#include "sensors/boreas/pose_csv.h"
#include "sensors/sequence/boreas_folder.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_dir.h"

#include "tests/support/dead_process.h"

namespace whiteout::sensors {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const char* name) { return testing::FreshTestDir(name); }

using testing::Contains;

// A sequence held in memory, as the simulator would serve one.
class MemorySequence : public Sequence {
 public:
  std::string name = "boreas-2021-10-05-15-00";
  boreas::Calibration calib;
  std::vector<boreas::LidarScan> lidar;
  std::vector<boreas::RadarScan> radar;
  std::vector<int64_t> lidar_times, radar_times;
  std::vector<boreas::PoseRecord> lidar_gt, radar_gt;
  int fail_lidar_index = -1;

  std::string Name() const override { return name; }
  const boreas::Calibration& Calibration() const override { return calib; }
  std::span<const int64_t> FrameTimes(Sensor s) const override {
    return s == Sensor::kLidar ? lidar_times : radar_times;
  }
  Result<boreas::LidarScan> Lidar(size_t i) const override {
    if (int(i) == fail_lidar_index) return Error{"memory: lidar frame " + std::to_string(i) + " failed"};
    return lidar.at(i);
  }
  Result<boreas::RadarScan> Radar(size_t i) const override { return radar.at(i); }
  std::span<const boreas::PoseRecord> GroundTruth(Sensor s) const override {
    return s == Sensor::kLidar ? lidar_gt : radar_gt;
  }
};

MemorySequence MakeSequence() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-50.f, 50.f);
  std::uniform_int_distribution<int> byte(0, 255);
  MemorySequence seq;
  seq.calib.T_applanix_lidar =
      geometry::SE3(geometry::SO3::RotZ(0.7505), Eigen::Vector3d(0.0249, -0.0134, 0.316));
  seq.calib.T_radar_lidar =
      geometry::SE3(geometry::SO3::RotX(M_PI) * geometry::SO3::RotZ(0.0393), Eigen::Vector3d(0, 0, 0.21));
  seq.calib.has_radar_lidar = true;
  const int64_t t0 = 1633446000000000;  // after the radar upgrade
  for (int k = 0; k < 3; ++k) {
    boreas::LidarScan scan;
    scan.stamp_us = t0 + 100000 * k;
    for (int i = 0; i < 200; ++i) scan.points.push_back({u(rng), u(rng), u(rng), 0.3f, float(i % 128), u(rng) * 1e-3f});
    seq.lidar_times.push_back(scan.stamp_us);
    seq.lidar.push_back(scan);
    seq.lidar_gt.push_back(boreas::PoseRecordFromTransform(
        scan.stamp_us,
        geometry::SE3(geometry::SO3::RotZ(0.1 * k), Eigen::Vector3d(623000.0 + k * 1.0 / 3.0, 4848000.0, 150.0)),
        Eigen::Vector3d(3.3333333333333335, 0.1, 0), Eigen::Vector3d(0, 0, 0.1)));
  }
  for (int k = 0; k < 2; ++k) {
    boreas::RadarScan scan;
    scan.num_bins = 64;
    for (int a = 0; a < 400; ++a) {
      scan.azimuth_times_us.push_back(t0 + 250000 * k + 625 * a);
      scan.encoder.push_back(boreas::RadarEncoderFromAzimuth(a * 0.9 * M_PI / 180));
      scan.valid.push_back(255);
      for (int b = 0; b < 64; ++b) scan.power.push_back(uint8_t(byte(rng)));
    }
    scan.stamp_us = scan.azimuth_times_us[199];
    seq.radar_times.push_back(scan.stamp_us);
    seq.radar.push_back(scan);
    seq.radar_gt.push_back(boreas::PoseRecordFromTransform(
        scan.stamp_us, geometry::SE3(geometry::SO3::RotX(M_PI), Eigen::Vector3d(623000.0, 4848000.0, 150.2)),
        Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(0, 0, -0.1)));
  }
  return seq;
}

void CheckPosesEqual(std::span<const boreas::PoseRecord> a, std::span<const boreas::PoseRecord> b) {
  REQUIRE(a.size() == b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].t_us == b[i].t_us);
    CHECK(a[i].T_enu_sensor.Matrix() == b[i].T_enu_sensor.Matrix());
    CHECK(a[i].velocity_enu == b[i].velocity_enu);
    CHECK(a[i].angular_velocity_sensor == b[i].angular_velocity_sensor);
  }
}

TEST_CASE("an in-memory sequence written then read back is equal") {
  const fs::path root = TempDir("write_roundtrip");
  const MemorySequence seq = MakeSequence();
  std::vector<std::pair<size_t, size_t>> calls;
  const fs::path out = root / "out" / seq.Name();
  const Status s = WriteSequence(seq, out, [&](size_t done, size_t total) { calls.push_back({done, total}); });
  if (!s.ok()) FAIL(s.error().message);
  REQUIRE(calls.size() == 5);
  CHECK(calls.front() == std::pair<size_t, size_t>{1, 5});
  CHECK(calls.back() == std::pair<size_t, size_t>{5, 5});
  // Nothing but the sequence itself is left in the parent folder.
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(root / "out")) {
    CHECK(e.path().filename() == seq.Name());
    ++entries;
  }
  CHECK(entries == 1);
  CHECK(fs::exists(out / "calib/T_radar_lidar.txt"));
  CHECK(fs::exists(out / "applanix/lidar_poses.csv"));
  CHECK(fs::exists(out / "radar/" / (std::to_string(seq.radar_times[1]) + ".png")));

  const auto back = BoreasFolder::Open(out);
  if (!back.ok()) FAIL(back.error().message);
  const Sequence& r = **back;
  CHECK(r.Name() == seq.Name());
  CHECK(r.Calibration().has_radar_lidar);
  CHECK((r.Calibration().T_applanix_lidar.Matrix() - seq.calib.T_applanix_lidar.Matrix()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((r.Calibration().T_radar_lidar.Matrix() - seq.calib.T_radar_lidar.Matrix()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(std::vector<int64_t>(r.FrameTimes(Sensor::kLidar).begin(), r.FrameTimes(Sensor::kLidar).end()) == seq.lidar_times);
  CHECK(std::vector<int64_t>(r.FrameTimes(Sensor::kRadar).begin(), r.FrameTimes(Sensor::kRadar).end()) == seq.radar_times);
  CheckPosesEqual(r.GroundTruth(Sensor::kLidar), seq.lidar_gt);
  CheckPosesEqual(r.GroundTruth(Sensor::kRadar), seq.radar_gt);
  for (size_t i = 0; i < seq.lidar.size(); ++i) {
    const auto scan = r.Lidar(i);
    REQUIRE(scan.ok());
    CHECK(scan->stamp_us == seq.lidar[i].stamp_us);
    REQUIRE(scan->points.size() == seq.lidar[i].points.size());
    CHECK(std::memcmp(scan->points.data(), seq.lidar[i].points.data(),
                      scan->points.size() * sizeof(boreas::LidarPoint)) == 0);
  }
  for (size_t i = 0; i < seq.radar.size(); ++i) {
    const auto scan = r.Radar(i);
    REQUIRE(scan.ok());
    CHECK(scan->stamp_us == seq.radar[i].stamp_us);
    CHECK(scan->num_bins == seq.radar[i].num_bins);
    CHECK(scan->azimuth_times_us == seq.radar[i].azimuth_times_us);
    CHECK(scan->encoder == seq.radar[i].encoder);
    CHECK(scan->valid == seq.radar[i].valid);
    CHECK(scan->power == seq.radar[i].power);
    // The folder declares the model it was written with (sensors.yaml), so the bin
    // size survives the round trip instead of being re-derived from the date.
    CHECK(scan->resolution_m == seq.radar[i].resolution_m);
    CHECK(Contains((*back)->RadarModel().source, "sensors.yaml"));
  }
  // The lidar is declared with as many rings as the highest laser id written (127), so a
  // laser id no ring of it has is refused on reading.
  CHECK((*back)->LidarModel().num_rings == 128);

  // A second write to the same place is refused and changes nothing.
  const Status again = WriteSequence(seq, out);
  REQUIRE_FALSE(again.ok());
  CHECK(Contains(again.error().message, "already exists and is not empty"));
}

TEST_CASE("the next write removes the partial folders of killed writes") {
  const fs::path root = TempDir("write_stale_partial");
  const fs::path stale = root / (".seq.partial." + std::to_string(testing::DeadProcessId()));
  fs::create_directories(stale / "lidar");
  std::ofstream(stale / "lidar" / "1.bin") << "half a scan";
  REQUIRE(WriteSequence(MakeSequence(), root / "other").ok());
  CHECK_FALSE(fs::exists(stale));
  CHECK(fs::is_directory(root / "other" / "lidar"));
}

TEST_CASE("a failing frame leaves nothing behind") {
  const fs::path root = TempDir("write_failure");
  MemorySequence seq = MakeSequence();
  seq.fail_lidar_index = 2;
  const Status s = WriteSequence(seq, root / "seq");
  REQUIRE_FALSE(s.ok());
  CHECK(Contains(s.error().message, "memory: lidar frame 2 failed"));
  CHECK(fs::is_empty(root));

  // Ground truth that is not one row per frame is refused before anything is written.
  seq = MakeSequence();
  seq.lidar_gt.pop_back();
  const Status gt = WriteSequence(seq, root / "seq");
  REQUIRE_FALSE(gt.ok());
  CHECK(Contains(gt.error().message, "lidar_poses.csv: no pose within 5 us of frame"));
  CHECK(fs::is_empty(root));
}

TEST_CASE("a real ground-truth-only folder is rewritten exactly (ns radar file now in us)") {
  const auto real = BoreasFolder::Open(testing::SharedDataPath("boreas-gt/boreas-2021-08-05-13-34"));
  REQUIRE(real.ok());
  const fs::path out = TempDir("write_real") / "boreas-2021-08-05-13-34";
  REQUIRE(WriteSequence(**real, out).ok());
  const auto back = BoreasFolder::Open(out);
  if (!back.ok()) FAIL(back.error().message);
  CheckPosesEqual((*back)->GroundTruth(Sensor::kLidar), (*real)->GroundTruth(Sensor::kLidar));
  CheckPosesEqual((*back)->GroundTruth(Sensor::kRadar), (*real)->GroundTruth(Sensor::kRadar));
  CHECK((*back)->Calibration().T_applanix_lidar.Translation() ==
        (*real)->Calibration().T_applanix_lidar.Translation());
}

}  // namespace
}  // namespace whiteout::sensors
