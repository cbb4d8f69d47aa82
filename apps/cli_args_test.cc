#include "apps/cli_args.h"

#include <doctest/doctest.h>

namespace whiteout::apps {
namespace {

const std::vector<OptionSpec> kSpecs = {
    {"sequence", true, true, "folder"}, {"sensor", true, false, "lidar|radar"},
    {"verbose", false, false, "talk"}};

Result<CliArgs> ParseOf(std::vector<std::string> words) {
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  return CliArgs::Parse(static_cast<int>(argv.size()), argv.data(), kSpecs);
}

TEST_CASE("options with values, inline values and flags") {
  auto a = ParseOf({"odometry", "--sequence", "/x", "--sensor=radar", "--verbose"});
  REQUIRE(a.ok());
  CHECK(*a->Get("sequence") == "/x");
  CHECK(a->GetOr("sensor", "lidar") == "radar");
  CHECK(a->Has("verbose"));
}

TEST_CASE("bad command lines name the option") {
  CHECK(ParseOf({"odometry"}).error().message.find("--sequence is required") !=
        std::string::npos);
  CHECK(ParseOf({"odometry", "--sequence"}).error().message.find("needs a value") !=
        std::string::npos);
  CHECK(ParseOf({"odometry", "--sequence", "a", "--bogus", "1"}).error().message.find(
            "unknown option --bogus") != std::string::npos);
  CHECK(ParseOf({"odometry", "--sequence", "a", "stray"}).error().message.find("stray") !=
        std::string::npos);
  CHECK(ParseOf({"odometry", "--sequence", "a", "--sequence", "b"}).error().message.find(
            "given twice") != std::string::npos);
}

TEST_CASE("numbers are checked") {
  auto a = ParseOf({"odometry", "--sequence", "12x", "--sensor", "3.5"});
  REQUIRE(a.ok());
  CHECK(a->GetDouble("sensor", 0).value() == 3.5);
  CHECK_FALSE(a->GetInt("sequence", 0).ok());
  CHECK(a->GetInt("missing", 7).value() == 7);
}

}  // namespace
}  // namespace whiteout::apps
