#include "apps/runner/odometry_config.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>

namespace whiteout::runner {
namespace {

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const char* t = std::getenv("TEST_TMPDIR");
  const auto path = std::filesystem::path(t ? t : "/tmp") / name;
  std::ofstream(path) << text;
  return path;
}

TEST_CASE("bad preprocessing values are refused at load time, naming the file") {
  auto lidar = LoadOdometryConfig(sensors::Sensor::kLidar,
                                  WriteTemp("lidar.yaml", "lidar_preprocess:\n  voxel_size_m: -1\n"));
  REQUIRE_FALSE(lidar.ok());
  CHECK(lidar.error().message.find("lidar.yaml: lidar preprocessing config: voxel_size_m") !=
        std::string::npos);
  auto radar = LoadOdometryConfig(sensors::Sensor::kRadar,
                                  WriteTemp("radar.yaml", "radar_detect:\n  window_bins: 1\n"));
  REQUIRE_FALSE(radar.ok());
  CHECK(radar.error().message.find("radar.yaml: radar detector config: window_bins") !=
        std::string::npos);
  CHECK(LoadOdometryConfig(sensors::Sensor::kLidar, std::nullopt).ok());
  CHECK(LoadOdometryConfig(sensors::Sensor::kRadar, std::nullopt).ok());
}

}  // namespace
}  // namespace whiteout::runner
