#include "apps/thread_limit.h"

#include <charconv>

namespace whiteout::apps {

Result<std::unique_ptr<tbb::global_control>> LimitThreads(const std::optional<std::string>& value) {
  if (!value) return std::unique_ptr<tbb::global_control>();
  int n = 0;
  const char* end = value->data() + value->size();
  const auto [ptr, ec] = std::from_chars(value->data(), end, n);
  if (ec != std::errc() || ptr != end || n < 1 || n > 256)
    return Error{"--threads must be an integer in [1, 256], not '" + *value + "'"};
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<size_t>(n));
}

}  // namespace whiteout::apps
