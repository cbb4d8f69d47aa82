// What weather does to a 77 GHz radar: a little attenuation, and volume clutter from
// precipitation close to the sensor (wet snow worst). Fog barely matters at 77 GHz.
#pragma once

namespace whiteout::sim {

struct RadarWeather {
  double attenuation_db_per_km = 0.0;  // one-way specific attenuation
  double clutter_snr_db_at_1m = -100;  // volume backscatter, falls as 1/R^2
  double clutter_max_range_m = 30.0;

  bool HasClutter() const { return clutter_snr_db_at_1m > -60.0; }
};

// From precipitation rates (mm/h water equivalent) and fog extinction (1/m, at 905 nm).
// Rain: ITU-R P.838 power law near 77 GHz, gamma = 1.0 * R^0.72 dB/km. Dry snow attenuates
// an order of magnitude less than rain of the same water rate; wet snow more, and it is
// the strongest volume scatterer. Fog: about 0.4 dB/km per g/m^3 of liquid water, and
// MOR 50 m fog holds ~0.2 g/m^3, so it is nearly invisible to the radar.
RadarWeather RadarWeatherFor(double rain_mm_h, double snow_mm_h, double fog_alpha_per_m,
                             bool wet_snow = false);

}  // namespace whiteout::sim
