#include "eval/internal/text_fields.h"

#include <doctest/doctest.h>

namespace whiteout::eval::internal {
namespace {

TEST_CASE("fields split on any run of blanks and ignore a trailing CR") {
  const auto f = SplitFields("  12\t3.5   -1e-3 \r");
  REQUIRE(f.size() == 3);
  CHECK(f[0] == "12");
  CHECK(f[1] == "3.5");
  CHECK(f[2] == "-1e-3");
  CHECK(SplitFields(" \t ").empty());
}

TEST_CASE("numbers parse only when the whole token is one finite number") {
  CHECK(ParseInt64("1628184886518266") == 1628184886518266);
  CHECK_FALSE(ParseInt64("16281848865e3").has_value());
  CHECK_FALSE(ParseInt64("12x").has_value());
  CHECK(ParseFiniteDouble("-2.5e-1") == -0.25);
  CHECK(ParseFiniteDouble("+1.5") == 1.5);
  CHECK_FALSE(ParseFiniteDouble("nan").has_value());
  CHECK_FALSE(ParseFiniteDouble("inf").has_value());
  CHECK_FALSE(ParseFiniteDouble("1.0.0").has_value());
  CHECK_FALSE(ParseFiniteDouble("").has_value());
}

}  // namespace
}  // namespace whiteout::eval::internal
