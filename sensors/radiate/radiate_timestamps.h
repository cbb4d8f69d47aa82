// RADIATE's Navtech_Polar.txt: one line a frame, "Frame: 000001 Time: 1574859771.744660272".
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace whiteout::radiate {

struct FrameTime {
  int frame = 0;        // the number in the PNG's name (000001.png is frame 1)
  int64_t time_ns = 0;  // UTC nanoseconds, parsed exactly from the decimal seconds
};

// Parses the whole file. Errors name the file and line: missing "Frame:"/"Time:",
// malformed numbers, times not strictly increasing, no frames at all.
Result<std::vector<FrameTime>> ReadFrameTimes(const std::filesystem::path& path);

// Parses one line (exposed for tests); `where` prefixes error messages.
Result<FrameTime> ParseFrameTimeLine(const std::string& line, const std::string& where);

}  // namespace whiteout::radiate
