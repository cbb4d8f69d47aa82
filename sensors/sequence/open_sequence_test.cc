#include "sensors/sequence/open_sequence.h"

#include <doctest/doctest.h>

#include "tests/support/shared_data.h"
#include "tests/support/test_dir.h"

namespace whiteout::sensors {
namespace {

using testing::Contains;

TEST_CASE("OpenSequence detects the dataset of a folder") {
  auto radiate = OpenSequenceDescribed(testing::SharedDataPath("radiate-fog"));
  if (!radiate.ok()) FAIL(radiate.error().message);
  CHECK(radiate->layout == DatasetLayout::kRadiate);
  CHECK(radiate->sequence->FrameTimes(Sensor::kRadar).size() == 10);
  CHECK(Contains(radiate->radar_model, "0.173611 m"));
  CHECK(Contains(radiate->lidar_model, "32 rings"));

  auto boreas = OpenSequenceDescribed(testing::SharedDataPath("boreas-gt/boreas-2021-08-05-13-34"));
  if (!boreas.ok()) FAIL(boreas.error().message);
  CHECK(boreas->layout == DatasetLayout::kBoreas);
  CHECK(boreas->sequence->Name() == "boreas-2021-08-05-13-34");
  CHECK(Contains(boreas->radar_model, "Boreas default by date"));

  auto none = OpenSequenceDescribed(testing::FreshTestDir("open_sequence_empty"));
  REQUIRE_FALSE(none.ok());
  CHECK(Contains(none.error().message, "not a dataset folder whiteout reads"));
  CHECK_FALSE(OpenSequenceDescribed(testing::FreshTestDir("open_sequence_x") / "absent").ok());
  // The drop-in form returns the Sequence alone.
  auto plain = OpenSequence(testing::SharedDataPath("radiate-fog"));
  REQUIRE(plain.ok());
  CHECK((*plain)->FrameTimes(Sensor::kLidar).size() == 21);
}

}  // namespace
}  // namespace whiteout::sensors
