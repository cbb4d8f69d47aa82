// Whitespace-separated numeric fields of one line of a devkit text file.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace whiteout::eval::internal {

// Splits on spaces, tabs and a trailing '\r'.
std::vector<std::string_view> SplitFields(std::string_view line);

// Whole-token parses; nullopt when the token is not exactly one finite number.
std::optional<int64_t> ParseInt64(std::string_view token);
std::optional<double> ParseFiniteDouble(std::string_view token);

}  // namespace whiteout::eval::internal
