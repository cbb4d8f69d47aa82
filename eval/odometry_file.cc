#include "eval/odometry_file.h"

#include <fmt/format.h>

#include <Eigen/LU>
#include <fstream>
#include <string>

#include "core/base/atomic_file.h"
#include "eval/internal/text_fields.h"

namespace whiteout::eval {
namespace {

constexpr double kRotationTolerance = 1e-2;
// T_vi may be expressed in UTM (the devkit's ground truth is), whose coordinates stay
// below 1e7 m; squaring a translation near 1e300 in the metrics overflows to inf.
constexpr double kMaxTranslationM = 2e7;

}  // namespace

Result<std::vector<StampedPose>> ReadOdometryFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return Error{path.string() + ": cannot open odometry file"};
  std::vector<StampedPose> poses;
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto fields = internal::SplitFields(line);
    if (fields.empty()) continue;
    const std::string where = fmt::format("{}:{}: ", path.string(), line_no);
    if (fields.size() != 13) {
      return Error{where + fmt::format("expected 13 fields (timestamp_us and 12 pose values), "
                                       "got {}",
                                       fields.size())};
    }
    const auto t_us = internal::ParseInt64(fields[0]);
    if (!t_us) {
      return Error{where + "timestamp '" + std::string(fields[0]) +
                   "' is not an integer number of microseconds"};
    }
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    for (int k = 0; k < 12; ++k) {
      const auto v = internal::ParseFiniteDouble(fields[k + 1]);
      if (!v) {
        return Error{where + fmt::format("pose value {} ('{}') is not a finite number", k + 1,
                                         fields[k + 1])};
      }
      m(k / 4, k % 4) = *v;
    }
    const Eigen::Matrix3d C = m.topLeftCorner<3, 3>();
    const double orth = (C.transpose() * C - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orth > kRotationTolerance || C.determinant() <= 0.0) {
      return Error{where + fmt::format("the 3x3 block is not a rotation (|C^T C - I| = {:.3g}, "
                                       "det = {:.3g})",
                                       orth, C.determinant())};
    }
    const double translation_m = m.topRightCorner<3, 1>().cwiseAbs().maxCoeff();
    if (!(translation_m <= kMaxTranslationM)) {
      return Error{where + fmt::format("a translation component is {:.3g} m, beyond the {:.0e} m "
                                       "of any drive",
                                       translation_m, kMaxTranslationM)};
    }
    if (!poses.empty() && *t_us <= poses.back().t_us) {
      return Error{where + fmt::format("timestamp {} is not after the previous line's {}", *t_us,
                                       poses.back().t_us)};
    }
    poses.push_back({*t_us, geometry::SE3::FromMatrix(m)});
  }
  if (in.bad()) return Error{path.string() + ": read error"};
  if (poses.empty()) return Error{path.string() + ": no poses in odometry file"};
  return poses;
}

Status WriteOdometryFile(const std::filesystem::path& path, std::span<const StampedPose> poses) {
  std::string text;
  text.reserve(poses.size() * 260);
  for (const auto& p : poses) {
    const Eigen::Matrix4d m = p.T_vi.Matrix();
    fmt::format_to(std::back_inserter(text), "{}", p.t_us);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) fmt::format_to(std::back_inserter(text), " {}", m(r, c));
    text.push_back('\n');
  }
  return WriteFileAtomically(path, text);
}

}  // namespace whiteout::eval
