#include "sim/route/internal/gt_files.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "core/geometry/boreas_convention.h"

namespace whiteout::sim::internal {

Result<std::vector<boreas::PoseRecord>> ReadPoseCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return Error{path.string() + ": cannot open pose CSV"};
  std::string line;
  if (!std::getline(in, line) || line.rfind("GPSTime", 0) != 0)
    return Error{path.string() + ": missing the GPSTime,... header line"};
  std::vector<boreas::PoseRecord> out;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    double f[13];
    long long t_raw = 0;
    const char* p = line.c_str();
    char* end = nullptr;
    t_raw = std::strtoll(p, &end, 10);
    if (end == p || *end != ',')
      return Error{path.string() + ":" + std::to_string(line_no) + ": bad GPSTime"};
    p = end + 1;
    for (int k = 1; k < 13; ++k) {
      f[k] = std::strtod(p, &end);
      if (end == p || !std::isfinite(f[k]) || (k < 12 && *end != ','))
        return Error{path.string() + ":" + std::to_string(line_no) + ": bad or missing column " +
                     std::to_string(k + 1) + " (13 expected)"};
      p = end + 1;
    }
    boreas::PoseRecord r;
    // 19 digits: nanoseconds (the 2021-08-05 radar file); 16: microseconds.
    r.t_us = t_raw > 100000000000000000LL ? t_raw / 1000 : t_raw;
    r.roll_rad = f[7];
    r.pitch_rad = f[8];
    r.yaw_rad = f[9];
    r.T_enu_sensor = geometry::PoseFromBoreas({f[1], f[2], f[3]}, f[7], f[8], f[9]);
    r.velocity_enu = {f[4], f[5], f[6]};
    r.angular_velocity_sensor = {f[12], f[11], f[10]};
    out.push_back(r);
  }
  if (out.size() < 2) return Error{path.string() + ": fewer than two pose rows"};
  return out;
}

Result<geometry::SE3> ReadTransform(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return Error{path.string() + ": cannot open transform file"};
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) {
    if (!(in >> m(i / 4, i % 4)))
      return Error{path.string() + ": expected 16 numbers (4x4 row major), read " +
                   std::to_string(i)};
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-2)
    return Error{path.string() + ": rotation block is not orthonormal"};
  return geometry::SE3::FromMatrix(m);
}

}  // namespace whiteout::sim::internal
