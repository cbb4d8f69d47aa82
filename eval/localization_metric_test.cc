#include "eval/localization_metric.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/pose_csv.h"
#include "tests/support/shared_data.h"

namespace whiteout::eval {
namespace {

using geometry::SE3;
using geometry::SO3;
using geometry::Vector6d;
namespace fs = std::filesystem;

SE3 Translation(double x, double y, double z) { return SE3(SO3(), Eigen::Vector3d(x, y, z)); }

TEST_CASE("the error is moved to the applanix frame: x lateral, y longitudinal") {
  // A sensor frame turned 90 deg from the applanix frame: a 0.1 m error along sensor x
  // is an applanix y (longitudinal) error.
  const SE3 T_applanix_s(SO3::RotZ(std::numbers::pi / 2), Eigen::Vector3d(0.5, -0.2, 1.0));
  const SE3 T_gt = SE3::Exp((Vector6d() << 3, -1, 0.2, 0.01, 0.02, 0.4).finished());
  const SE3 T_pred = Translation(0.1, 0, 0) * T_gt;
  const auto e = LocalizationError(T_pred, T_gt, T_applanix_s);
  CHECK(e[0] == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(e[1] == doctest::Approx(0.1));
  CHECK(std::abs(e[2]) < 1e-12);
  for (int k = 3; k < 6; ++k) CHECK(std::abs(e[k]) < 1e-9);

  // A 0.5 deg heading error (about applanix z) reads as 0.5 deg of yaw, none of roll/pitch.
  const SE3 R(SO3::RotZ(0.5 * std::numbers::pi / 180), Eigen::Vector3d::Zero());
  const auto h = LocalizationError(T_applanix_s.Inverse() * R * T_applanix_s * T_gt, T_gt,
                                   T_applanix_s);
  CHECK(std::abs(h[5]) == doctest::Approx(0.5));
  CHECK(std::abs(h[3]) < 1e-9);
  CHECK(std::abs(h[4]) < 1e-9);
}

TEST_CASE("RMSE per component and consistency sqrt(mean(xi^T Sigma^-1 xi) / 6)") {
  // Two live frames against one map vertex, identity extrinsic; lateral errors +0.03 and
  // -0.04 m: RMSE sqrt((0.03^2 + 0.04^2) / 2) = 0.0353553. With information 1/0.03^2 and
  // 1/0.04^2 on x, each xi^T Sigma^-1 xi is 1: consistency sqrt(1 / 6) = 0.408248.
  const std::vector<EnuPose> ref = {{100, SE3::Exp((Vector6d() << 5, 6, 7, 0, 0, 1).finished())}};
  const std::vector<EnuPose> test = {
      {200, SE3::Exp((Vector6d() << 8, 6, 7, 0, 0, 1.1).finished())},
      {300, SE3::Exp((Vector6d() << 11, 6, 7, 0, 0, 1.2).finished())}};
  std::vector<LocalizationEstimate> est;
  for (size_t j = 0; j < 2; ++j) {
    const SE3 gt = ref[0].T_enu_sensor.Inverse() * test[j].T_enu_sensor;
    const double err = j == 0 ? 0.03 : -0.04;
    geometry::Matrix6d info = geometry::Matrix6d::Identity();
    info(0, 0) = 1.0 / (err * err);
    for (int k = 1; k < 6; ++k) info(k, k) = 1e6;  // other components are exact
    est.push_back({test[j].t_us, 100, Translation(err, 0, 0) * gt, info});
  }
  const auto r = EvaluateLocalizationSequence(est, test, ref, SE3());
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  CHECK(r->rmse[0] == doctest::Approx(0.0353553).epsilon(1e-5));
  for (int k = 1; k < 6; ++k) CHECK(r->rmse[k] < 1e-9);
  REQUIRE(r->consistency.has_value());
  CHECK(*r->consistency == doctest::Approx(std::sqrt(1.0 / 6.0)).epsilon(1e-6));

  est[1].t_ref_us = 101;
  const auto bad = EvaluateLocalizationSequence(est, test, ref, SE3());
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message ==
        "estimate 2: t_ref 101 is not a ground-truth stamp of the map sequence");
}

// Real drives: 2021-08-05 is the map, 2021-09-02 the repeat. Every 20th live frame is
// matched to the nearest map frame by position, and the prediction carries a known
// applanix-frame error Exp(delta): lateral 0.05 m, longitudinal -0.1 m, heading about
// 0.2 deg. The RMSEs must come out as exactly those magnitudes.
struct RealCase {
  fs::path root;
  std::vector<LocalizationEstimate> estimates;
};

RealCase MakeRealCase(const std::string& sensor, bool se2) {
  const fs::path gt = testing::SharedDataPath("boreas-gt");
  const char* tmp = std::getenv("TEST_TMPDIR");
  const fs::path root = fs::path(tmp ? tmp : "/tmp") / ("loc_" + sensor);
  fs::remove_all(root);
  const std::string seqs[] = {"boreas-2021-08-05-13-34", "boreas-2021-09-02-11-42"};
  for (const auto& s : seqs) {
    fs::create_directories(root / s / "applanix");
    fs::create_directories(root / s / "calib");
    fs::copy_file(gt / s / "applanix" / (sensor + "_poses.csv"),
                  root / s / "applanix" / (sensor + "_poses.csv"));
    fs::copy_file(gt / s / "calib" / "T_applanix_lidar.txt", root / s / "calib" / "T_applanix_lidar.txt");
    fs::copy_file(testing::SharedDataPath("boreas-calib/T_radar_lidar.txt"),
                  root / s / "calib" / "T_radar_lidar.txt");
  }
  auto ref_rec = boreas::ReadPoseCsv(root / seqs[0] / "applanix" / (sensor + "_poses.csv"));
  auto test_rec = boreas::ReadPoseCsv(root / seqs[1] / "applanix" / (sensor + "_poses.csv"));
  auto calib = boreas::ReadCalibration(root / seqs[1]);
  REQUIRE(ref_rec.ok());
  REQUIRE(test_rec.ok());
  REQUIRE(calib.ok());
  const auto ref = LocalizationGroundTruth(*ref_rec, se2);
  const auto test = LocalizationGroundTruth(*test_rec, se2);
  const SE3 T_as = sensor == "radar" ? calib->T_applanix_lidar * calib->T_radar_lidar.Inverse()
                                     : calib->T_applanix_lidar;
  const SE3 delta = SE3::Exp((Vector6d() << 0.05, -0.1, 0, 0, 0, 0.2 * std::numbers::pi / 180)
                                 .finished());
  RealCase out{root, {}};
  for (size_t j = 0; j < test.size(); j += 20) {
    const Eigen::Vector3d p = test[j].T_enu_sensor.Translation();
    size_t best = 0;
    double best_d = 1e18;
    for (size_t i = 0; i < ref.size(); ++i) {
      const double d = (ref[i].T_enu_sensor.Translation() - p).head<2>().squaredNorm();
      if (d < best_d) best_d = d, best = i;
    }
    const SE3 gt_s1_s2 = ref[best].T_enu_sensor.Inverse() * test[j].T_enu_sensor;
    out.estimates.push_back(
        {test[j].t_us, ref[best].t_us, T_as.Inverse() * delta * T_as * gt_s1_s2, std::nullopt});
  }
  REQUIRE(WriteLocalizationFile(root / "pred" / (seqs[1] + ".txt"), out.estimates).ok());
  return out;
}

void CheckKnownError(const LocalizationBenchmarkResult& r) {
  REQUIRE(r.sequences.size() == 1);
  // Exp(delta) with a rotation about z: translation J(phi) rho, with phi = 0.2 deg.
  const double phi = 0.2 * std::numbers::pi / 180;
  const double x = (std::sin(phi) * 0.05 - (1 - std::cos(phi)) * -0.1) / phi;
  const double y = ((1 - std::cos(phi)) * 0.05 + std::sin(phi) * -0.1) / phi;
  CHECK(r.rmse[0] == doctest::Approx(std::abs(x)).epsilon(1e-6));
  CHECK(r.rmse[1] == doctest::Approx(std::abs(y)).epsilon(1e-6));
  CHECK(r.rmse[2] < 1e-6);
  CHECK(r.rmse[3] < 1e-6);
  CHECK(r.rmse[4] < 1e-6);
  CHECK(r.rmse[5] == doctest::Approx(0.2).epsilon(1e-6));
  CHECK_FALSE(r.consistency.has_value());
}

TEST_CASE("real drives, lidar map and lidar repeat (SE(3)): a known error reads back") {
  const RealCase c = MakeRealCase("lidar", false);
  LocalizationOptions o;
  o.ref_sequence = "boreas-2021-08-05-13-34";
  const auto r = EvaluateLocalizationFolder(c.root / "pred", c.root, o);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  CHECK(r->sequences[0].num_estimates == c.estimates.size());
  CHECK(r->sequences[0].num_test_frames == 9967);
  CheckKnownError(*r);
}

TEST_CASE("real drives, radar to radar (SE(2)): the radar extrinsic moves the error") {
  const RealCase c = MakeRealCase("radar", true);
  LocalizationOptions o;
  o.ref_sequence = "boreas-2021-08-05-13-34";
  o.ref_sensor = o.test_sensor = LocalizationSensor::kRadar;
  o.se2 = false;
  const auto refused = EvaluateLocalizationFolder(c.root / "pred", c.root, o);
  REQUIRE_FALSE(refused.ok());
  CHECK(refused.error().message == "radar localization is evaluated in SE(2)");
  o.se2 = true;
  const auto r = EvaluateLocalizationFolder(c.root / "pred", c.root, o);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  CheckKnownError(*r);
}

}  // namespace
}  // namespace whiteout::eval
