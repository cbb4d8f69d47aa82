#include "sensors/radiate/radiate_lidar_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

namespace whiteout::radiate {

sensors::LidarModel RadiateLidarModel() {
  sensors::LidarModel m = sensors::SpinningLidarModel("Velodyne HDL-32E (RADIATE)", 32, 100000, 1.0);
  m.source = "RADIATE: 32 rings, 10 Hz; stamp = last packet (ROS velodyne driver)";
  m.max_range_m = 120.0;  // HDL-32E datasheet: up to 100 m; + 20 %
  return m;
}

Result<boreas::LidarScan> ReadVeloCsv(const std::filesystem::path& csv, int64_t stamp_us,
                                      const sensors::LidarModel& model) {
  const std::string file = csv.string();
  std::ifstream in(csv);
  if (!in) return Error{file + ": cannot open"};
  boreas::LidarScan scan;
  scan.stamp_us = stamp_us;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    double v[5];
    const char* p = line.c_str();
    int k = 0;
    for (; k < 5; ++k) {
      char* end = nullptr;
      errno = 0;
      v[k] = std::strtod(p, &end);
      if (end == p || errno == ERANGE || !std::isfinite(v[k])) {
        return Error{file + ":" + std::to_string(line_no) + ": field " + std::to_string(k + 1) +
                     " is not a finite number (want x,y,z,intensity,ring)"};
      }
      p = end;
      while (*p == ' ' || *p == '\t') ++p;
      if (k < 4) {
        if (*p != ',') {
          return Error{file + ":" + std::to_string(line_no) + ": " + std::to_string(k + 1) +
                       " fields, want 5 (x,y,z,intensity,ring)"};
        }
        ++p;
      }
    }
    if (*p != '\0') {
      return Error{file + ":" + std::to_string(line_no) + ": more than 5 fields (want x,y,z,intensity,ring)"};
    }
    boreas::LidarPoint pt;
    pt.x = float(v[0]);
    pt.y = float(v[1]);
    pt.z = float(v[2]);
    pt.intensity = float(v[3]);
    pt.laser_id = float(v[4]);
    scan.points.push_back(pt);
  }
  if (scan.points.empty()) return Error{file + ": no points"};
  if (model.point_time == sensors::LidarPointTime::kFromAzimuth)
    sensors::AssignPointTimesFromAzimuth(model, &scan);
  if (Status s = sensors::CheckLidarScan(scan, model, file); !s.ok()) return s.error();
  return scan;
}

}  // namespace whiteout::radiate
