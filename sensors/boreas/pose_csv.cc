#include "sensors/boreas/pose_csv.h"

#include <charconv>
#include <cmath>
#include <string>

#include "core/base/atomic_file.h"
#include "core/geometry/boreas_convention.h"
#include "sensors/boreas/internal/file_io.h"

namespace whiteout::boreas {

namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Splits on ',' into at most out.size() + 1 fields; returns the count found.
size_t SplitFields(std::string_view line, std::array<std::string_view, 14>& out) {
  size_t n = 0;
  while (true) {
    const size_t comma = line.find(',');
    if (n < out.size()) out[n] = Trim(line.substr(0, comma));
    ++n;
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  return n;
}

std::string Where(const std::filesystem::path& path, size_t line) {
  return path.string() + ":" + std::to_string(line);
}

std::string ColumnName(size_t c) {
  return "column " + std::to_string(c + 1) + " (" + std::string(kPoseCsvColumns[c]) + ")";
}

// Bounds of a vehicle pose on Earth; a value past them is a corrupt row, and letting it
// through would build a world around a point 1e308 m away or roll one frame by 1e6 rad.
// UTM: easting < 1e6 m, northing < 1e7 m; the Earth's surface lies within -500..9000 m.
constexpr double kMaxAbsHorizontalM = 1e7;
constexpr double kMaxAbsAltitudeM = 1e4;
// Applanix angles are wrapped to [-pi, pi]; allow one full turn either way.
constexpr double kMaxAbsAngleRad = 2.0 * M_PI;
// A road vehicle: the Boreas drives peak at 21.7 m/s between rows and 0.83 rad/s
// (measured over ../shared/data/boreas-gt); 100 m/s and 10 rad/s leave a wide margin.
constexpr double kMaxSpeedMps = 100.0;
constexpr double kMaxAngularRateRadps = 10.0;

// Physical plausibility of columns 1..12 of one row; an empty string when plausible.
std::string ImplausibleField(const double v[13]) {
  auto fmt = [](size_t c, double x, const std::string& limit) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), x);
    return ColumnName(c) + ": " + std::string(buf, r.ptr) + " is " + limit;
  };
  for (size_t c : {1, 2})
    if (std::abs(v[c]) > kMaxAbsHorizontalM) return fmt(c, v[c], "beyond +-1e7 m (UTM)");
  if (std::abs(v[3]) > kMaxAbsAltitudeM) return fmt(3, v[3], "beyond +-1e4 m");
  if (std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6]) > kMaxSpeedMps)
    return "velocity (" + std::to_string(v[4]) + ", " + std::to_string(v[5]) + ", " +
           std::to_string(v[6]) + ") m/s is faster than 100 m/s";
  for (size_t c : {7, 8, 9})
    if (std::abs(v[c]) > kMaxAbsAngleRad) return fmt(c, v[c], "outside [-2 pi, 2 pi] rad");
  for (size_t c : {10, 11, 12})
    if (std::abs(v[c]) > kMaxAngularRateRadps) return fmt(c, v[c], "beyond +-10 rad/s");
  return {};
}

void AppendDouble(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

}  // namespace

