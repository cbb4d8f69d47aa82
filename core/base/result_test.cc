#include "core/base/result.h"

#include <doctest/doctest.h>

namespace whiteout {
namespace {

Result<int> ParsePositive(int v) {
  if (v <= 0) return Error{"value " + std::to_string(v) + " is not positive"};
  return v;
}

TEST_CASE("Result carries either a value or an error message") {
  const auto good = ParsePositive(3);
  REQUIRE(good.ok());
  CHECK(*good == 3);
  const auto bad = ParsePositive(-1);
  CHECK_FALSE(bad.ok());
  CHECK(bad.error().message == "value -1 is not positive");
  const Status s = Ok{};
  CHECK(s.ok());
}

}  // namespace
}  // namespace whiteout
