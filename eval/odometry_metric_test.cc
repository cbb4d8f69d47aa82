#include "eval/odometry_metric.h"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

namespace whiteout::eval {
namespace {

using geometry::SE3;
using geometry::SO3;
using geometry::Vector6d;

// T_vi of a vehicle at position p with attitude C_iv (the devkit's inverse of T_iv).
SE3 PoseVi(const SO3& C_iv, const Eigen::Vector3d& p) { return SE3(C_iv, p).Inverse(); }

// n frames, 1 m apart along the fixed y axis, level.
std::vector<SE3> StraightLine(size_t n) {
  std::vector<SE3> T;
  for (size_t k = 0; k < n; ++k) T.push_back(PoseVi(SO3(), Eigen::Vector3d(0, double(k), 0)));
  return T;
}

TEST_CASE("distances accumulate along positions of inv(T_vi), whatever the attitude") {
  std::vector<SE3> T = {PoseVi(SO3::RotZ(0.3), {1, 2, 3}), PoseVi(SO3::RotX(-1.0), {4, 6, 3}),
                        PoseVi(SO3::RotY(2.0), {4, 6, 15})};
  const auto d = TrajectoryDistances_m(T);
  REQUIRE(d.size() == 3);
  CHECK(d[0] == 0.0);
  CHECK(d[1] == doctest::Approx(5.0));
  CHECK(d[2] == doctest::Approx(17.0));
}

TEST_CASE("a segment ends at the first frame strictly beyond its length") {
  const std::vector<double> d = {0, 50, 100, 100.5, 160};
  CHECK(LastFrameFromSegmentLength(d, 0, 100) == 3);  // 100 is not > 100
  CHECK(LastFrameFromSegmentLength(d, 1, 100) == 4);
  CHECK(LastFrameFromSegmentLength(d, 2, 100) == -1);
}

TEST_CASE("segments start every 10 frames in SE(3) and every 4 in SE(2)") {
  // 112 frames 1 m apart: a 100 m segment from frame f ends at f + 101 <= 111.
  const auto T = StraightLine(112);
  const auto s3 = ComputeSegmentErrors(T, T, OdometryDim::kSE3);
  REQUIRE(s3.size() == 2);
  CHECK(s3[0].first_frame == 0);
  CHECK(s3[0].last_frame == 101);
  CHECK(s3[1].first_frame == 10);
  CHECK(s3[1].last_frame == 111);
  const auto s2 = ComputeSegmentErrors(T, T, OdometryDim::kSE2);
  REQUIRE(s2.size() == 3);
  CHECK(s2[2].first_frame == 8);
  CHECK(s2[2].last_frame == 109);
  for (const auto& s : s2) CHECK(s.length_m == 100.0);

  // 1000 frames: length L has starts 0, 10, .. <= 998 - L, i.e. floor((998 - L) / 10) + 1.
  const auto T_long = StraightLine(1000);
  const auto r = EvaluateOdometry(T_long, T_long, OdometryDim::kSE3);
  REQUIRE(r.ok());
  const std::array<size_t, 8> expected = {90, 80, 70, 60, 50, 40, 30, 20};
  CHECK(r->segments_by_length == expected);
  CHECK(r->num_segments == 440);
}

TEST_CASE("a prediction equal to the ground truth has zero error") {
  std::vector<SE3> T;
  for (int k = 0; k < 400; ++k) {
    const double yaw = 0.004 * k;
    T.push_back(PoseVi(SO3::RotZ(yaw) * SO3::RotX(0.01 * std::sin(0.1 * k)),
                       {50 * std::cos(yaw), 50 * std::sin(yaw) + 0.5 * k, 0.1 * k}));
  }
  for (const auto dim : {OdometryDim::kSE3, OdometryDim::kSE2}) {
    const auto r = EvaluateOdometry(T, T, dim);
    REQUIRE(r.ok());
    CHECK(r->num_segments > 0);
    CHECK(r->t_err_percent < 1e-9);
    CHECK(r->r_err_deg_per_m < 1e-5);  // arccos near 1 resolves ~1e-8 rad only
  }
}

TEST_CASE("translation scaled by 1.01 along a straight line gives 1% drift per metre driven") {
  // Both 100 m segments actually span 101 m (the first frame beyond 100 m), so
  // |E| = 0.01 * 101 m and t_err = 1.01 / 100 = 1.01 %.
  const auto gt = StraightLine(112);
  std::vector<SE3> pred;
  for (size_t k = 0; k < gt.size(); ++k)
    pred.push_back(PoseVi(SO3(), Eigen::Vector3d(0, 1.01 * double(k), 0)));
  for (const auto dim : {OdometryDim::kSE3, OdometryDim::kSE2}) {
    const auto r = EvaluateOdometry(gt, pred, dim);
    REQUIRE(r.ok());
    CHECK(r->t_err_percent == doctest::Approx(1.01).epsilon(1e-9));
    CHECK(r->r_err_deg_per_m < 1e-5);
  }
}

TEST_CASE("a constant yaw-rate error gives its angle per metre") {
  // Heading error grows by 1e-4 rad a frame (1 m): a 100 m segment spans 101 frames,
  // so the angle of E is 0.0101 rad and r_err = 1.01e-4 rad/m = 0.578687 deg/100 m.
  const auto gt = StraightLine(112);
  std::vector<SE3> pred;
  for (size_t k = 0; k < gt.size(); ++k)
    pred.push_back(PoseVi(SO3::RotZ(1e-4 * double(k)), Eigen::Vector3d(0, double(k), 0)));
  const double expected_deg_per_100m = 100.0 * 1.01e-4 * 180.0 / std::numbers::pi;
  for (const auto dim : {OdometryDim::kSE3, OdometryDim::kSE2}) {
    const auto r = EvaluateOdometry(gt, pred, dim);
    REQUIRE(r.ok());
    CHECK(r->r_err_deg_per_100m() == doctest::Approx(expected_deg_per_100m).epsilon(1e-6));
  }
}

TEST_CASE("SE(2) ignores vertical drift and roll/pitch rotation errors") {
  // A 3 % climb whose predicted height is 50 % too large. Frames are sqrt(1 + 0.03^2) =
  // 1.00045 m apart, so a 100 m segment ends 100 frames on (100.045 m), and E is a pure
  // z shift of 0.5 * 0.03 * 100 m = 1.5 m: t_err = 1.5 % in SE(3), 0 in SE(2).
  std::vector<SE3> gt, pred_z, pred_roll;
  for (int k = 0; k < 112; ++k) {
    gt.push_back(PoseVi(SO3(), Eigen::Vector3d(0, k, 0.03 * k)));
    pred_z.push_back(PoseVi(SO3(), Eigen::Vector3d(0, k, 0.045 * k)));
    pred_roll.push_back(PoseVi(SO3::RotY(2e-4 * k), Eigen::Vector3d(0, k, 0.03 * k)));
  }
  const auto z3 = EvaluateOdometry(gt, pred_z, OdometryDim::kSE3);
  const auto z2 = EvaluateOdometry(gt, pred_z, OdometryDim::kSE2);
  REQUIRE(z3.ok());
  REQUIRE(z2.ok());
  CHECK(z3->t_err_percent == doctest::Approx(1.5).epsilon(1e-9));
  CHECK(z2->t_err_percent < 1e-12);
  CHECK(z2->r_err_deg_per_m < 1e-6);

  // A roll error (about y, the Applanix forward axis) growing 2e-4 rad a frame:
  // 0.02 rad per 100-frame segment, 2e-4 rad/m in SE(3); none in SE(2).
  const auto r3 = EvaluateOdometry(gt, pred_roll, OdometryDim::kSE3);
  const auto r2 = EvaluateOdometry(gt, pred_roll, OdometryDim::kSE2);
  REQUIRE(r3.ok());
  REQUIRE(r2.ok());
  CHECK(r3->r_err_deg_per_m == doctest::Approx(2e-4 * 180 / std::numbers::pi).epsilon(1e-6));
  CHECK(r2->r_err_deg_per_m < 1e-5);
}

TEST_CASE("the SE(2) error transform keeps x, y and yaw of Log(E) only") {
  Vector6d xi;
  xi << 0.3, -0.2, 0.5, 0.01, -0.02, 0.0;
  const SE3 E_true = SE3::Exp(xi);
  // Build gt/pred so that E equals E_true: pred_last = inv(E) gt_last, firsts identical.
  const SE3 first = SE3::Exp((Vector6d() << 1, 2, 3, 0.1, 0.2, 0.3).finished());
  const SE3 gt_last = SE3::Exp((Vector6d() << -5, 7, 1, -0.2, 0.1, 0.9).finished());
  const SE3 pred_last = E_true.Inverse() * gt_last;
  const SE3 E3 = SegmentErrorTransform(first, gt_last, first, pred_last, OdometryDim::kSE3);
  CHECK((E3.Matrix() - E_true.Matrix()).cwiseAbs().maxCoeff() < 1e-12);
  const SE3 E2 = SegmentErrorTransform(first, gt_last, first, pred_last, OdometryDim::kSE2);
  CHECK(E2.Translation().x() == doctest::Approx(0.3));
  CHECK(E2.Translation().y() == doctest::Approx(-0.2));
  CHECK(std::abs(E2.Translation().z()) < 1e-12);
  CHECK((E2.Rotation().Matrix() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
}

TEST_CASE("a path shorter than 100 m or mismatched sizes are errors") {
  const auto T = StraightLine(100);
  const auto r = EvaluateOdometry(T, T, OdometryDim::kSE3);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().message.find("shorter than 100 m") != std::string::npos);
  const auto T2 = StraightLine(150);
  const auto m = EvaluateOdometry(T2, T, OdometryDim::kSE3);
  REQUIRE_FALSE(m.ok());
  CHECK(m.error().message == "150 ground-truth poses but 100 predicted poses");
}

}  // namespace
}  // namespace whiteout::eval
