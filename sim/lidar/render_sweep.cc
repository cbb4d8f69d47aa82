// Debugging view of the simulator: one sweep along the real route, written as a bird's-eye
// PNG (height-coloured, 0.1 m/px, 120 m square) and a range image (laser x firing).
// usage: render_sweep <lidar_poses.csv> <pose index> <weather> <out prefix> [winter]
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sensors/boreas/pose_csv.h"
#include "sim/lidar/alpha_prime.h"
#include "sim/lidar/lidar_simulator.h"
#include "sim/weather/weather.h"
#include "sim/world/world.h"

int main(int argc, char** argv) {
  using namespace whiteout;
  if (argc < 5) {
    std::fprintf(stderr, "usage: render_sweep <lidar_poses.csv> <pose index> <weather> <out prefix> [winter]\n");
    return 2;
  }
  auto poses = boreas::ReadPoseCsv(argv[1]);
  if (!poses.ok()) return std::fprintf(stderr, "%s\n", poses.error().message.c_str()), 1;
  auto weather = sim::ParseWeather(argv[3]);
  if (!weather.ok()) return std::fprintf(stderr, "%s\n", weather.error().message.c_str()), 1;
  const size_t idx = std::min(poses->size() - 1, static_cast<size_t>(std::atol(argv[2])));
  sim::WorldConfig wc;
  wc.origin_enu = (*poses)[idx].T_enu_sensor.Translation();
  if (argc > 5) wc.season = sim::Season::kWinter;
  // Only the stretch around the sweep: +-300 poses.
  for (size_t i = idx > 300 ? idx - 300 : 0; i < std::min(poses->size(), idx + 300); ++i) {
    wc.centerline_enu.push_back((*poses)[i].T_enu_sensor.Translation());
  }
  auto world = sim::World::Build(wc);
  if (!world.ok()) return std::fprintf(stderr, "%s\n", world.error().message.c_str()), 1;
  sim::LidarConfig lc;
  lc.weather = *weather;
  sim::LidarSimulator lidar(**world, lc);
  const geometry::SE3 T_local_enu(geometry::SO3(), -wc.origin_enu);
  const geometry::SE3 T = T_local_enu * (*poses)[idx].T_enu_sensor;
  const auto scan = lidar.Sweep((*poses)[idx].t_us, [&](double) { return T; }, 1);
  const std::string prefix = argv[4];
  cv::Mat bev(1200, 1200, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat range_img(sim::kAlphaPrimeLasers * 2, lc.firings_per_revolution, CV_8UC1, cv::Scalar(0));
  for (const auto& p : scan.points) {
    const int u = static_cast<int>(600 + p.x * 10), v = static_cast<int>(600 - p.y * 10);
    if (u >= 0 && u < 1200 && v >= 0 && v < 1200) {
      const double h = std::clamp((p.z + 2.5) / 8.0, 0.0, 1.0);
      bev.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uchar>(255 * (1 - h)), 80, static_cast<uchar>(255 * h));
    }
    const double az = std::atan2(p.y, p.x);
    const int col = std::clamp(static_cast<int>((M_PI - az) / (2 * M_PI) * lc.firings_per_revolution), 0,
                               lc.firings_per_revolution - 1);
    const int row = 2 * (sim::kAlphaPrimeLasers - 1 - static_cast<int>(p.laser_id));
    const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    const uchar val = static_cast<uchar>(std::clamp(255.0 - 255.0 * std::log(r) / std::log(300.0), 1.0, 255.0));
    range_img.at<uchar>(row, col) = range_img.at<uchar>(row + 1, col) = val;
  }
  cv::imwrite(prefix + "_bev.png", bev);
  cv::imwrite(prefix + "_range.png", range_img);
  std::printf("%zu points, %s; wrote %s_bev.png and %s_range.png\n", scan.points.size(),
              sim::Describe(*weather).c_str(), prefix.c_str(), prefix.c_str());
  return 0;
}
