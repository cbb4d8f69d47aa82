#include "eval/report/odometry_section.h"

#include <algorithm>

#include "eval/odometry_benchmark.h"
#include "eval/odometry_file.h"
#include "eval/odometry_ground_truth.h"
#include "eval/report/internal/json_writer.h"
#include "eval/report/run_log.h"

namespace whiteout::eval::report {
namespace {

namespace fs = std::filesystem;

// Positions of every frame in the first frame's coordinates: T_v0_i inv(T_vk_i).
void WritePath(const std::vector<StampedPose>& poses, JsonWriter* w) {
  w->BeginArray();
  if (!poses.empty()) {
    for (const auto& p : poses) {
      const Eigen::Vector3d t = (poses.front().T_vi * p.T_vi.Inverse()).Translation();
      w->Number(t.x(), 5).Number(t.y(), 5);
    }
  }
  w->EndArray();
}

// Ground truth from the first prediction's stamp to the last one's.
std::vector<StampedPose> CropToSpan(const std::vector<StampedPose>& gt, int64_t first_us,
                                    int64_t last_us) {
  std::vector<StampedPose> out;
  for (const auto& p : gt)
    if (p.t_us >= first_us && p.t_us <= last_us) out.push_back(p);
  return out;
}

Status WriteSensor(const ResultsFolder& folder, const std::string& sensor, JsonWriter* w) {
  const fs::path dir = folder.OdometryDir(sensor);
  const OdometryDim dim = sensor == "radar" ? OdometryDim::kSE2 : OdometryDim::kSE3;
  const auto files = FilesEndingWith(dir, ".txt");
  if (files.empty()) return Error{dir.string() + ": no <sequence>.txt odometry predictions"};
  auto bench = EvaluateOdometryFolder(dir, folder.gt_root, dim);
  if (!bench.ok()) return bench.error();
  JsonWriter s;
  s.BeginArray();
  for (const auto& file : files) {
    const std::string seq = SequenceNameOfPredictionFile(file);
    auto pred = ReadOdometryFile(file);
    if (!pred.ok()) return pred.error();
    auto gt = LoadOdometryGroundTruth(folder.gt_root / seq, dim);
    if (!gt.ok()) return gt.error();
    s.BeginObject().Key("name").String(seq).Key("gt");
    WritePath(CropToSpan(gt->poses, pred->front().t_us, pred->back().t_us), &s);
    s.Key("pred");
    WritePath(*pred, &s);
    s.EndObject();
  }
  s.EndArray();

  w->Key("dim").Int(dim == OdometryDim::kSE2 ? 2 : 3);
  w->Key("t_err_percent").Number(bench->t_err_percent);
  w->Key("r_err_deg_per_100m").Number(bench->r_err_deg_per_100m());
  w->Key("by_length").BeginArray();
  // Segment means per length, averaged over sequences that have that length.
  for (size_t i = 0; i < kSegmentLengths_m.size(); ++i) {
    double t = 0, r = 0;
    size_t n = 0, segments = 0;
    for (const auto& seq : bench->sequences) {
      if (seq.error.segments_by_length[i] == 0) continue;
      t += seq.error.t_err_percent_by_length[i];
      r += 100.0 * seq.error.r_err_deg_per_m_by_length[i];
      segments += seq.error.segments_by_length[i];
      ++n;
    }
    if (n == 0) continue;
    w->BeginObject().Key("length_m").Number(kSegmentLengths_m[i]);
    w->Key("t_err_percent").Number(t / n).Key("r_err_deg_per_100m").Number(r / n);
    w->Key("segments").Int(static_cast<long long>(segments)).EndObject();
  }
  w->EndArray();
  w->Key("sequences").Raw(s.str());
  // Frame rate from the command's own output saved beside the predictions.
  fs::path log = files.front();
  log.replace_extension(".log");
  auto ms = OdometryMsPerFrame(log);
  if (ms.ok())
    w->Key("ms_per_frame").Number(*ms);
  else
    w->Key("fps_missing").String(ms.error().message);
  return Ok{};
}

}  // namespace

std::string OdometrySectionJson(const ResultsFolder& folder) {
  JsonWriter w;
  w.BeginObject().Key("sensors").BeginArray();
  for (const std::string sensor : {"lidar", "radar"}) {
    JsonWriter one;
    one.BeginObject().Key("sensor").String(sensor);
    const Status s = WriteSensor(folder, sensor, &one);
    if (!s.ok()) {
      JsonWriter missing;
      missing.BeginObject().Key("sensor").String(sensor).Key("missing").String(
          s.error().message);
      w.Raw(missing.EndObject().str());
    } else {
      w.Raw(one.EndObject().str());
    }
  }
  w.EndArray().EndObject();
  return w.str();
}

}  // namespace whiteout::eval::report
