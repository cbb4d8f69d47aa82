#pragma once

#include <filesystem>
#include <string_view>

namespace whiteout::testing {

// Absolute path of `relative` inside ../shared/data, as seen from a Bazel test.
std::filesystem::path SharedDataPath(std::string_view relative);

}  // namespace whiteout::testing
