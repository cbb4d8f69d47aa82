#include "eval/report/run_log.h"

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>

namespace whiteout::eval::report {
namespace {

std::filesystem::path WriteLog(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(std::getenv("TEST_TMPDIR")) / name;
  std::ofstream(path) << text;
  return path;
}

TEST_CASE("frame times come from the commands' own output lines") {
  auto odo = OdometryMsPerFrame(WriteLog(
      "odo.log", "69 lidar frames, 0 not registered; preprocessing 12.5 ms, CT-ICP 20.0 ms, map "
                 "2.5 ms a frame\nwrote a and b\n"));
  REQUIRE(odo.ok());
  CHECK(*odo == doctest::Approx(35.0));
  auto loc = LocalizationMsPerFrame(
      WriteLog("loc.log", "radar-to-lidar: 40 of 45 frames localized (61.2 ms a frame)\n"));
  REQUIRE(loc.ok());
  CHECK(*loc == doctest::Approx(61.2));
}

TEST_CASE("a log without the line, or no log, is an error naming the file") {
  auto bad = OdometryMsPerFrame(WriteLog("bad.log", "odometry: something failed\n"));
  REQUIRE(!bad.ok());
  CHECK(bad.error().message.find("bad.log") != std::string::npos);
  auto none = LocalizationMsPerFrame("/nonexistent/x.log");
  REQUIRE(!none.ok());
  CHECK(none.error().message.find("/nonexistent/x.log") != std::string::npos);
}

}  // namespace
}  // namespace whiteout::eval::report
