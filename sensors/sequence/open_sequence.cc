#include "sensors/sequence/open_sequence.h"

#include <system_error>

#include "sensors/radiate/radiate_folder.h"
#include "sensors/sequence/boreas_folder.h"
#include "sensors/sequence/mulran_folder.h"
#include "sensors/sequence/oxford_folder.h"

namespace whiteout::sensors {

namespace fs = std::filesystem;

namespace {

bool LooksLikeBoreas(const fs::path& dir) {
  std::error_code ec;
  for (const char* sub : {"calib", "applanix", "lidar", "radar"})
    if (fs::is_directory(dir / sub, ec)) return true;
  return false;
}

}  // namespace

Result<OpenedSequence> OpenSequenceDescribed(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Error{dir.string() + ": not a sequence folder"};
  OpenedSequence out;
  if (radiate::RadiateFolder::Detect(dir)) {
    auto seq = radiate::RadiateFolder::Open(dir);
    if (!seq.ok()) return seq.error();
    out.layout = DatasetLayout::kRadiate;
    out.radar_model = (*seq)->RadarModel().Describe();
    out.lidar_model = (*seq)->LidarModel().Describe();
    out.sequence = std::move(seq).value();
    return out;
  }
  if (OxfordFolder::Detect(dir)) {
    auto seq = OxfordFolder::Open(dir);
    if (!seq.ok()) return seq.error();
    out.layout = DatasetLayout::kOxford;
    out.radar_model = (*seq)->RadarModel().Describe();
    out.lidar_model = (*seq)->LidarModel().Describe();
    out.sequence = std::move(seq).value();
    return out;
  }
  if (MulranFolder::Detect(dir)) {
    auto seq = MulranFolder::Open(dir);
    if (!seq.ok()) return seq.error();
    out.layout = DatasetLayout::kMulran;
    out.radar_model = (*seq)->RadarModel().Describe();
    out.lidar_model = (*seq)->LidarModel().Describe();
    out.warnings = (*seq)->Warnings();
    out.sequence = std::move(seq).value();
    return out;
  }
  if (LooksLikeBoreas(dir)) {
    auto seq = BoreasFolder::Open(dir);
    if (!seq.ok()) return seq.error();
    out.layout = DatasetLayout::kBoreas;
    out.radar_model = (*seq)->RadarModel().Describe();
    out.lidar_model = (*seq)->LidarModel().Describe();
    out.sequence = std::move(seq).value();
    return out;
  }
  return Error{dir.string() + ": not a dataset folder whiteout reads: expected a Boreas " +
               "sequence (calib/, applanix/, lidar/, radar/), a RADIATE sequence " +
               "(Navtech_Polar.txt, velo_lidar.txt, default-calib.yaml) or an Oxford Radar " +
               "RobotCar sequence (radar/, velodyne_left/, radar.timestamps) or a MulRan sequence " +
               "(sensor_data/radar/polar/, sensor_data/Ouster/, global_pose.csv)"};
}

Result<std::unique_ptr<Sequence>> OpenSequence(const fs::path& dir) {
  auto opened = OpenSequenceDescribed(dir);
  if (!opened.ok()) return opened.error();
  return std::move(opened->sequence);
}

}  // namespace whiteout::sensors
