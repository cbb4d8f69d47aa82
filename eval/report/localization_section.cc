#include "eval/report/localization_section.h"

#include <algorithm>
#include <set>

#include "eval/localization_file.h"
#include "eval/localization_metric.h"
#include "eval/report/internal/json_writer.h"
#include "eval/report/run_log.h"
#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/pose_csv.h"

namespace whiteout::eval::report {
namespace {

namespace fs = std::filesystem;
using geometry::SE3;

const EnuPose* FindStamp(const std::vector<EnuPose>& poses, int64_t t_us) {
  const auto it = std::lower_bound(poses.begin(), poses.end(), t_us,
                                   [](const EnuPose& p, int64_t t) { return p.t_us < t; });
  return it != poses.end() && it->t_us == t_us ? &*it : nullptr;
}

Result<std::vector<EnuPose>> LoadPoses(const fs::path& seq_dir, const std::string& sensor,
                                       bool se2) {
  auto records = boreas::ReadPoseCsv(seq_dir / "applanix" / (sensor + "_poses.csv"));
  if (!records.ok()) return records.error();
  return LocalizationGroundTruth(*records, se2);
}

// Per-frame errors of one localization file, as the devkit computes them (localization_metric).
Status WriteSequence(const fs::path& file, const fs::path& gt_root, const std::string& live,
                     const std::string& map_sensor, const std::string& ref_sequence, bool se2,
                     JsonWriter* w) {
  const std::string seq = file.stem().string();
  auto estimates = ReadLocalizationFile(file);
  if (!estimates.ok()) return estimates.error();
  auto gt_test = LoadPoses(gt_root / seq, live, se2);
  if (!gt_test.ok()) return Error{file.string() + ": ground truth: " + gt_test.error().message};
  auto gt_ref = LoadPoses(gt_root / ref_sequence, map_sensor, se2);
  if (!gt_ref.ok()) return Error{"map sequence: " + gt_ref.error().message};
  auto calib = boreas::ReadCalibration(gt_root / seq);
  if (!calib.ok()) return Error{file.string() + ": " + calib.error().message};
  SE3 T_applanix_s1 = calib->T_applanix_lidar;
  if (map_sensor == "radar") T_applanix_s1 = calib->T_applanix_lidar * calib->T_radar_lidar.Inverse();

  const double t0 = gt_test->empty() ? 0.0 : gt_test->front().t_us * 1e-6;
  JsonWriter t, lat, lon, head;
  t.BeginArray(), lat.BeginArray(), lon.BeginArray(), head.BeginArray();
  std::set<int64_t> localized;
  for (size_t j = 0; j < estimates->size(); ++j) {
    const auto& e = (*estimates)[j];
    const EnuPose* s2 = FindStamp(*gt_test, e.t_test_us);
    const EnuPose* s1 = FindStamp(*gt_ref, e.t_ref_us);
    if (!s2 || !s1)
      return Error{file.string() + ": estimate " + std::to_string(j + 1) + ": " +
                   (!s2 ? "t_test is not a ground-truth stamp of " + seq
                        : "t_ref is not a ground-truth stamp of " + ref_sequence)};
    const SE3 T_gt = s1->T_enu_sensor.Inverse() * s2->T_enu_sensor;
    const LocalizationComponents c = LocalizationError(e.T_s1_s2, T_gt, T_applanix_s1);
    t.Number(e.t_test_us * 1e-6 - t0, 6);
    lat.Number(c[0], 4), lon.Number(c[1], 4), head.Number(c[5], 4);
    localized.insert(e.t_test_us);
  }
  // Lost: runs of consecutive live frames with no estimate (from the first frame on, so
  // a slow first localization shows too).
  JsonWriter lost;
  lost.BeginArray();
  for (size_t i = 0; i < gt_test->size();) {
    if (localized.count((*gt_test)[i].t_us)) {
      ++i;
      continue;
    }
    const size_t first = i;
    while (i < gt_test->size() && !localized.count((*gt_test)[i].t_us)) ++i;
    lost.BeginArray().Number((*gt_test)[first].t_us * 1e-6 - t0, 6);
    lost.Number((*gt_test)[i - 1].t_us * 1e-6 - t0, 6).EndArray();
  }
  lost.EndArray();
  w->BeginObject().Key("name").String(seq);
  w->Key("t_s").Raw(t.EndArray().str());
  w->Key("lateral_m").Raw(lat.EndArray().str());
  w->Key("longitudinal_m").Raw(lon.EndArray().str());
  w->Key("heading_deg").Raw(head.EndArray().str());
  w->Key("num_estimates").Int(static_cast<long long>(estimates->size()));
  w->Key("num_frames").Int(static_cast<long long>(gt_test->size()));
  w->Key("localized_percent")
      .Number(gt_test->empty() ? 0.0 : 100.0 * localized.size() / gt_test->size(), 4);
  w->Key("has_information").Bool(estimates->front().information.has_value());
  w->Key("lost").Raw(lost.str());
  w->EndObject();
  return Ok{};
}

Status WritePipeline(const ResultsFolder& folder, const std::string& name, JsonWriter* w) {
  const auto dash = name.find("-to-");
  if (dash == std::string::npos)
    return Error{"loc/" + name + ": not a <live>-to-<map> pipeline folder"};
  const std::string live = name.substr(0, dash), map_sensor = name.substr(dash + 4);
  for (const auto& s : {live, map_sensor})
    if (s != "lidar" && s != "radar") return Error{"loc/" + name + ": unknown sensor '" + s + "'"};
  const fs::path dir = folder.LocalizationDir(name);
  const auto files = FilesEndingWith(dir, ".txt");
  if (files.empty()) return Error{dir.string() + ": no <sequence>.txt localization files"};
  // The map's sequence: the one holding the first estimate's t_ref.
  auto first = ReadLocalizationFile(files.front());
  if (!first.ok()) return first.error();
  auto ref = FindSequenceWithStamp(folder.gt_root, map_sensor, first->front().t_ref_us,
                                   files.front().stem().string());
  if (!ref.ok()) return Error{"the map sequence of " + files.front().string() + ": " +
                              ref.error().message};
  const bool se2 = live == "radar" || map_sensor == "radar";
  LocalizationOptions options;
  options.ref_sequence = *ref;
  options.ref_sensor = map_sensor == "radar" ? LocalizationSensor::kRadar : LocalizationSensor::kLidar;
  options.test_sensor = live == "radar" ? LocalizationSensor::kRadar : LocalizationSensor::kLidar;
  options.se2 = se2;
  auto bench = EvaluateLocalizationFolder(dir, folder.gt_root, options);
  if (!bench.ok()) return bench.error();

  w->Key("live").String(live).Key("map").String(map_sensor).Key("ref_sequence").String(*ref);
  w->Key("se2").Bool(se2);
  w->Key("rmse").BeginArray().Number(bench->rmse[0]).Number(bench->rmse[1]).Number(bench->rmse[5]);
  w->EndArray();
  if (bench->consistency) w->Key("consistency").Number(*bench->consistency);
  JsonWriter seqs;
  seqs.BeginArray();
  for (const auto& file : files) {
    Status s = WriteSequence(file, folder.gt_root, live, map_sensor, *ref, se2, &seqs);
    if (!s.ok()) return s;
  }
  w->Key("sequences").Raw(seqs.EndArray().str());
  fs::path log = files.front();
  log.replace_extension(".log");
  auto ms = LocalizationMsPerFrame(log);
  if (ms.ok())
    w->Key("ms_per_frame").Number(*ms);
  else
    w->Key("fps_missing").String(ms.error().message);
  return Ok{};
}

}  // namespace

std::string LocalizationSectionJson(const ResultsFolder& folder) {
  JsonWriter w;
  w.BeginObject();
  const auto names = SubfolderNames(folder.root / "loc");
  if (names.empty())
    w.Key("missing").String((folder.root / "loc").string() +
                            ": no <live>-to-<map> localization folders");
  w.Key("pipelines").BeginArray();
  for (const auto& name : names) {
    JsonWriter one;
    one.BeginObject().Key("name").String(name);
    const Status s = WritePipeline(folder, name, &one);
    if (!s.ok()) {
      JsonWriter missing;
      missing.BeginObject().Key("name").String(name).Key("missing").String(s.error().message);
      w.Raw(missing.EndObject().str());
    } else {
      w.Raw(one.EndObject().str());
    }
  }
  w.EndArray().EndObject();
  return w.str();
}

}  // namespace whiteout::eval::report
