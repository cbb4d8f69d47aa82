#include "eval/odometry_benchmark.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "eval/odometry_file.h"
#include "eval/odometry_ground_truth.h"
#include "tests/support/shared_data.h"

namespace whiteout::eval {
namespace {

using geometry::SE3;
namespace fs = std::filesystem;

constexpr char kDrive[] = "boreas-2021-09-02-11-42";
constexpr char kOtherDrive[] = "boreas-2021-08-05-13-34";

fs::path FreshDir(const std::string& name) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  const fs::path dir = fs::path(tmp ? tmp : "/tmp") / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<StampedPose> GroundTruth(const std::string& drive, OdometryDim dim) {
  auto gt = LoadOdometryGroundTruth(testing::SharedDataPath("boreas-gt/" + drive), dim);
  if (!gt.ok()) FAIL(gt.error().message);
  return std::move(gt->poses);
}

std::vector<double> Distances(const std::vector<StampedPose>& poses) {
  std::vector<SE3> T;
  for (const auto& p : poses) T.push_back(p.T_vi);
  return TrajectoryDistances_m(T);
}

double MaxStep(const std::vector<double>& d) {
  double m = 0;
  for (size_t i = 1; i < d.size(); ++i) m = std::max(m, d[i] - d[i - 1]);
  return m;
}

TEST_CASE("real ground truth: vertical drift of 1 % of the distance driven reads 1 % (SE(3))") {
  // Predicted positions rise by 0.01 * (path length so far) in the fixed frame, attitude
  // exact. Then E = [I, C_l^T (0, 0, 0.01 (d_l - d_f))]: each segment's error is
  // 0.01 (d_l - d_f) / L, and d_l - d_f exceeds L by less than one frame step, so the
  // sequence figure lies in (1 %, 1 % * (1 + max_step / 100 m)] with no rotation error.
  const auto gt = GroundTruth(kDrive, OdometryDim::kSE3);
  const auto d = Distances(gt);
  std::vector<StampedPose> pred;
  for (size_t k = 0; k < gt.size(); ++k) {
    SE3 T_iv = gt[k].T_vi.Inverse();
    T_iv = SE3(T_iv.Rotation(), T_iv.Translation() + Eigen::Vector3d(0, 0, 0.01 * d[k]));
    pred.push_back({gt[k].t_us, T_iv.Inverse()});
  }
  const fs::path dir = FreshDir("pred_z");
  REQUIRE(WriteOdometryFile(dir / (std::string(kDrive) + ".txt"), pred).ok());
  const auto r = EvaluateOdometryFolder(dir, testing::SharedDataPath("boreas-gt"),
                                        OdometryDim::kSE3);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  REQUIRE(r->sequences.size() == 1);
  const auto& s = r->sequences[0];
  MESSAGE("t_err ", s.error.t_err_percent, " % r_err ", s.error.r_err_deg_per_100m(),
          " deg/100m, segments ", s.error.num_segments, " path ", s.path_length_m,
          " max step ", MaxStep(d));
  CHECK(s.sequence == kDrive);
  CHECK(s.num_frames == 9966);
  CHECK(s.num_interpolated == 0);
  CHECK(s.error.t_err_percent > 1.0);
  CHECK(s.error.t_err_percent <= 1.0 * (1.0 + MaxStep(d) / 100.0));
  CHECK(s.error.r_err_deg_per_100m() < 1e-4);
  CHECK(r->t_err_percent == s.error.t_err_percent);

  // Segment by segment: t_err is exactly 0.01 (d_l - d_f) / L.
  std::vector<SE3> T_gt, T_pred;
  for (size_t k = 0; k < gt.size(); ++k) {
    T_gt.push_back(gt[k].T_vi);
    T_pred.push_back(pred[k].T_vi);
  }
  const auto segments = ComputeSegmentErrors(T_gt, T_pred, OdometryDim::kSE3);
  REQUIRE(segments.size() == s.error.num_segments);
  double worst = 0;
  for (const auto& seg : segments) {
    const double expected = 0.01 * (d[seg.last_frame] - d[seg.first_frame]) / seg.length_m;
    worst = std::max(worst, std::abs(seg.t_err - expected) / expected);
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("real radar ground truth: a yaw drift of 1e-4 rad per metre reads 0.573 deg/100 m") {
  // The predicted heading turns an extra 1e-4 rad for every metre driven, about the
  // radar's z axis; all SE(2) relative rotations are about that axis, so E's angle is
  // 1e-4 (d_l - d_f) and the figure lies in (0.5730, 0.5730 (1 + max_step / 100 m)].
  // (Its t_err is large and not checked: each pose's translation is seen through the
  // whole accumulated heading error, not just the segment's.)
  const auto gt = GroundTruth(kOtherDrive, OdometryDim::kSE2);
  const auto d = Distances(gt);
  std::vector<StampedPose> pred;
  for (size_t k = 0; k < gt.size(); ++k)
    pred.push_back({gt[k].t_us, SE3(geometry::SO3::RotZ(-1e-4 * d[k]), Eigen::Vector3d::Zero()) *
                                    gt[k].T_vi});
  const auto r = EvaluateOdometrySequence(gt, pred, OdometryDim::kSE2);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  const double drift_deg_per_100m = 100.0 * 1e-4 * 180.0 / std::numbers::pi;  // 0.572958
  MESSAGE("r_err ", r->error.r_err_deg_per_100m(), " t_err ", r->error.t_err_percent,
          " segments ", r->error.num_segments, " max step ", MaxStep(d));
  CHECK(r->error.r_err_deg_per_100m() > drift_deg_per_100m);
  CHECK(r->error.r_err_deg_per_100m() <= drift_deg_per_100m * (1.0 + MaxStep(d) / 100.0));
  // Segments start every 4 radar frames.
  CHECK(r->num_frames == 4477);
}

TEST_CASE("predictions at half the ground-truth rate are interpolated to its stamps") {
  // Only the even lidar frames are predicted (exactly); the odd stamps are WNOA-
  // interpolated at 5 Hz, which should leave a drift far below the paper's lidar
  // 0.54 % / 0.16 deg/100 m.
  const auto gt = GroundTruth(kDrive, OdometryDim::kSE3);
  std::vector<StampedPose> pred;
  for (size_t k = 0; k < gt.size(); k += 2) pred.push_back(gt[k]);
  const auto r = EvaluateOdometrySequence(gt, pred, OdometryDim::kSE3);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  MESSAGE("interpolated: t_err ", r->error.t_err_percent, " % r_err ",
          r->error.r_err_deg_per_100m(), " deg/100m");
  CHECK(r->num_interpolated == gt.size() / 2);
  CHECK(r->num_predictions == (gt.size() + 1) / 2);
  CHECK(r->error.t_err_percent < 0.005);  // measured 0.0002 %
  CHECK(r->error.r_err_deg_per_100m() < 0.02);  // measured 0.0124
}

TEST_CASE("benchmark = mean over sequences; file name suffixes are ignored") {
  const fs::path dir = FreshDir("pred_two");
  const auto gt_a = GroundTruth(kOtherDrive, OdometryDim::kSE3);
  REQUIRE(WriteOdometryFile(dir / (std::string(kOtherDrive) + "_exact.txt"), gt_a).ok());
  // Second drive: positions scaled by 1.02 about the first pose (rotation exact).
  const auto gt_b = GroundTruth(kDrive, OdometryDim::kSE3);
  const Eigen::Vector3d p0 = gt_b[0].T_vi.Inverse().Translation();
  std::vector<StampedPose> pred_b;
  for (const auto& g : gt_b) {
    const SE3 T_iv = g.T_vi.Inverse();
    pred_b.push_back(
        {g.t_us, SE3(T_iv.Rotation(), p0 + 1.02 * (T_iv.Translation() - p0)).Inverse()});
  }
  REQUIRE(WriteOdometryFile(dir / (std::string(kDrive) + ".txt"), pred_b).ok());
  const auto r = EvaluateOdometryFolder(dir, testing::SharedDataPath("boreas-gt"),
                                        OdometryDim::kSE3);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  REQUIRE(r->sequences.size() == 2);
  CHECK(r->sequences[0].sequence == kOtherDrive);  // sorted by file name
  CHECK(r->sequences[0].error.t_err_percent < 1e-6);
  CHECK(r->sequences[1].sequence == kDrive);
  // Scaling positions gives E = [I, 0.02 C_l^T (p_l - p_f)]: 2 % of the chord, at most
  // 2 % of the path (plus the last step's overshoot).
  const double t_b = r->sequences[1].error.t_err_percent;
  MESSAGE("scaled drive t_err ", t_b);
  CHECK(t_b > 1.0);
  CHECK(t_b <= 2.0 * 1.03);
  CHECK(r->t_err_percent == doctest::Approx(0.5 * (r->sequences[0].error.t_err_percent + t_b)));
  CHECK(r->r_err_deg_per_m ==
        doctest::Approx(0.5 * (r->sequences[0].error.r_err_deg_per_m +
                               r->sequences[1].error.r_err_deg_per_m)));
}

TEST_CASE("a partial run can be evaluated on the ground truth it spans") {
  // Predictions (exact, plus 1 % vertical drift of the distance) for frames 2000..5999
  // only: refused as a benchmark, evaluated on those 4000 frames when cropping.
  const auto gt = GroundTruth(kDrive, OdometryDim::kSE3);
  const auto d = Distances(gt);
  std::vector<StampedPose> pred;
  for (size_t k = 2000; k < 6000; ++k) {
    const SE3 T_iv = gt[k].T_vi.Inverse();
    pred.push_back({gt[k].t_us, SE3(T_iv.Rotation(), T_iv.Translation() +
                                                         Eigen::Vector3d(0, 0, 0.01 * d[k]))
                                    .Inverse()});
  }
  CHECK_FALSE(EvaluateOdometrySequence(gt, pred, OdometryDim::kSE3).ok());
  OdometryEvalOptions crop;
  crop.crop_to_predictions = true;
  const auto r = EvaluateOdometrySequence(gt, pred, OdometryDim::kSE3, crop);
  REQUIRE_MESSAGE(r.ok(), r.error().message);
  CHECK(r->cropped_to_predictions);
  CHECK(r->num_frames == 4000);
  CHECK(r->num_interpolated == 0);
  CHECK(r->path_length_m == doctest::Approx(d[5999] - d[2000]).epsilon(1e-9));
  CHECK(r->error.t_err_percent > 1.0);
  CHECK(r->error.t_err_percent <= 1.0 * (1.0 + MaxStep(d) / 100.0));
}

TEST_CASE("benchmark errors name the prediction file") {
  const auto gt = GroundTruth(kDrive, OdometryDim::kSE3);
  // Predictions that stop 10 s before the ground truth ends.
  std::vector<StampedPose> pred(gt.begin(), gt.end() - 100);
  const fs::path dir = FreshDir("pred_short");
  const fs::path file = dir / (std::string(kDrive) + ".txt");
  REQUIRE(WriteOdometryFile(file, pred).ok());
  const auto r = EvaluateOdometryFolder(dir, testing::SharedDataPath("boreas-gt"),
                                        OdometryDim::kSE3);
  REQUIRE_FALSE(r.ok());
  INFO(r.error().message);
  CHECK(r.error().message.find(file.string() + ": predictions at ground-truth times: time ") == 0);
  CHECK(r.error().message.find("outside the poses") != std::string::npos);

  const fs::path unknown = FreshDir("pred_unknown");
  REQUIRE(WriteOdometryFile(unknown / "boreas-1999-01-01-00-00.txt", pred).ok());
  const auto u = EvaluateOdometryFolder(unknown, testing::SharedDataPath("boreas-gt"),
                                        OdometryDim::kSE3);
  REQUIRE_FALSE(u.ok());
  CHECK(u.error().message.find("boreas-1999-01-01-00-00: no such sequence folder") !=
        std::string::npos);

  const auto empty = EvaluateOdometryFolder(FreshDir("pred_empty"),
                                            testing::SharedDataPath("boreas-gt"),
                                            OdometryDim::kSE3);
  REQUIRE_FALSE(empty.ok());
  CHECK(empty.error().message.find("no <sequence>.txt prediction files") != std::string::npos);
}

}  // namespace
}  // namespace whiteout::eval
