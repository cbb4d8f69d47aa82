// Configuration of the per-azimuth radar target detector (CFAR family + peak detection).
#pragma once

namespace whiteout::radar {

// How the clutter statistic Z is formed from the two training windows either side of the
// cell under test.
enum class CfarStatistic {
  kCellAveraging,  // CA-CFAR: mean over both windows
  kGreatestOf,     // GO-CFAR: the larger of the left and right window means
};

// Defaults are the paper's configuration (BFAR of Alhashimi et al. with the GO statistic).
// The threshold is T = a * Z + b on power normalized to [0, 1]; b = 0 gives classic CFAR,
// b > 0 is BFAR (the bound keeps the false alarm count finite over a quiet noise floor).
//
// Window interpretation ("window 101 bins, 5 guard bins"): the training window spans
// window_bins cells centred on the cell under test, i.e. (window_bins - 1) / 2 = 50
// training cells each side; guard_bins = 5 extra cells each side separate them from the
// cell under test. So bin j is compared against bins [j-55, j-6] and [j+6, j+55]. This is
// how BFAR and the paper's implementation read the pair (width, guard).
// The range resolution (m per bin) the paper's window and guard were tuned for: the
// Boreas Navtech CIR304-H before the 2021-09 upgrade.
inline constexpr double kReferenceResolutionM = 0.0596;

struct RadarDetectConfig {
  CfarStatistic statistic = CfarStatistic::kGreatestOf;
  int window_bins = 101;  // odd; total training span including the cell under test
  int guard_bins = 5;     // per side
  double a = 1.0;         // multiplier on the clutter statistic
  double b = 0.09;        // additive bound, in normalized power
  double min_range_m = 2.0;
  double max_range_m = 80.0;
  // The bin size window_bins and guard_bins are counted in. The detector rescales them to
  // each scan's own resolution_m, so that they keep their length in metres on any sensor
  // (on RADIATE's 0.173611 m bins the unscaled 101-bin window would span 17.5 m instead of
  // the paper's 6 m). 0 applies the bin counts as they are.
  double window_resolution_m = kReferenceResolutionM;

  int TrainingBinsPerSide() const { return window_bins > 1 ? (window_bins - 1) / 2 : 1; }
};

// Keeps the window and guard the same length in metres on a sensor with another bin size
// (e.g. RADIATE's 0.173611 m). Window stays odd and at least 3 bins, guard at least 0.
// The result counts its bins at `resolution_m` (window_resolution_m = resolution_m), so the
// detector does not scale it again.
RadarDetectConfig ScaledToResolution(const RadarDetectConfig& config, double resolution_m,
                                     double reference_resolution_m = kReferenceResolutionM);

}  // namespace whiteout::radar
