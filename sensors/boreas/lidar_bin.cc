#include "sensors/boreas/lidar_bin.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <string>

#include "core/base/atomic_file.h"
#include "sensors/boreas/internal/file_io.h"

namespace whiteout::boreas {

namespace {

static_assert(std::endian::native == std::endian::little,
              "Boreas .bin files are little-endian; this reader copies them as-is");

constexpr const char* kFieldNames[6] = {"x", "y", "z", "intensity", "laser_id", "t"};

// Index of the first non-finite field of p, or -1.
int FirstNonFiniteField(const LidarPoint& p) {
  const float f[6] = {p.x, p.y, p.z, p.intensity, p.laser_id, p.t};
  for (int k = 0; k < 6; ++k)
    if (!std::isfinite(f[k])) return k;
  return -1;
}

}  // namespace

Result<LidarScan> ReadLidarBin(const std::filesystem::path& path,
                               const sensors::LidarModel& model) {
  auto stamp = internal::StampFromFileName(path, ".bin");
  if (!stamp.ok()) return stamp.error();
  auto bytes = internal::ReadFileBytes(path);
  if (!bytes.ok()) return bytes.error();
  const std::string& b = *bytes;
  if (b.empty()) return Error{path.string() + ": empty scan (0 bytes, no points)"};
  if (b.size() % kLidarRecordBytes != 0) {
    return Error{path.string() + ": size " + std::to_string(b.size()) +
                 " bytes is not a multiple of 24 (6 float32 per point); file truncated?"};
  }
  LidarScan scan;
  scan.stamp_us = *stamp;
  scan.points.resize(b.size() / kLidarRecordBytes);
  std::memcpy(scan.points.data(), b.data(), b.size());
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const int k = FirstNonFiniteField(scan.points[i]);
    if (k >= 0) {
      return Error{path.string() + ": point " + std::to_string(i) + " has a non-finite (NaN/inf) " +
                   kFieldNames[k] + " field"};
    }
  }
  if (model.point_time == sensors::LidarPointTime::kFromAzimuth)
    sensors::AssignPointTimesFromAzimuth(model, &scan);
  if (Status s = sensors::CheckLidarScan(scan, model, path.string()); !s.ok()) return s.error();
  return scan;
}

Result<std::filesystem::path> WriteLidarBin(const LidarScan& scan,
                                            const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / internal::FileNameForStamp(scan.stamp_us, ".bin");
  if (scan.stamp_us < 0) return Error{path.string() + ": negative timestamp"};
  if (scan.points.empty()) return Error{path.string() + ": refusing to write an empty scan"};
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const int k = FirstNonFiniteField(scan.points[i]);
    if (k >= 0) {
      return Error{path.string() + ": point " + std::to_string(i) + " has a non-finite (NaN/inf) " +
                   kFieldNames[k] + " field"};
    }
  }
  const std::string_view bytes(reinterpret_cast<const char*>(scan.points.data()),
                               scan.points.size() * kLidarRecordBytes);
  auto written = WriteFileAtomically(path, bytes);
  if (!written.ok()) return written.error();
  return path;
}

}  // namespace whiteout::boreas
