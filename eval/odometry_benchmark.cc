#include "eval/odometry_benchmark.h"

#include <algorithm>
#include <system_error>

#include "eval/odometry_file.h"
#include "eval/odometry_ground_truth.h"
#include "eval/trajectory_interpolation.h"

namespace whiteout::eval {

namespace fs = std::filesystem;

Result<SequenceOdometryResult> EvaluateOdometrySequence(std::span<const StampedPose> gt,
                                                        std::span<const StampedPose> pred,
                                                        OdometryDim dim,
                                                        const OdometryEvalOptions& options) {
  SequenceOdometryResult r;
  if (options.crop_to_predictions && !pred.empty()) {
    const auto before = [](const StampedPose& p, int64_t t) { return p.t_us < t; };
    const auto after = [](int64_t t, const StampedPose& p) { return t < p.t_us; };
    const auto lo = std::lower_bound(gt.begin(), gt.end(), pred.front().t_us, before);
    const auto hi = std::upper_bound(gt.begin(), gt.end(), pred.back().t_us, after);
    r.cropped_to_predictions = lo != gt.begin() || hi != gt.end();
    gt = gt.subspan(static_cast<size_t>(lo - gt.begin()), static_cast<size_t>(hi - lo));
  }
  if (gt.empty()) return Error{"no ground-truth poses"};
  r.num_frames = gt.size();
  r.num_predictions = pred.size();
  std::vector<int64_t> times;
  std::vector<geometry::SE3> T_gt;
  times.reserve(gt.size());
  T_gt.reserve(gt.size());
  const auto before = [](const StampedPose& p, int64_t t) { return p.t_us < t; };
  for (const auto& g : gt) {
    times.push_back(g.t_us);
    T_gt.push_back(g.T_vi);
    const auto it = std::lower_bound(pred.begin(), pred.end(), g.t_us, before);
    if (it == pred.end() || it->t_us != g.t_us) ++r.num_interpolated;
  }
  InterpolationOptions interpolation;
  interpolation.max_extrapolation_s = options.max_extrapolation_s;
  auto T_pred = InterpolatePoses(pred, times, interpolation);
  if (!T_pred.ok()) return Error{"predictions at ground-truth times: " + T_pred.error().message};
  const auto dist = TrajectoryDistances_m(T_gt);
  r.path_length_m = dist.back();
  auto error = EvaluateOdometry(T_gt, *T_pred, dim);
  if (!error.ok()) return error.error();
  r.error = *error;
  return r;
}

std::string SequenceNameOfPredictionFile(const fs::path& file) {
  const std::string stem = file.stem().string();
  return stem.substr(0, stem.find('_'));
}

Result<OdometryBenchmarkResult> EvaluateOdometryFolder(const fs::path& pred_dir,
                                                       const fs::path& gt_root, OdometryDim dim,
                                                       const OdometryEvalOptions& options) {
  std::error_code ec;
  if (!fs::is_directory(pred_dir, ec)) return Error{pred_dir.string() + ": no such folder"};
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(pred_dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".txt") files.push_back(entry.path());
  }
  if (ec) return Error{pred_dir.string() + ": cannot list: " + ec.message()};
  if (files.empty()) return Error{pred_dir.string() + ": no <sequence>.txt prediction files"};
  std::sort(files.begin(), files.end());

  OdometryBenchmarkResult out;
  out.dim = dim;
  for (const auto& file : files) {
    const std::string name = SequenceNameOfPredictionFile(file);
    auto gt = LoadOdometryGroundTruth(gt_root / name, dim);
    if (!gt.ok()) return Error{file.string() + ": ground truth: " + gt.error().message};
    auto pred = ReadOdometryFile(file);
    if (!pred.ok()) return pred.error();
    auto r = EvaluateOdometrySequence(gt->poses, *pred, dim, options);
    if (!r.ok()) return Error{file.string() + ": " + r.error().message};
    r->sequence = name;
    r->cropped_to_camera = gt->cropped_to_camera;
    out.t_err_percent += r->error.t_err_percent;
    out.r_err_deg_per_m += r->error.r_err_deg_per_m;
    out.sequences.push_back(std::move(*r));
  }
  out.t_err_percent /= static_cast<double>(out.sequences.size());
  out.r_err_deg_per_m /= static_cast<double>(out.sequences.size());
  return out;
}

}  // namespace whiteout::eval