Result<std::vector<PoseRecord>> ReadPoseCsv(const std::filesystem::path& path) {
  auto bytes = internal::ReadFileBytes(path);
  if (!bytes.ok()) return bytes.error();
  const std::string_view text = *bytes;
  if (Trim(text).find_first_not_of("\r\n \t") == std::string_view::npos) {
    return Error{path.string() + ": empty file (expected the header " +
                 std::string(kPoseCsvColumns[0]) + ",easting,... and one row per pose)"};
  }

  std::vector<PoseRecord> poses;
  std::array<std::string_view, 14> f;
  size_t line_no = 0;
  bool header_seen = false;
  bool nanoseconds = false;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = Trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty()) continue;
    const size_t n = SplitFields(line, f);

    if (!header_seen) {
      header_seen = true;
      int64_t first = 0;
      const auto r = std::from_chars(f[0].data(), f[0].data() + f[0].size(), first);
      if (!f[0].empty() && r.ec == std::errc() && r.ptr == f[0].data() + f[0].size()) {
        return Error{Where(path, line_no) + ": no header line (the first line is data); "
                     "expected GPSTime,easting,northing,..."};
      }
      for (size_t c = 0; c < kPoseCsvColumns.size(); ++c) {
        if (c >= n || f[c] != kPoseCsvColumns[c]) {
          bool present = false;
          for (size_t k = 0; k < std::min(n, f.size()); ++k) present |= f[k] == kPoseCsvColumns[c];
          if (!present) {
            return Error{Where(path, line_no) + ": header is missing column '" +
                         std::string(kPoseCsvColumns[c]) + "' (expected " +
                         std::to_string(kPoseCsvColumns.size()) + " columns, found " +
                         std::to_string(n) + ")"};
          }
          return Error{Where(path, line_no) + ": header column " + std::to_string(c + 1) +
                       " is '" + (c < n ? std::string(f[c]) : std::string()) + "', expected '" +
                       std::string(kPoseCsvColumns[c]) + "'"};
        }
      }
      if (n != kPoseCsvColumns.size()) {
        return Error{Where(path, line_no) + ": header has " + std::to_string(n) +
                     " columns, expected 13"};
      }
      continue;
    }

    if (n != kPoseCsvColumns.size()) {
      std::string msg = Where(path, line_no) + ": row has " + std::to_string(n) +
                        " columns, expected 13";
      if (n < kPoseCsvColumns.size()) {
        msg += " (missing column " + std::to_string(n + 1) + " (" +
               std::string(kPoseCsvColumns[n]) + ") onwards)";
      }
      return Error{msg};
    }

    // GPSTime: an integer, microseconds or nanoseconds.
    int64_t t = 0;
    {
      const std::string_view s = f[0];
      const auto r = std::from_chars(s.data(), s.data() + s.size(), t);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || t < 0) {
        return Error{Where(path, line_no) + ": " + ColumnName(0) + ": '" + std::string(s) +
                     "' is not a non-negative integer timestamp"};
      }
    }
    const bool row_ns = t >= kPoseCsvNanosecondThreshold;
    if (poses.empty()) {
      nanoseconds = row_ns;
    } else if (row_ns != nanoseconds) {
      return Error{Where(path, line_no) + ": " + ColumnName(0) + ": '" + std::string(f[0]) +
                   "' is in " + (row_ns ? "nanoseconds" : "microseconds") +
                   " but the file's first row is in " +
                   (nanoseconds ? "nanoseconds" : "microseconds")};
    }
    const int64_t t_us = nanoseconds ? t / 1000 : t;

    double v[13];
    for (size_t c = 1; c < kPoseCsvColumns.size(); ++c) {
      const std::string_view s = f[c];
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v[c]);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size()) {
        return Error{Where(path, line_no) + ": " + ColumnName(c) + ": '" + std::string(s) +
                     "' is not a number"};
      }
      if (!std::isfinite(v[c])) {
        return Error{Where(path, line_no) + ": " + ColumnName(c) + ": '" + std::string(s) +
                     "' is not finite"};
      }
    }
    if (!poses.empty() && t_us <= poses.back().t_us) {
      return Error{Where(path, line_no) + ": " + ColumnName(0) + ": time " +
                   std::to_string(t_us) + " us does not increase (previous row " +
                   std::to_string(poses.back().t_us) + " us)"};
    }
    if (const std::string bad = ImplausibleField(v); !bad.empty()) {
      return Error{Where(path, line_no) + ": " + bad};
    }
    if (!poses.empty()) {
      const double jump_m =
          (Eigen::Vector3d(v[1], v[2], v[3]) - poses.back().T_enu_sensor.Translation()).norm();
      const double dt_s = double(t_us - poses.back().t_us) * 1e-6;
      if (jump_m > kMaxSpeedMps * dt_s) {
        return Error{Where(path, line_no) + ": the position jumps " + std::to_string(jump_m) +
                     " m in " + std::to_string(dt_s) + " s from the previous row (faster than " +
                     "100 m/s)"};
      }
    }

    PoseRecord p;
    p.t_us = t_us;
    p.roll_rad = v[7];
    p.pitch_rad = v[8];
    p.yaw_rad = v[9];
    p.T_enu_sensor = geometry::PoseFromBoreas(Eigen::Vector3d(v[1], v[2], v[3]), p.roll_rad,
                                              p.pitch_rad, p.yaw_rad);
    p.velocity_enu = Eigen::Vector3d(v[4], v[5], v[6]);
    p.angular_velocity_sensor = Eigen::Vector3d(v[12], v[11], v[10]);  // stored z, y, x
    poses.push_back(p);
  }
  return poses;
}

