#include "sensors/sequence/write_sequence.h"

#include <algorithm>
#include <vector>

#include <unistd.h>

#include <string>
#include <system_error>

#include "core/base/atomic_file.h"
#include "core/base/stale_work_folders.h"
#include "sensors/boreas/calib_file.h"
#include "core/base/atomic_file.h"
#include "sensors/model/sensors_yaml.h"
#include "sensors/boreas/lidar_bin.h"
#include "sensors/boreas/pose_csv.h"
#include "sensors/boreas/radar_png.h"
#include "sensors/sequence/internal/match_poses.h"

namespace whiteout::sensors {

namespace fs = std::filesystem;

namespace {

// Median gap between consecutive frames, or `fallback` with fewer than two frames.
int64_t MedianPeriodUs(std::span<const int64_t> times, int64_t fallback) {
  if (times.size() < 2) return fallback;
  std::vector<int64_t> gaps;
  for (size_t i = 1; i < times.size(); ++i) gaps.push_back(times[i] - times[i - 1]);
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  return gaps[gaps.size() / 2] > 0 ? gaps[gaps.size() / 2] : fallback;
}

Status WriteInto(const Sequence& seq, const fs::path& stage, const fs::path& out_dir,
                 const WriteProgress& progress) {
  std::error_code ec;
  auto s = boreas::WriteCalibration(seq.Calibration(), stage);
  if (!s.ok()) return s;

  const auto lidar_times = seq.FrameTimes(Sensor::kLidar);
  const auto radar_times = seq.FrameTimes(Sensor::kRadar);
  struct Truth {
    Sensor sensor;
    const char* file;
    std::span<const int64_t> frames;
  };
  for (const Truth& t : {Truth{Sensor::kLidar, "lidar_poses.csv", lidar_times},
                         Truth{Sensor::kRadar, "radar_poses.csv", radar_times}}) {
    const auto gt = seq.GroundTruth(t.sensor);
    if (gt.empty()) continue;
    const fs::path final_path = out_dir / "applanix" / t.file;
    if (!t.frames.empty()) {
      // The reader matches frames to rows; refuse ground truth it would reject.
      auto matched = internal::MatchPosesToFrames(gt, t.frames, final_path.string());
      if (!matched.ok()) return matched.error();
    }
    s = boreas::WritePoseCsv(gt, stage / "applanix" / t.file);
    if (!s.ok()) return s;
  }

  SensorModels models;
  const size_t total = lidar_times.size() + radar_times.size();
  size_t done = 0;
  if (!lidar_times.empty()) fs::create_directories(stage / "lidar", ec);
  if (!radar_times.empty()) fs::create_directories(stage / "radar", ec);
  if (ec) return Error{stage.string() + ": cannot create scan folders: " + ec.message()};
  for (size_t i = 0; i < lidar_times.size(); ++i) {
    auto scan = seq.Lidar(i);
    if (!scan.ok()) return scan.error();
    if (scan->stamp_us != lidar_times[i]) {
      return Error{seq.Name() + ": lidar frame " + std::to_string(i) + " has stamp " +
                   std::to_string(scan->stamp_us) + " but FrameTimes says " +
                   std::to_string(lidar_times[i])};
    }
    if (!models.lidar) {
      LidarModel m;
      m.name = "lidar of " + seq.Name();
      m.source = "written by WriteSequence from the scans";
      m.rotation_period_us = MedianPeriodUs(lidar_times, 100000);
      m.min_sweep_fraction = 1.0;
      models.lidar = m;
    }
    if (!scan->points.empty()) {  // the declared sweep extent is the shortest one written
      float lo = scan->points[0].t, hi = lo;
      for (const auto& p : scan->points) lo = std::min(lo, p.t), hi = std::max(hi, p.t);
      // The declared rings: as many as the highest laser id written (the reader then
      // refuses an id no laser of this sensor has).
      for (const auto& p : scan->points)
        if (p.laser_id >= 0 && p.laser_id < 1e6f)
          models.lidar->num_rings = std::max(models.lidar->num_rings, int(p.laser_id) + 1);
      const double frac = (double(hi) - lo) / (models.lidar->rotation_period_us * 1e-6);
      models.lidar->min_sweep_fraction =
          std::min({models.lidar->min_sweep_fraction, 0.5, 0.9 * frac});
    }
    auto path = boreas::WriteLidarBin(*scan, stage / "lidar");
    if (!path.ok()) return path.error();
    if (progress) progress(++done, total);
  }
  for (size_t i = 0; i < radar_times.size(); ++i) {
    auto scan = seq.Radar(i);
    if (!scan.ok()) return scan.error();
    if (scan->stamp_us != radar_times[i]) {
      return Error{seq.Name() + ": radar frame " + std::to_string(i) + " has stamp " +
                   std::to_string(scan->stamp_us) + " but FrameTimes says " +
                   std::to_string(radar_times[i])};
    }
    if (!models.radar) {
      RadarModel m;
      m.name = "radar of " + seq.Name();
      m.source = "written by WriteSequence from the scans";
      m.resolution_m = scan->resolution_m;
      m.range_offset_m = scan->range_offset_m;
      m.num_azimuths = scan->num_azimuths();
      m.num_bins = scan->num_bins;
      m.sweep_period_us = MedianPeriodUs(radar_times, 250000);
      models.radar = m;
    } else if (scan->resolution_m != models.radar->resolution_m ||
               scan->num_bins != models.radar->num_bins ||
               scan->num_azimuths() != models.radar->num_azimuths) {
      return Error{seq.Name() + ": radar frame " + std::to_string(i) +
                   " has another geometry than frame 0; one folder holds one radar model"};
    }
    auto path = boreas::WriteRadarPng(*scan, stage / "radar");
    if (!path.ok()) return path.error();
    if (progress) progress(++done, total);
  }
  // The sensor description, so that the folder is read with the models it was written with.
  if (models.radar || models.lidar) {
    auto written = WriteFileAtomically(stage / kSensorsYaml, SensorsYamlText(models));
    if (!written.ok()) return written.error();
  }
  return Ok{};
}

}  // namespace

Status WriteSequence(const Sequence& seq, const fs::path& out_dir, const WriteProgress& progress) {
  std::error_code ec;
  const fs::path target = out_dir.lexically_normal();
  const fs::path name = target.has_filename() ? target.filename() : target.parent_path().filename();
  const fs::path parent = (target.has_filename() ? target : target.parent_path()).parent_path();
  if (name.empty()) return Error{out_dir.string() + ": not a folder name to write to"};
  const fs::path final_dir = parent / name;
  if (fs::exists(final_dir, ec) && !(fs::is_directory(final_dir, ec) && fs::is_empty(final_dir, ec))) {
    return Error{final_dir.string() + ": already exists and is not empty; refusing to overwrite"};
  }
  if (!parent.empty()) fs::create_directories(parent, ec);
  if (ec) return Error{parent.string() + ": cannot create folder: " + ec.message()};
  const fs::path stage =
      parent / ("." + name.string() + ".partial." + std::to_string(static_cast<long>(::getpid())));
  // Leftovers of writes killed mid-way: by a process with our pid, then by dead ones.
  fs::remove_all(stage, ec);
  RemoveStaleWorkFolders(parent, "partial");
  fs::create_directories(stage, ec);
  if (ec) return Error{stage.string() + ": cannot create staging folder: " + ec.message()};

  Status s = WriteInto(seq, stage, final_dir, progress);
  // Every file was fsynced as written; the folder names reach the disk before the rename.
  for (const char* sub : {"", "calib", "applanix", "lidar", "radar"}) {
    if (!s.ok() || !fs::exists(stage / sub, ec)) continue;
    s = SyncFolder(stage / sub);
  }
  if (s.ok()) {
    fs::remove(final_dir, ec);  // an empty folder, if any
    ec.clear();
    fs::rename(stage, final_dir, ec);
    if (ec) s = Error{final_dir.string() + ": cannot move the finished sequence into place: " + ec.message()};
    if (s.ok()) s = SyncFolder(parent.empty() ? fs::path(".") : parent);
  }
  if (!s.ok()) {
    std::error_code ignored;
    fs::remove_all(stage, ignored);
  }
  return s;
}

}  // namespace whiteout::sensors
