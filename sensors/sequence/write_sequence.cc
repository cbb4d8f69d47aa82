#include "sensors/sequence/write_sequence.h"

#include <unistd.h>

#include <string>
#include <system_error>

#include "core/base/atomic_file.h"
#include "core/base/stale_work_folders.h"
#include "sensors/boreas/calib_file.h"
#include "sensors/boreas/lidar_bin.h"
#include "sensors/boreas/pose_csv.h"
#include "sensors/boreas/radar_png.h"
#include "sensors/sequence/internal/match_poses.h"

namespace whiteout::sensors {

namespace fs = std::filesystem;

namespace {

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
    auto path = boreas::WriteRadarPng(*scan, stage / "radar");
    if (!path.ok()) return path.error();
    if (progress) progress(++done, total);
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
