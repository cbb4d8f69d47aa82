#include "sim/weather/weather.h"

#include <doctest/doctest.h>

#include <cmath>

namespace whiteout::sim {
namespace {

TEST_CASE("ParseWeather accepts the four forms") {
  auto c = ParseWeather("clear");
  REQUIRE(c.ok());
  CHECK(c->clear());
  auto s = ParseWeather("snow:2.5");
  REQUIRE(s.ok());
  CHECK(s->snow_mm_h == 2.5);
  CHECK(s->rain_mm_h == 0);
  auto r = ParseWeather("rain:10");
  REQUIRE(r.ok());
  CHECK(r->rain_mm_h == 10);
  auto f = ParseWeather("fog:0.06");
  REQUIRE(f.ok());
  CHECK(f->fog_alpha == doctest::Approx(0.06));
  CHECK(Describe(*f).find("MOR 50 m") != std::string::npos);
}

TEST_CASE("ParseWeather rejects bad input with a clear message") {
  for (const char* bad : {"", "snow", "snow:", "snow:abc", "snow:-1", "snow:1e9", "hail:3",
                          "fog:2", "rain:3mm", "fog:nan"}) {
    auto w = ParseWeather(bad);
    CHECK_FALSE(w.ok());
    if (!w.ok()) CHECK(w.error().message.find("weather '") == 0);
  }
  CHECK(ParseWeather("hail:3").error().message.find("unknown kind 'hail'") != std::string::npos);
  CHECK(ParseWeather("snow:abc").error().message.find("not a number") != std::string::npos);
}

TEST_CASE("ParseBlockedSector") {
  auto b = ParseBlockedSector("-45:90");
  REQUIRE(b.ok());
  CHECK(b->from_deg == -45);
  CHECK(b->width_deg == 90);
  CHECK_FALSE(ParseBlockedSector("90").ok());
  CHECK_FALSE(ParseBlockedSector("a:90").ok());
  CHECK_FALSE(ParseBlockedSector("0:400").ok());
  CHECK(ParseBlockedSector("0:x").error().message.find("width_deg 'x' is not a number") !=
        std::string::npos);
}

TEST_CASE("LidarAzimuthBlocked wraps around") {
  Weather w;
  CHECK_FALSE(LidarAzimuthBlocked(w, 0.0));
  w.blocked_from_deg = 315;
  w.blocked_width_deg = 90;  // -45 .. +45 deg
  const double deg = M_PI / 180.0;
  CHECK(LidarAzimuthBlocked(w, 0.0));
  CHECK(LidarAzimuthBlocked(w, 44 * deg));
  CHECK(LidarAzimuthBlocked(w, -44 * deg));
  CHECK_FALSE(LidarAzimuthBlocked(w, 46 * deg));
  CHECK_FALSE(LidarAzimuthBlocked(w, -46 * deg));
  CHECK_FALSE(LidarAzimuthBlocked(w, M_PI));
}

}  // namespace
}  // namespace whiteout::sim
