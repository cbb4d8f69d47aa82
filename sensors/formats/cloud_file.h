// Bare point clouds from the files people hand a registration tool: PLY (ascii and
// binary little endian; float or double x y z [nx ny nz], other vertex properties
// skipped), PCD (ascii and binary; F4/F8 x y z [normal_x normal_y normal_z]), .xyz text
// (x y z or x y z nx ny nz a line) and float32 .bin (KITTI x y z i, or Boreas
// x y z i laser_id t). The format is chosen by the file's extension.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <vector>

#include "core/base/result.h"

namespace whiteout::sensors {

struct CloudFile {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;  // one per point when the file has them, else empty
};

// Errors name the file and what is wrong: unknown extension, a header that is not the
// format's, an unsupported encoding or type, a file cut short, a line that is not numbers,
// a non-finite coordinate, no points. PCD marks invalid points of organized clouds with
// NaN, so those are dropped; a NaN anywhere else is an error.
Result<CloudFile> ReadCloudFile(const std::filesystem::path& path);

// Binary little-endian PLY of float x y z (and nx ny nz when normals are given), written
// atomically: for tests, benchmarks and exports.
Status WriteCloudPly(const std::filesystem::path& path, const CloudFile& cloud);

}  // namespace whiteout::sensors
