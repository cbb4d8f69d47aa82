#include "core/map/internal/submap_file.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace whiteout::map::internal {
namespace {

// A submap is local to its vertex (sensor range: 300 m lidar, 200 m radar), normals are
// unit or zero, planarity scores lie in [0, 1], and points are at most an hour older than
// the vertex (a long stop); beyond that the bytes are corrupt, not a map. Null when fine.
const char* PointProblem(const float f[9]) {
  const float reach = std::max({std::abs(f[0]), std::abs(f[1]), std::abs(f[2])});
  const float normal = std::sqrt(f[3] * f[3] + f[4] * f[4] + f[5] * f[5]);
  if (reach > 1e4f) return "position beyond 1e4 m";
  if (normal > 1.01f) return "normal longer than 1";
  if (!(f[6] >= 0.0f && f[6] <= 1.0f)) return "score outside [0, 1]";
  if (!(f[7] >= 0.0f && f[7] <= 1e4f)) return "intensity outside [0, 1e4]";
  if (!(std::abs(f[8]) <= 3600.0f)) return "time offset beyond an hour";
  return nullptr;
}

// Explicit little-endian byte order, whatever the host's.
template <typename U>
void PutLe(U v, std::string* out) {
  for (size_t i = 0; i < sizeof(U); ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

template <typename U>
U GetLe(const char* p) {
  U v = 0;
  for (size_t i = 0; i < sizeof(U); ++i) {
    v |= static_cast<U>(static_cast<unsigned char>(p[i])) << (8 * i);
  }
  return v;
}

}  // namespace

Result<std::string> EncodeSubmap(const cloud::PointCloud& submap) {
  std::string out;
  out.reserve(kSubmapHeaderBytes + submap.points.size() * kSubmapPointBytes);
  out.append(kSubmapMagic, sizeof(kSubmapMagic));
  PutLe<uint32_t>(kSubmapVersion, &out);
  PutLe<uint32_t>(kSubmapFieldsPerPoint, &out);
  PutLe<uint64_t>(submap.points.size(), &out);
  PutLe<uint64_t>(static_cast<uint64_t>(submap.stamp_us), &out);
  for (size_t i = 0; i < submap.points.size(); ++i) {
    const cloud::CloudPoint& p = submap.points[i];
    const float fields[kSubmapFieldsPerPoint] = {
        p.position.x(), p.position.y(), p.position.z(), p.normal.x(), p.normal.y(),
        p.normal.z(),   p.score,        p.intensity,    static_cast<float>(p.dt_s)};
    for (float f : fields) {
      if (!std::isfinite(f)) {
        return Error{"point " + std::to_string(i) + " has a non-finite field"};
      }
      PutLe<uint32_t>(std::bit_cast<uint32_t>(f), &out);
    }
    if (const char* bad = PointProblem(fields)) {
      return Error{"point " + std::to_string(i) + ": " + bad};
    }
  }
  return out;
}

Result<cloud::PointCloud> DecodeSubmap(std::string_view bytes, const std::string& file) {
  if (bytes.size() < kSubmapHeaderBytes) {
    return Error{file + ": truncated header (" + std::to_string(bytes.size()) + " bytes, need " +
                 std::to_string(kSubmapHeaderBytes) + ")"};
  }
  if (std::memcmp(bytes.data(), kSubmapMagic, sizeof(kSubmapMagic)) != 0) {
    return Error{file + ": bad magic (not a whiteout submap file)"};
  }
  const uint32_t version = GetLe<uint32_t>(bytes.data() + 8);
  if (version != kSubmapVersion) {
    return Error{file + ": unsupported version " + std::to_string(version) + " (expected " +
                 std::to_string(kSubmapVersion) + ")"};
  }
  const uint32_t fields = GetLe<uint32_t>(bytes.data() + 12);
  if (fields != kSubmapFieldsPerPoint) {
    return Error{file + ": " + std::to_string(fields) + " fields per point (expected " +
                 std::to_string(kSubmapFieldsPerPoint) + ")"};
  }
  const uint64_t count = GetLe<uint64_t>(bytes.data() + 16);
  const size_t body = bytes.size() - kSubmapHeaderBytes;
  // Compare by division so a corrupt count cannot overflow the expected size.
  if (count > body / kSubmapPointBytes) {
    return Error{file + ": truncated: header says " + std::to_string(count) +
                 " points, the file holds " + std::to_string(body / kSubmapPointBytes)};
  }
  if (body != count * kSubmapPointBytes) {
    return Error{file + ": " + std::to_string(body - count * kSubmapPointBytes) +
                 " trailing bytes after " + std::to_string(count) + " points"};
  }
  cloud::PointCloud cloud;
  cloud.stamp_us = static_cast<int64_t>(GetLe<uint64_t>(bytes.data() + 24));
  cloud.points.resize(count);
  const char* p = bytes.data() + kSubmapHeaderBytes;
  for (uint64_t i = 0; i < count; ++i) {
    float f[kSubmapFieldsPerPoint];
    for (uint32_t j = 0; j < kSubmapFieldsPerPoint; ++j, p += 4) {
      f[j] = std::bit_cast<float>(GetLe<uint32_t>(p));
      if (!std::isfinite(f[j])) {
        return Error{file + ": point " + std::to_string(i) + " field " + std::to_string(j) +
                     " is not finite"};
      }
    }
    const char* bad = PointProblem(f);
    if (bad) return Error{file + ": point " + std::to_string(i) + ": " + bad};
    cloud::CloudPoint& q = cloud.points[i];
    q.position = Eigen::Vector3f(f[0], f[1], f[2]);
    q.normal = Eigen::Vector3f(f[3], f[4], f[5]);
    q.score = f[6];
    q.intensity = f[7];
    q.dt_s = f[8];
  }
  return cloud;
}

}  // namespace whiteout::map::internal
