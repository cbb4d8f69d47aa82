// One vertex submap as bytes: the binary file format of map_io.h.
#pragma once

#include <string>
#include <string_view>

#include "core/base/result.h"
#include "core/cloud/point_cloud.h"

namespace whiteout::map::internal {

inline constexpr char kSubmapMagic[8] = {'W', 'O', 'S', 'U', 'B', 'M', 'A', 'P'};
inline constexpr uint32_t kSubmapVersion = 1;
inline constexpr uint32_t kSubmapFieldsPerPoint = 9;  // x y z nx ny nz score intensity dt
inline constexpr size_t kSubmapHeaderBytes = 32;
inline constexpr size_t kSubmapPointBytes = kSubmapFieldsPerPoint * 4;

// Fails on a non-finite field (the file could not be read back).
Result<std::string> EncodeSubmap(const cloud::PointCloud& submap);
// `file` names the source in error messages.
Result<cloud::PointCloud> DecodeSubmap(std::string_view bytes, const std::string& file);

}  // namespace whiteout::map::internal
