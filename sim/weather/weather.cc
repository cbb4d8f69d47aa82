#include "sim/weather/weather.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace whiteout::sim {
namespace {

// context names the input, e.g. "weather 'snow:x'".
Result<double> ParseNumber(std::string_view text, std::string_view what, const std::string& context) {
  double v = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(begin, end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v)) {
    return Error{context + ": " + std::string(what) + " '" + std::string(text) +
                 "' is not a number"};
  }
  return v;
}

}  // namespace

Result<Weather> ParseWeather(std::string_view text) {
  const std::string whole(text);
  if (text == "clear") return Weather{};
  const size_t colon = text.find(':');
  if (colon == std::string_view::npos) {
    return Error{"weather '" + whole + "': expected clear, snow:<mm/h>, rain:<mm/h> or fog:<alpha>"};
  }
  const std::string_view kind = text.substr(0, colon);
  const std::string_view value = text.substr(colon + 1);
  Weather w;
  if (kind == "snow" || kind == "rain") {
    auto v = ParseNumber(value, "rate", "weather '" + whole + "'");
    if (!v.ok()) return v.error();
    if (*v < 0 || *v > 100) {
      return Error{"weather '" + whole + "': rate must be in [0, 100] mm/h"};
    }
    (kind == "snow" ? w.snow_mm_h : w.rain_mm_h) = *v;
    return w;
  }
  if (kind == "fog") {
    auto v = ParseNumber(value, "alpha", "weather '" + whole + "'");
    if (!v.ok()) return v.error();
    if (*v < 0 || *v > 1) return Error{"weather '" + whole + "': fog alpha must be in [0, 1] 1/m"};
    w.fog_alpha = *v;
    return w;
  }
  return Error{"weather '" + whole + "': unknown kind '" + std::string(kind) +
               "' (expected clear, snow, rain or fog)"};
}

Result<BlockedSector> ParseBlockedSector(std::string_view text) {
  const std::string whole(text);
  const size_t colon = text.find(':');
  if (colon == std::string_view::npos) {
    return Error{"blocked sector '" + whole + "': expected <from_deg>:<width_deg>"};
  }
  const std::string context = "blocked sector '" + whole + "'";
  auto from = ParseNumber(text.substr(0, colon), "from_deg", context);
  if (!from.ok()) return from.error();
  auto width = ParseNumber(text.substr(colon + 1), "width_deg", context);
  if (!width.ok()) return width.error();
  if (*width < 0 || *width > 360) {
    return Error{"blocked sector '" + whole + "': width_deg must be in [0, 360]"};
  }
  return BlockedSector{*from, *width};
}

bool LidarAzimuthBlocked(const Weather& weather, double azimuth_rad) {
  if (weather.blocked_width_deg <= 0) return false;
  if (weather.blocked_width_deg >= 360) return true;
  double d = azimuth_rad * 180.0 / M_PI - weather.blocked_from_deg;
  d = std::fmod(d, 360.0);
  if (d < 0) d += 360.0;
  return d < weather.blocked_width_deg;
}

std::string Describe(const Weather& w) {
  char buf[160];
  std::string s;
  if (w.snow_mm_h > 0) std::snprintf(buf, sizeof buf, "snow %.3g mm/h", w.snow_mm_h), s += buf;
  if (w.rain_mm_h > 0) {
    std::snprintf(buf, sizeof buf, "%srain %.3g mm/h", s.empty() ? "" : ", ", w.rain_mm_h);
    s += buf;
  }
  if (w.fog_alpha > 0) {
    std::snprintf(buf, sizeof buf, "%sfog alpha %.3g 1/m (MOR %.0f m)", s.empty() ? "" : ", ",
                  w.fog_alpha, std::log(20.0) / w.fog_alpha);
    s += buf;
  }
  if (s.empty()) s = "clear";
  if (w.blocked_width_deg > 0) {
    std::snprintf(buf, sizeof buf, ", lidar blocked %.0f..%.0f deg", w.blocked_from_deg,
                  w.blocked_from_deg + w.blocked_width_deg);
    s += buf;
  }
  return s;
}

}  // namespace whiteout::sim