Status WritePoseCsv(std::span<const PoseRecord> poses, const std::filesystem::path& path) {
  std::string out;
  out.reserve(64 + poses.size() * 300);
  for (size_t c = 0; c < kPoseCsvColumns.size(); ++c) {
    if (c) out += ',';
    out += kPoseCsvColumns[c];
  }
  out += '\n';
  for (size_t i = 0; i < poses.size(); ++i) {
    const PoseRecord& p = poses[i];
    if (p.t_us < 0 || p.t_us >= kPoseCsvNanosecondThreshold) {
      return Error{path.string() + ": pose " + std::to_string(i) + " has time " +
                   std::to_string(p.t_us) + " us, outside [0, 1e17)"};
    }
    if (i > 0 && p.t_us <= poses[i - 1].t_us) {
      return Error{path.string() + ": pose " + std::to_string(i) + " time " +
                   std::to_string(p.t_us) + " us does not increase"};
    }
    double roll = p.roll_rad, pitch = p.pitch_rad, yaw = p.yaw_rad;
    const Eigen::Matrix3d C_stored =
        geometry::RotationFromBoreasRollPitchYaw(roll, pitch, yaw).Matrix();
    if ((C_stored - p.T_enu_sensor.Rotation().Matrix()).cwiseAbs().maxCoeff() > 1e-9) {
      const auto rpy = geometry::BoreasRollPitchYawFromRotation(p.T_enu_sensor.Rotation());
      roll = rpy.roll_rad;
      pitch = rpy.pitch_rad;
      yaw = rpy.yaw_rad;
    }
    const Eigen::Vector3d& r = p.T_enu_sensor.Translation();
    const double fields[12] = {r.x(),
                               r.y(),
                               r.z(),
                               p.velocity_enu.x(),
                               p.velocity_enu.y(),
                               p.velocity_enu.z(),
                               roll,
                               pitch,
                               yaw,
                               p.angular_velocity_sensor.z(),
                               p.angular_velocity_sensor.y(),
                               p.angular_velocity_sensor.x()};
    for (int k = 0; k < 12; ++k) {
      if (!std::isfinite(fields[k])) {
        return Error{path.string() + ": pose " + std::to_string(i) + " has a non-finite " +
                     std::string(kPoseCsvColumns[k + 1])};
      }
    }
    out += std::to_string(p.t_us);
    for (double v : fields) {
      out += ',';
      AppendDouble(out, v);
    }
    out += '\n';
  }
  return WriteFileAtomically(path, out);
}

PoseRecord PoseRecordFromTransform(int64_t t_us, const geometry::SE3& T_enu_sensor,
                                   const Eigen::Vector3d& velocity_enu,
                                   const Eigen::Vector3d& angular_velocity_sensor) {
  PoseRecord p;
  p.t_us = t_us;
  const auto rpy = geometry::BoreasRollPitchYawFromRotation(T_enu_sensor.Rotation());
  p.roll_rad = rpy.roll_rad;
  p.pitch_rad = rpy.pitch_rad;
  p.yaw_rad = rpy.yaw_rad;
  p.T_enu_sensor = geometry::PoseFromBoreas(T_enu_sensor.Translation(), p.roll_rad, p.pitch_rad,
                                            p.yaw_rad);
  p.velocity_enu = velocity_enu;
  p.angular_velocity_sensor = angular_velocity_sensor;
  return p;
}

}  // namespace whiteout::boreas
