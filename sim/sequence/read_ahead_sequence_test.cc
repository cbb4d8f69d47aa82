#include "sim/sequence/read_ahead_sequence.h"

#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "sensors/sequence/write_sequence.h"
#include "sim/sequence/simulated_sequence.h"
#include "tests/support/shared_data.h"

namespace whiteout::sim {
namespace {

namespace fs = std::filesystem;
using sensors::Sensor;

// A short synthetic street with traffic (each frame commits its own Embree scene of the
// moving agents, also from several threads at once): four lidar and three radar frames.
std::unique_ptr<SimulatedSequence> TrafficSequence() {
  auto calib = LoadBoreasCalibration(testing::SharedDataPath("boreas-calib"));
  REQUIRE(calib.ok());
  SyntheticRouteConfig rc;
  rc.waypoints_en = {{0, 0}, {20, 0}, {40, 3}};
  rc.cruise_speed_mps = 8;
  rc.accel_mps2 = 4;
  rc.calibration = *calib;
  auto route = MakeSyntheticRoute(rc);
  REQUIRE_MESSAGE(route.ok(), route.error().message);
  route->lidar_times_us.resize(4);
  route->radar_times_us.resize(3);
  SimulationOptions o;
  o.seed = 11;
  o.traffic = true;
  o.lidar.firings_per_revolution = 450;
  o.radar.num_bins = 1680;  // 100 m
  auto seq = SimulatedSequence::Create(std::move(*route), o);
  REQUIRE_MESSAGE(seq.ok(), seq.error().message);
  return std::move(*seq);
}

bool SameLidar(const boreas::LidarScan& a, const boreas::LidarScan& b) {
  return a.stamp_us == b.stamp_us && a.points.size() == b.points.size() &&
         std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(a.points[0])) == 0;
}

bool SameRadar(const boreas::RadarScan& a, const boreas::RadarScan& b) {
  return a.stamp_us == b.stamp_us && a.power == b.power && a.azimuth_times_us == b.azimuth_times_us &&
         a.encoder == b.encoder && a.valid == b.valid;
}

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

fs::path TempDir(const std::string& name) {
  const char* tmp = std::getenv("TEST_TMPDIR");
  const fs::path dir = fs::path(tmp ? tmp : "/tmp") / name;
  fs::remove_all(dir);
  return dir;
}

TEST_CASE("frames read ahead on 1 or 2 threads are the bytes rendered one at a time on one core") {
  auto seq = TrafficSequence();
  REQUIRE(seq->traffic() != nullptr);
  std::vector<boreas::LidarScan> lidar;
  std::vector<boreas::RadarScan> radar;
  {
    // The reference: one frame at a time, and each frame's own loops on one thread.
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    for (size_t i = 0; i < seq->FrameTimes(Sensor::kLidar).size(); ++i) {
      auto s = seq->Lidar(i);
      REQUIRE(s.ok());
      lidar.push_back(std::move(*s));
    }
    for (size_t i = 0; i < seq->FrameTimes(Sensor::kRadar).size(); ++i) {
      auto s = seq->Radar(i);
      REQUIRE(s.ok());
      radar.push_back(std::move(*s));
    }
  }
  REQUIRE(lidar[0].points.size() > 1000);
  for (int threads : {1, 2, 3}) {
    CAPTURE(threads);
    const ReadAheadSequence ahead(*seq, threads, /*depth=*/threads + 1);
    CHECK(ahead.threads() == threads);
    for (size_t i = 0; i < lidar.size(); ++i) {
      auto s = ahead.Lidar(i);
      REQUIRE(s.ok());
      CHECK(SameLidar(*s, lidar[i]));
    }
    for (size_t i = 0; i < radar.size(); ++i) {
      auto s = ahead.Radar(i);
      REQUIRE(s.ok());
      CHECK(SameRadar(*s, radar[i]));
    }
  }
  SUBCASE("out of order: backwards, skipping, and past the end") {
    const ReadAheadSequence ahead(*seq, 2);
    auto r2 = ahead.Radar(2);
    auto l1 = ahead.Lidar(1);
    auto r0 = ahead.Radar(0);
    auto l3 = ahead.Lidar(3);
    REQUIRE(r2.ok());
    REQUIRE(l1.ok());
    REQUIRE(r0.ok());
    REQUIRE(l3.ok());
    CHECK(SameRadar(*r2, radar[2]));
    CHECK(SameLidar(*l1, lidar[1]));
    CHECK(SameRadar(*r0, radar[0]));
    CHECK(SameLidar(*l3, lidar[3]));
    CHECK_FALSE(ahead.Lidar(4).ok());
    CHECK_FALSE(ahead.Radar(3).ok());
  }
  SUBCASE("a folder written through it is the same bytes as one written directly") {
    const fs::path direct = TempDir("direct"), ahead_dir = TempDir("ahead");
    REQUIRE(sensors::WriteSequence(*seq, direct / seq->Name()).ok());
    {
      const ReadAheadSequence ahead(*seq, 2);
      REQUIRE(sensors::WriteSequence(ahead, ahead_dir / seq->Name()).ok());
    }
    int files = 0;
    for (const auto& e : fs::recursive_directory_iterator(direct)) {
      if (!e.is_regular_file()) continue;
      const fs::path rel = fs::relative(e.path(), direct);
      CAPTURE(rel.string());
      REQUIRE(fs::exists(ahead_dir / rel));
      CHECK(Bytes(e.path()) == Bytes(ahead_dir / rel));
      ++files;
    }
    CHECK(files >= 4 + 3 + 2);  // the frames and both pose files
  }
}

}  // namespace
}  // namespace whiteout::sim
