#include "sim/radar/radar_weather.h"

#include <algorithm>
#include <cmath>

namespace whiteout::sim {

RadarWeather RadarWeatherFor(double rain_mm_h, double snow_mm_h, double fog_alpha_per_m,
                             bool wet_snow) {
  RadarWeather w;
  rain_mm_h = std::max(0.0, rain_mm_h);
  snow_mm_h = std::max(0.0, snow_mm_h);
  fog_alpha_per_m = std::max(0.0, fog_alpha_per_m);
  const double rain_db = rain_mm_h > 0 ? 1.0 * std::pow(rain_mm_h, 0.72) : 0.0;
  const double snow_db = snow_mm_h > 0 ? (wet_snow ? 2.0 : 0.1) * std::pow(snow_mm_h, 0.8) : 0.0;
  // MOR = 3 / alpha (m); liquid water content from the Eldridge relation
  // MOR_km = 0.024 / LWC^0.65  =>  LWC = (0.024 / MOR_km)^(1/0.65) g/m^3.
  double fog_db = 0.0;
  if (fog_alpha_per_m > 0) {
    const double mor_km = 3.0 / fog_alpha_per_m / 1000.0;
    fog_db = 0.4 * std::pow(0.024 / mor_km, 1.0 / 0.65);
  }
  w.attenuation_db_per_km = rain_db + snow_db + fog_db;
  // Volume clutter relative to the noise floor at 1 m: grows ~ with rate^0.7 (drop or
  // flake count times size); wet flakes scatter like big drops.
  const double rate_equiv = rain_mm_h + (wet_snow ? 6.0 : 1.0) * snow_mm_h;
  if (rate_equiv > 0) w.clutter_snr_db_at_1m = 12.0 + 7.0 * std::log10(rate_equiv);
  w.clutter_max_range_m = 30.0;
  return w;
}

}  // namespace whiteout::sim
