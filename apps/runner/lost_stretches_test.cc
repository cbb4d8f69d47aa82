#include "apps/runner/lost_stretches.h"

#include <doctest/doctest.h>

namespace whiteout::runner {
namespace {

std::vector<int64_t> Stamps(size_t n) {  // 10 Hz
  std::vector<int64_t> s;
  for (size_t i = 0; i < n; ++i) s.push_back(1'000'000 + 100'000 * static_cast<int64_t>(i));
  return s;
}

TEST_CASE("lost stretches are counted after the first localization, with their length") {
  //                          0  1  2  3  4  5  6  7  8  9
  const std::vector<bool> l{0, 0, 1, 1, 0, 0, 0, 1, 1, 0};
  const LostStretchSummary s = FindLostStretches(l, Stamps(l.size()));
  CHECK(s.seconds_to_first == doctest::Approx(0.2));
  REQUIRE(s.stretches.size() == 2);
  CHECK(s.stretches[0].first_frame == 4);
  CHECK(s.stretches[0].num_frames == 3);
  CHECK(s.stretches[0].recovered);
  CHECK(s.stretches[0].seconds == doctest::Approx(0.4));  // frame 3 to frame 7
  CHECK_FALSE(s.stretches[1].recovered);                  // the drive ended lost
  CHECK(s.longest_seconds() == doctest::Approx(0.4));
  CHECK_FALSE(s.all_recovered());
  CHECK(s.Describe() ==
        "first localized after 0.20 s; 2 lost stretches, longest 0.40 s, lost at the end of "
        "the drive");
}

TEST_CASE("a repeat that never localizes, or never loses the map, says so") {
  CHECK(FindLostStretches({0, 0, 0}, Stamps(3)).Describe() == "never localized");
  const LostStretchSummary s = FindLostStretches({1, 1, 1}, Stamps(3));
  CHECK(s.stretches.empty());
  CHECK(s.all_recovered());
  CHECK(s.Describe() == "first localized after 0.00 s; never lost after");
  CHECK(FindLostStretches({}, {}).Describe() == "never localized");
}

}  // namespace
}  // namespace whiteout::runner
