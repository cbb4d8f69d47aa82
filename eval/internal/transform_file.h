// A Boreas calib/T_*.txt: a 4x4 homogeneous transform, whitespace separated, row major.
#pragma once

#include <filesystem>

#include "core/base/result.h"
#include "core/geometry/se3.h"

namespace whiteout::eval::internal {

// Errors name the file: not 16 numbers, a bottom row other than 0 0 0 1, or a 3x3 block
// that is not a rotation (|C^T C - I| > 1e-3). The rotation is projected onto SO(3).
Result<geometry::SE3> ReadTransformFile(const std::filesystem::path& path);

}  // namespace whiteout::eval::internal
