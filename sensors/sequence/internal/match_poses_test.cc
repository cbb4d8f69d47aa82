#include "sensors/sequence/internal/match_poses.h"

#include <doctest/doctest.h>

namespace whiteout::sensors::internal {
namespace {

std::vector<boreas::PoseRecord> Poses(std::initializer_list<int64_t> times) {
  std::vector<boreas::PoseRecord> out;
  for (int64_t t : times) {
    boreas::PoseRecord p;
    p.t_us = t;
    p.velocity_enu.x() = double(t);  // tag each row
    out.push_back(p);
  }
  return out;
}

TEST_CASE("each frame gets its own row; a 1 us truncation is tolerated") {
  const auto poses = Poses({100, 200000, 400001, 600000, 800000});
  const std::vector<int64_t> frames = {200000, 400000, 800000};
  const auto m = MatchPosesToFrames(poses, frames, "radar_poses.csv");
  REQUIRE(m.ok());
  REQUIRE(m->size() == 3);
  CHECK((*m)[0].t_us == 200000);
  CHECK((*m)[1].t_us == 400001);
  CHECK((*m)[1].velocity_enu.x() == 400001.0);
  CHECK((*m)[2].t_us == 800000);
}

TEST_CASE("a frame without a pose row names the source and the frame") {
  const auto poses = Poses({100000, 200000, 300000});
  for (int64_t missing : {int64_t{150000}, int64_t{50}, int64_t{900000}, int64_t{200006}}) {
    const std::vector<int64_t> frames = {100000, missing};
    const auto m = MatchPosesToFrames(poses, frames, "seq/applanix/lidar_poses.csv");
    CAPTURE(missing);
    REQUIRE_FALSE(m.ok());
    CHECK(m.error().message.find("seq/applanix/lidar_poses.csv: no pose within 5 us of frame " +
                                 std::to_string(missing)) != std::string::npos);
  }
  const std::vector<int64_t> frames = {1};
  CHECK_FALSE(MatchPosesToFrames({}, frames, "x").ok());
  CHECK(MatchPosesToFrames(poses, {}, "x")->empty());
}

}  // namespace
}  // namespace whiteout::sensors::internal
