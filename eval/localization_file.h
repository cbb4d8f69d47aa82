// The Boreas devkit's metric-localization submission: one line per live frame,
// `t_test t_ref` (microseconds) then the 12 row-major values of the top 3x4 of T_s1_s2
// (s1 = sensor frame of the map vertex stamped t_ref, s2 = live sensor frame at t_test),
// optionally followed by the 36 row-major values of the 6x6 inverse covariance of the
// estimate, ordered [rho; phi] (translation first). One file per test sequence.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <vector>

#include "core/base/result.h"
#include "core/geometry/se3.h"

namespace whiteout::eval {

struct LocalizationEstimate {
  int64_t t_test_us = 0;
  int64_t t_ref_us = 0;
  geometry::SE3 T_s1_s2;
  std::optional<geometry::Matrix6d> information;  // inverse covariance, when submitted
};

// Errors name the file and line: a line with other than 14 or 50 fields, a field that is
// not a finite number, a 3x3 block that is not a rotation, test times not increasing,
// some lines with a covariance and others without, or no lines at all.
Result<std::vector<LocalizationEstimate>> ReadLocalizationFile(const std::filesystem::path& path);

// Writes the 36 information values when every estimate has them (round-trip precision,
// temp file then rename); mixing estimates with and without is an error.
Status WriteLocalizationFile(const std::filesystem::path& path,
                             std::span<const LocalizationEstimate> estimates);

}  // namespace whiteout::eval
