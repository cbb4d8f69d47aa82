#include "sensors/formats/float_cloud_bin.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace whiteout::sensors {

static_assert(std::endian::native == std::endian::little,
              "float32 clouds are little-endian; this reader copies them as-is");

Result<boreas::LidarScan> ReadFloatCloudBin(const std::filesystem::path& path, int64_t stamp_us,
                                            FloatCloudLayout layout, const LidarModel& model) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{file + ": cannot open"};
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty()) return Error{file + ": empty scan (0 bytes)"};
  if (bytes.size() % 16 != 0) {
    return Error{file + ": size " + std::to_string(bytes.size()) +
                 " bytes is not a multiple of 16 (4 float32 a point); file truncated?"};
  }
  const size_t n = bytes.size() / 16;
  std::vector<float> f(n * 4);
  std::memcpy(f.data(), bytes.data(), bytes.size());
  boreas::LidarScan scan;
  scan.stamp_us = stamp_us;
  scan.points.resize(n);
  for (size_t i = 0; i < n; ++i) {
    float v[4];
    for (int k = 0; k < 4; ++k) v[k] = layout == FloatCloudLayout::kInterleaved ? f[4 * i + k] : f[k * n + i];
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(v[k])) {
        return Error{file + ": point " + std::to_string(i) + " has a non-finite value (field " +
                     std::to_string(k + 1) + " of x, y, z, intensity)"};
      }
    }
    scan.points[i] = {v[0], v[1], v[2], v[3], 0.0f, 0.0f};
  }
  AssignPointTimesFromAzimuth(model, &scan);
  LidarModel unringed = model;
  unringed.num_rings = 0;  // the format stores no ring to check
  // Bare float clouds keep their source's intensity scale (KITTI 0..1, an HDL-32E's byte,
  // an Ouster's 16-bit signal in MulRan): bounded by the widest of them.
  unringed.max_intensity = std::max(model.max_intensity, 65535.0);
  if (Status s = CheckLidarScan(scan, unringed, file); !s.ok()) return s.error();
  return scan;
}

}  // namespace whiteout::sensors
