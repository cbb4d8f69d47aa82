#include "eval/internal/transform_file.h"

#include <fmt/format.h>

#include <Eigen/LU>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "eval/internal/text_fields.h"

namespace whiteout::eval::internal {

Result<geometry::SE3> ReadTransformFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return Error{path.string() + ": cannot open transform file"};
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const auto fields = SplitFields(text);
  if (fields.size() != 16) {
    return Error{fmt::format("{}: expected 16 numbers (a 4x4 matrix), got {}", path.string(),
                             fields.size())};
  }
  Eigen::Matrix4d m;
  for (int k = 0; k < 16; ++k) {
    const auto v = ParseFiniteDouble(fields[k]);
    if (!v) {
      return Error{fmt::format("{}: entry {} ('{}') is not a finite number", path.string(), k + 1,
                               fields[k])};
    }
    m(k / 4, k % 4) = *v;
  }
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    return Error{path.string() + ": bottom row is not 0 0 0 1"};
  }
  const Eigen::Matrix3d C = m.topLeftCorner<3, 3>();
  const double orth = (C.transpose() * C - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-3 || C.determinant() <= 0.0) {
    return Error{fmt::format("{}: the 3x3 block is not a rotation (|C^T C - I| = {:.3g})",
                             path.string(), orth)};
  }
  return geometry::SE3::FromMatrix(m);
}

}  // namespace whiteout::eval::internal
