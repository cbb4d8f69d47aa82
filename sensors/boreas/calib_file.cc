#include "sensors/boreas/calib_file.h"

#include <Eigen/Dense>
#include <charconv>
#include <cmath>
#include <string>

#include "core/base/atomic_file.h"
#include "sensors/boreas/internal/file_io.h"

namespace whiteout::boreas {

namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

}  // namespace

Result<Eigen::Matrix4d> ReadMatrix4(const std::filesystem::path& path) {
  auto bytes = internal::ReadFileBytes(path);
  if (!bytes.ok()) return bytes.error();
  const std::string& text = *bytes;
  Eigen::Matrix4d m;
  int count = 0;
  size_t pos = 0;
  while (true) {
    while (pos < text.size() && IsSpace(text[pos])) ++pos;
    if (pos == text.size()) break;
    size_t end = pos;
    while (end < text.size() && !IsSpace(text[end])) ++end;
    const std::string_view token(text.data() + pos, end - pos);
    if (count == 16) {
      return Error{path.string() + ": more than 16 numbers (expected a 4x4 matrix)"};
    }
    double v = 0;
    const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
    if (r.ec != std::errc() || r.ptr != token.data() + token.size()) {
      return Error{path.string() + ": entry " + std::to_string(count + 1) + " '" +
                   std::string(token) + "' is not a number"};
    }
    if (!std::isfinite(v)) {
      return Error{path.string() + ": entry " + std::to_string(count + 1) + " is not finite"};
    }
    m(count / 4, count % 4) = v;
    ++count;
    pos = end;
  }
  if (count == 0) return Error{path.string() + ": empty file (expected a 4x4 matrix)"};
  if (count != 16) {
    return Error{path.string() + ": found " + std::to_string(count) +
                 " numbers, expected 16 (a 4x4 matrix)"};
  }
  return m;
}

Status WriteMatrix4(const Eigen::Matrix4d& m, const std::filesystem::path& path) {
  std::string out;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(m(r, c))) {
        return Error{path.string() + ": entry (" + std::to_string(r) + "," + std::to_string(c) +
                     ") is not finite"};
      }
      char buf[32];
      const auto res = std::to_chars(buf, buf + sizeof(buf), m(r, c));
      if (c) out += ' ';
      out.append(buf, res.ptr);
    }
    out += '\n';
  }
  return WriteFileAtomically(path, out);
}

Result<geometry::SE3> ReadTransform(const std::filesystem::path& path) {
  auto m = ReadMatrix4(path);
  if (!m.ok()) return m.error();
  const Eigen::Matrix4d& T = *m;
  if ((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    return Error{path.string() + ": bottom row is not 0 0 0 1, not a rigid transform"};
  }
  const Eigen::Matrix3d C = T.topLeftCorner<3, 3>();
  const double orth_err = (C.transpose() * C - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth_err > 1e-3 || C.determinant() <= 0) {
    return Error{path.string() + ": rotation block is not a rotation (|C^T C - I| = " +
                 std::to_string(orth_err) + ", det = " + std::to_string(C.determinant()) + ")"};
  }
  // An extrinsic joins two sensors on one vehicle (Boreas: under 2 m apart); 100 m is a
  // corrupt file, and a 1e308 entry would put every point at infinity.
  constexpr double kMaxExtrinsicTranslationM = 100.0;
  const double t_m = T.topRightCorner<3, 1>().cwiseAbs().maxCoeff();
  if (!(t_m <= kMaxExtrinsicTranslationM)) {
    return Error{path.string() + ": translation entry " + std::to_string(t_m) +
                 " m is beyond the 100 m between two sensors on one vehicle"};
  }
  return geometry::SE3::FromMatrix(T);
}

Status WriteTransform(const geometry::SE3& T, const std::filesystem::path& path) {
  return WriteMatrix4(T.Matrix(), path);
}

Result<Calibration> ReadCalibration(const std::filesystem::path& sequence_dir) {
  const std::filesystem::path calib = sequence_dir / "calib";
  const std::filesystem::path applanix = calib / "T_applanix_lidar.txt";
  std::error_code ec;
  if (!std::filesystem::exists(applanix, ec)) {
    return Error{applanix.string() + ": missing calibration file (required)"};
  }
  Calibration out;
  auto T_applanix_lidar = ReadTransform(applanix);
  if (!T_applanix_lidar.ok()) return T_applanix_lidar.error();
  out.T_applanix_lidar = *T_applanix_lidar;
  const std::filesystem::path radar = calib / "T_radar_lidar.txt";
  if (std::filesystem::exists(radar, ec)) {
    auto T_radar_lidar = ReadTransform(radar);
    if (!T_radar_lidar.ok()) return T_radar_lidar.error();
    out.T_radar_lidar = *T_radar_lidar;
    out.has_radar_lidar = true;
  }
  return out;
}

Status WriteCalibration(const Calibration& calib, const std::filesystem::path& sequence_dir) {
  const std::filesystem::path dir = sequence_dir / "calib";
  auto s = WriteTransform(calib.T_applanix_lidar, dir / "T_applanix_lidar.txt");
  if (!s.ok()) return s;
  if (calib.has_radar_lidar) return WriteTransform(calib.T_radar_lidar, dir / "T_radar_lidar.txt");
  return Ok{};
}

}  // namespace whiteout::boreas
