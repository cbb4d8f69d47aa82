// One MulRan Navtech polar image (`sensor_data/radar/polar/<t_ns>.png`) as a
// boreas::RadarScan.
//
// The layout, from the dataset's own tools: MulRan's polar-to-Cartesian script
// (IRAP, "MulRan Copyright 2020", sensor_data/radar/polar/*.png) reads each image as
// `[range, theta] = size(polar_img)` and places pixel (r, t) at angle t * 2 pi / theta:
// a bare 8-bit image, range bins as rows (3360 x 0.05952 m for the CIR204-H) and
// azimuths as columns (400), evenly spaced, no per-azimuth metadata (unlike the
// Oxford/Boreas PNG's 11 bytes a row). Angle 0 is forward and the angle grows
// clockwise seen from above (the script draws t = 0 up and t = 90 deg to the right),
// the Navtech's turn, which is the Boreas radar frame's encoder direction (z down).
// The script's 1-based loop puts the first column at 0.9 deg, whiteout at 0: MulRan does
// not say which, so the radar's yaw is uncertain by one azimuth (0.9 deg), which
// `whiteout calibrate radar-lidar` on a MulRan drive with turns would show.
// MulRan's file player publishes the image with the file's stamp as the only time.
#pragma once

#include <cstdint>
#include <filesystem>

#include "core/base/result.h"
#include "sensors/boreas/radar_scan.h"
#include "sensors/model/sensor_model.h"

namespace whiteout::mulran {

// Reads the image and checks it against `model` (rows = num_bins, columns = num_azimuths).
// Azimuth i has angle i / M * 2 pi and time stamp_us + (i - (M/2 - 1)) * sweep / M: the
// file stamp is taken as the time of azimuth M/2 - 1, as a Boreas file's (MulRan documents
// no convention; mid-sweep halves the worst-case error). Errors name the file.
Result<boreas::RadarScan> ReadMulranPolarPng(const std::filesystem::path& png, int64_t stamp_us,
                                             const sensors::RadarModel& model);

// Writes a scan in MulRan's layout (range rows x azimuth columns, 8-bit) to `png`
// atomically; the per-azimuth times and encoders are not stored (the format has none).
Status WriteMulranPolarPng(const boreas::RadarScan& scan, const std::filesystem::path& png);

}  // namespace whiteout::mulran
