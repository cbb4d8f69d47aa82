#include "sensors/radar/cfar.h"

#include <algorithm>

namespace whiteout::radar {

void DetectProfilePeaks(const uint8_t* power, int num_bins, int first_bin, int last_bin,
                        const RadarDetectConfig& config, int32_t* prefix, std::vector<RangePeak>* peaks) {
  first_bin = std::max(first_bin, 0);
  last_bin = std::min(last_bin, num_bins - 1);
  if (num_bins <= 0 || first_bin > last_bin) return;

  // Integer prefix sums: window sums are exact and O(1) per cell.
  prefix[0] = 0;
  for (int j = 0; j < num_bins; ++j) prefix[j + 1] = prefix[j] + power[j];

  const int w = config.TrainingBinsPerSide();
  const int g = std::max(config.guard_bins, 0);
  const bool greatest_of = config.statistic == CfarStatistic::kGreatestOf;
  // Work in raw 0..255 units: p/255 > a * Z/255 + b  <=>  p > a * Z + 255 b.
  const float a = static_cast<float>(config.a);
  const float b255 = static_cast<float>(config.b * 255.0);
  const float inv_w = 1.0f / static_cast<float>(w);

  double run_sum = 0.0;
  int run_count = 0;
  int run_max = 0;
  auto close_run = [&]() {
    if (run_count == 0) return;
    peaks->push_back(RangePeak{run_sum / run_count, static_cast<float>(run_max) / 255.0f});
    run_sum = 0.0;
    run_count = 0;
    run_max = 0;
  };

  for (int j = first_bin; j <= last_bin; ++j) {
    const int l0 = j - g - w, l1 = j - g;          // left window  [l0, l1)
    const int r0 = j + g + 1, r1 = j + g + w + 1;  // right window [r0, r1)
    float stat;
    if (l0 >= 0 && r1 <= num_bins) {
      // Interior: both windows complete (the common case, no clipping or division).
      const int left = prefix[l1] - prefix[l0];
      const int right = prefix[r1] - prefix[r0];
      stat = greatest_of ? static_cast<float>(std::max(left, right)) * inv_w
                         : static_cast<float>(left + right) * (0.5f * inv_w);
    } else {
      const int cl0 = std::max(l0, 0), cl1 = std::max(l1, 0);
      const int cr0 = std::min(r0, num_bins), cr1 = std::min(r1, num_bins);
      const int nl = cl1 - cl0, nr = cr1 - cr0;
      if (nl + nr <= 0) {
        close_run();
        continue;
      }
      const float left = static_cast<float>(prefix[cl1] - prefix[cl0]);
      const float right = static_cast<float>(prefix[cr1] - prefix[cr0]);
      if (greatest_of) {
        const float ml = nl > 0 ? left / nl : 0.0f;
        const float mr = nr > 0 ? right / nr : 0.0f;
        stat = std::max(ml, mr);
      } else {
        stat = (left + right) / static_cast<float>(nl + nr);
      }
    }
    const int p = power[j];
    if (static_cast<float>(p) > a * stat + b255) {
      run_sum += j;
      ++run_count;
      run_max = std::max(run_max, p);
    } else {
      close_run();
    }
  }
  close_run();
}

}  // namespace whiteout::radar
