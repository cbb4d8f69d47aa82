#include "sensors/radiate/radiate_radar_folder.h"

#include <cstdio>
#include <string>

#include "sensors/radiate/radiate_polar_scan.h"

namespace whiteout::radiate {

Result<RadiateRadarFolder> RadiateRadarFolder::Open(const std::filesystem::path& folder) {
  auto frames = ReadFrameTimes(folder / "Navtech_Polar.txt");
  if (!frames.ok()) return frames.error();
  RadiateRadarFolder f;
  f.folder_ = folder;
  f.frames_ = std::move(frames).value();
  return f;
}

int64_t RadiateRadarFolder::StampUs(size_t i) const {
  // Nanoseconds to the nearest microsecond.
  return (frames_[i].time_ns + 500) / 1000;
}

int64_t RadiateRadarFolder::SweepPeriodUs(size_t i) const {
  if (frames_.size() < 2) return kRadiateNominalSweepUs;
  const size_t a = i + 1 < frames_.size() ? i : i - 1;
  return StampUs(a + 1) - StampUs(a);
}

std::filesystem::path RadiateRadarFolder::PngPath(size_t i) const {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", frames_[i].frame);
  return folder_ / "Navtech_Polar" / name;
}

Result<boreas::RadarScan> RadiateRadarFolder::Scan(size_t i) const {
  if (i >= frames_.size())
    return Error{folder_.string() + ": frame index " + std::to_string(i) + " out of range (" +
                 std::to_string(frames_.size()) + " frames)"};
  return ReadPolarScan(PngPath(i), StampUs(i), SweepPeriodUs(i));
}

}  // namespace whiteout::radiate
