// `--threads N` of the pipeline commands (odometry, teach, repeat): at most N worker threads
// for everything TBB runs while the returned limit lives; without the option, every core.
#pragma once

#include <tbb/global_control.h>

#include <memory>
#include <optional>
#include <string>

#include "core/base/result.h"

namespace whiteout::apps {

// The option's description for the command's usage.
inline constexpr const char* kThreadsHelp = "worker threads, 1-256 (default: every core)";

// nullptr when `value` is empty (no limit); an error naming the option for anything but an
// integer in [1, 256].
Result<std::unique_ptr<tbb::global_control>> LimitThreads(const std::optional<std::string>& value);

}  // namespace whiteout::apps
