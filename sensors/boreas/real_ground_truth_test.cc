// Acceptance test on the real Boreas ground truth of two Glen Shields drives
// (/work/shared/data/boreas-gt): every pose file reads, the route is about 8 km, and the
// CSV velocities agree with finite differences of the CSV positions.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "sensors/boreas/pose_csv.h"
#include "tests/support/shared_data.h"

namespace whiteout::boreas {
namespace {

namespace fs = std::filesystem;

const char* const kDrives[] = {"boreas-2021-08-05-13-34", "boreas-2021-09-02-11-42"};

std::vector<PoseRecord> Load(const std::string& drive, const std::string& sensor) {
  const fs::path path =
      testing::SharedDataPath("boreas-gt/" + drive + "/applanix/" + sensor + "_poses.csv");
  auto poses = ReadPoseCsv(path);
  if (!poses.ok()) FAIL(poses.error().message);
  return std::move(poses).value();
}

double PathLength(const std::vector<PoseRecord>& poses) {
  double length_m = 0;
  for (size_t i = 1; i < poses.size(); ++i) {
    length_m += (poses[i].T_enu_sensor.Translation() - poses[i - 1].T_enu_sensor.Translation()).norm();
  }
  return length_m;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(q * (v.size() - 1))];
}

struct SpeedAgreement {
  double median_speed_diff_mps;   // | |dp/dt| - |v_csv| |
  double p95_speed_diff_mps;
  double median_vector_diff_mps;  // |dp/dt - v_csv|
  double max_speed_mps;
};

// Central differences of positions over time against the CSV's ENU velocity.
SpeedAgreement CompareSpeeds(const std::vector<PoseRecord>& poses) {
  std::vector<double> speed_diff, vector_diff;
  double max_speed = 0;
  for (size_t i = 1; i + 1 < poses.size(); ++i) {
    const double dt_s = (poses[i + 1].t_us - poses[i - 1].t_us) * 1e-6;
    const Eigen::Vector3d v_fd =
        (poses[i + 1].T_enu_sensor.Translation() - poses[i - 1].T_enu_sensor.Translation()) / dt_s;
    speed_diff.push_back(std::abs(v_fd.norm() - poses[i].velocity_enu.norm()));
    vector_diff.push_back((v_fd - poses[i].velocity_enu).norm());
    max_speed = std::max(max_speed, poses[i].velocity_enu.norm());
  }
  return {Median(speed_diff), Percentile(speed_diff, 0.95), Median(vector_diff), max_speed};
}

struct Expected {
  const char* drive;
  size_t lidar_rows, radar_rows, camera_rows;  // data rows of each CSV (wc -l minus header)
};
const Expected kExpected[] = {{"boreas-2021-08-05-13-34", 10790, 4477, 11192},
                              {"boreas-2021-09-02-11-42", 9967, 4134, 10293}};

TEST_CASE("real ground truth: all three pose files of both drives read, ns file converted") {
  for (const Expected& e : kExpected) {
    CAPTURE(e.drive);
    const auto lidar = Load(e.drive, "lidar");
    const auto radar = Load(e.drive, "radar");  // 2021-08-05: nanoseconds
    const auto camera = Load(e.drive, "camera");
    CHECK(lidar.size() == e.lidar_rows);
    CHECK(radar.size() == e.radar_rows);
    CHECK(camera.size() == e.camera_rows);
    // Rates: the radar spins at 4 Hz; lidar and camera run near 10 Hz. A nanosecond file
    // left unconverted would come out at 0.004 Hz.
    auto rate_hz = [](const std::vector<PoseRecord>& p) {
      return (p.size() - 1) / ((p.back().t_us - p.front().t_us) * 1e-6);
    };
    CHECK(rate_hz(radar) == doctest::Approx(4.0).epsilon(0.01));
    CHECK(rate_hz(lidar) > 9.0);
    CHECK(rate_hz(lidar) < 10.5);
    CHECK(rate_hz(camera) == doctest::Approx(10.0).epsilon(0.01));
    // The three sensors record the same drive: same start and end within half a second.
    CHECK(std::abs(radar.front().t_us - lidar.front().t_us) < 500000);
    CHECK(std::abs(camera.front().t_us - lidar.front().t_us) < 500000);
    CHECK(std::abs(radar.back().t_us - lidar.back().t_us) < 500000);
    // Radar frame: z down (roll near pi); lidar: roll near 0.
    CHECK(std::abs(std::abs(radar[0].roll_rad) - M_PI) < 0.1);
    CHECK(std::abs(lidar[0].roll_rad) < 0.1);
  }
  // First radar row of 2021-08-05 is 1628184886551599081 ns.
  CHECK(Load("boreas-2021-08-05-13-34", "radar")[0].t_us == 1628184886551599);
}

TEST_CASE("real ground truth: lidar path about 8 km, CSV velocities match finite differences") {
  for (const char* drive : kDrives) {
    CAPTURE(drive);
    const auto lidar = Load(drive, "lidar");
    const double lidar_path_m = PathLength(lidar);
    MESSAGE(std::string(drive) << " lidar path " << lidar_path_m << " m");
    // Measured 7940.5 m (2021-08-05) and 7962.1 m (2021-09-02).
    CHECK(lidar_path_m > 7800.0);
    CHECK(lidar_path_m < 8100.0);
    for (const char* sensor : {"lidar", "radar", "camera"}) {
      CAPTURE(sensor);
      const auto poses = Load(drive, sensor);
      // Every sensor's trajectory covers the same road (lever arms are < 1 m).
      CHECK(std::abs(PathLength(poses) - lidar_path_m) < 10.0);
      const SpeedAgreement s = CompareSpeeds(poses);
      MESSAGE(std::string(drive) << " " << std::string(sensor) << ": median | |dp/dt|-|v| | " << s.median_speed_diff_mps
                    << " m/s, p95 " << s.p95_speed_diff_mps << ", median |dp/dt - v| "
                    << s.median_vector_diff_mps << ", max speed " << s.max_speed_mps);
      // Measured medians 0.003-0.010 m/s, p95 0.023-0.054 m/s, vector medians 0.040-0.056.
      CHECK(s.median_speed_diff_mps < 0.03);
      CHECK(s.p95_speed_diff_mps < 0.15);
      CHECK(s.median_vector_diff_mps < 0.15);
      CHECK(s.max_speed_mps > 15.0);  // the drive reaches ~20 m/s: velocities are not zero
      CHECK(s.max_speed_mps < 25.0);
    }
  }
}

TEST_CASE("real ground truth: write then read back is exact (ns file comes back in us)") {
  const char* tmp = std::getenv("TEST_TMPDIR");
  const fs::path dir = fs::path(tmp ? tmp : "/tmp") / "real_gt_roundtrip";
  fs::create_directories(dir);
  for (const char* sensor : {"lidar", "radar"}) {
    CAPTURE(sensor);
    const auto poses = Load("boreas-2021-08-05-13-34", sensor);
    const fs::path out = dir / (std::string(sensor) + "_poses.csv");
    REQUIRE(WritePoseCsv(poses, out).ok());
    const auto back = ReadPoseCsv(out);
    REQUIRE(back.ok());
    REQUIRE(back->size() == poses.size());
    size_t mismatches = 0;
    for (size_t i = 0; i < poses.size(); ++i) {
      const PoseRecord &a = poses[i], &b = (*back)[i];
      mismatches += !(a.t_us == b.t_us && a.T_enu_sensor.Matrix() == b.T_enu_sensor.Matrix() &&
                      a.velocity_enu == b.velocity_enu &&
                      a.angular_velocity_sensor == b.angular_velocity_sensor &&
                      a.roll_rad == b.roll_rad && a.pitch_rad == b.pitch_rad &&
                      a.yaw_rad == b.yaw_rad);
    }
    CHECK(mismatches == 0);
  }
}

}  // namespace
}  // namespace whiteout::boreas
