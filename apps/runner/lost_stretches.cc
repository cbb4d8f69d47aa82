#include "apps/runner/lost_stretches.h"

#include <algorithm>

#include <fmt/format.h>

namespace whiteout::runner {

double LostStretchSummary::longest_seconds() const {
  double longest = 0.0;
  for (const LostStretch& s : stretches) longest = std::max(longest, s.seconds);
  return longest;
}

bool LostStretchSummary::all_recovered() const {
  return std::all_of(stretches.begin(), stretches.end(),
                     [](const LostStretch& s) { return s.recovered; });
}

std::string LostStretchSummary::Describe() const {
  if (seconds_to_first < 0.0) return "never localized";
  std::string out = fmt::format("first localized after {:.2f} s; ", seconds_to_first);
  if (stretches.empty()) return out + "never lost after";
  out += fmt::format("{} lost stretch{}, longest {:.2f} s", stretches.size(),
                     stretches.size() == 1 ? "" : "es", longest_seconds());
  const size_t unrecovered = std::count_if(stretches.begin(), stretches.end(),
                                           [](const LostStretch& s) { return !s.recovered; });
  return out + (unrecovered == 0 ? ", all recovered" : ", lost at the end of the drive");
}

LostStretchSummary FindLostStretches(const std::vector<bool>& localized,
                                     const std::vector<int64_t>& stamps_us) {
  LostStretchSummary out;
  const size_t n = std::min(localized.size(), stamps_us.size());
  size_t i = 0;
  while (i < n && !localized[i]) ++i;
  if (i == n) return out;
  out.seconds_to_first = 1e-6 * static_cast<double>(stamps_us[i] - stamps_us[0]);
  while (i < n) {
    if (localized[i]) {
      ++i;
      continue;
    }
    LostStretch s;
    s.first_frame = i;
    const int64_t since_us = stamps_us[i - 1];  // frame i-1 was localized
    while (i < n && !localized[i]) ++i;
    s.num_frames = i - s.first_frame;
    s.recovered = i < n;
    s.seconds = 1e-6 * static_cast<double>(stamps_us[s.recovered ? i : n - 1] - since_us);
    out.stretches.push_back(s);
  }
  return out;
}

}  // namespace whiteout::runner
