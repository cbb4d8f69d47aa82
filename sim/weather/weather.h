// The weather of a simulated drive, shared by the lidar and radar models, and parsing of
// its command-line forms.
#pragma once

#include <string>
#include <string_view>

#include "core/base/result.h"

namespace whiteout::sim {

struct Weather {
  double snow_mm_h = 0;  // snowfall rate (liquid water equivalent), mm/h
  double rain_mm_h = 0;  // rainfall rate, mm/h
  double fog_alpha = 0;  // fog extinction coefficient, 1/m (MOR = ln(20) / alpha)
  // Lidar window blockage (ice/snow on the window): azimuths in
  // [blocked_from_deg, blocked_from_deg + blocked_width_deg) of the lidar frame
  // (azimuth = atan2(y, x), counter-clockwise from +x) return nothing.
  double blocked_from_deg = 0;
  double blocked_width_deg = 0;

  bool clear() const { return snow_mm_h <= 0 && rain_mm_h <= 0 && fog_alpha <= 0; }
};

struct BlockedSector {
  double from_deg = 0;
  double width_deg = 0;
};

// `clear`, `snow:<mm/h>`, `rain:<mm/h>` or `fog:<alpha 1/m>`; rates in [0, 100] mm/h,
// alpha in [0, 1] 1/m. The blockage fields are left at zero.
Result<Weather> ParseWeather(std::string_view text);

// `<from_deg>:<width_deg>`, width in [0, 360].
Result<BlockedSector> ParseBlockedSector(std::string_view text);

// True if the lidar azimuth (radians, any range) falls in the blocked sector.
bool LidarAzimuthBlocked(const Weather& weather, double azimuth_rad);

// Short description, e.g. "snow 2.5 mm/h, blocked 30..120 deg".
std::string Describe(const Weather& weather);

}  // namespace whiteout::sim
