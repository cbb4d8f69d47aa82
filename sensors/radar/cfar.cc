#include "sensors/radar/cfar.h"

#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
  const float half_inv_w = 0.5f * inv_w;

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
  auto take = [&](int j, bool detected) {
    if (detected) {
      run_sum += j;
      ++run_count;
      run_max = std::max(run_max, int(power[j]));
    } else {
      close_run();
    }
  };
  // Interior cells: both windows complete (no clipping or division).
  auto interior = [&](int j) {
    const int left = prefix[j - g] - prefix[j - g - w];
    const int right = prefix[j + g + w + 1] - prefix[j + g + 1];
    const float stat = greatest_of ? static_cast<float>(std::max(left, right)) * inv_w
                                   : static_cast<float>(left + right) * half_inv_w;
    return static_cast<float>(power[j]) > a * stat + b255;
  };
  // Cells whose windows reach past the profile: clipped, a side with no cells left dropped.
  auto clipped = [&](int j) {
    const int l0 = j - g - w, l1 = j - g;          // left window  [l0, l1)
    const int r0 = j + g + 1, r1 = j + g + w + 1;  // right window [r0, r1)
    const int cl0 = std::max(l0, 0), cl1 = std::max(l1, 0);
    const int cr0 = std::min(r0, num_bins), cr1 = std::min(r1, num_bins);
    const int nl = cl1 - cl0, nr = cr1 - cr0;
    if (nl + nr <= 0) return false;
    const float left = static_cast<float>(prefix[cl1] - prefix[cl0]);
    const float right = static_cast<float>(prefix[cr1] - prefix[cr0]);
    float stat;
    if (greatest_of) {
      const float ml = nl > 0 ? left / nl : 0.0f;
      const float mr = nr > 0 ? right / nr : 0.0f;
      stat = std::max(ml, mr);
    } else {
      stat = (left + right) / static_cast<float>(nl + nr);
    }
    return static_cast<float>(power[j]) > a * stat + b255;
  };

  // Interior: l0 = j - g - w >= 0 and r1 = j + g + w + 1 <= num_bins.
  const int in_begin = std::clamp(g + w, first_bin, last_bin + 1);
  const int in_end = std::clamp(num_bins - g - w, in_begin, last_bin + 1);
  int j = first_bin;
  for (; j < in_begin; ++j) take(j, clipped(j));
#if defined(__SSE2__)
  // Four cells at a time, the same float operations in the same order as `interior`; most
  // groups of a profile hold no detection and cost one compare of the mask.
  const __m128 va = _mm_set1_ps(a), vb = _mm_set1_ps(b255);
  const __m128 vscale = _mm_set1_ps(greatest_of ? inv_w : half_inv_w);
  const __m128i zero = _mm_setzero_si128();
  for (; j + 4 <= in_end; j += 4) {
    auto load = [&](int at) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(prefix + at)); };
    const __m128i left = _mm_sub_epi32(load(j - g), load(j - g - w));
    const __m128i right = _mm_sub_epi32(load(j + g + w + 1), load(j + g + 1));
    __m128i combined;
    if (greatest_of) {
      const __m128i left_larger = _mm_cmpgt_epi32(left, right);
      combined = _mm_or_si128(_mm_and_si128(left_larger, left), _mm_andnot_si128(left_larger, right));
    } else {
      combined = _mm_add_epi32(left, right);
    }
    const __m128 stat = _mm_mul_ps(_mm_cvtepi32_ps(combined), vscale);
    const __m128 threshold = _mm_add_ps(_mm_mul_ps(va, stat), vb);
    int32_t four;
    std::copy(power + j, power + j + 4, reinterpret_cast<uint8_t*>(&four));
    const __m128i p32 = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(four), zero), zero);
    const int mask = _mm_movemask_ps(_mm_cmpgt_ps(_mm_cvtepi32_ps(p32), threshold));
    if (mask == 0) {
      close_run();
      continue;
    }
    for (int k = 0; k < 4; ++k) take(j + k, (mask >> k) & 1);
  }
#endif
  for (; j < in_end; ++j) take(j, interior(j));
  for (; j <= last_bin; ++j) take(j, clipped(j));
  close_run();
}

}  // namespace whiteout::radar
