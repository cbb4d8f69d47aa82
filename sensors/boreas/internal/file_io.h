// File plumbing shared by the Boreas readers and writers (writers use
// core/base/atomic_file.h so a crash never leaves a half-written file).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/base/result.h"

namespace whiteout::boreas::internal {

// The whole file as bytes; the error names the file.
Result<std::string> ReadFileBytes(const std::filesystem::path& path);

// Parses a `<timestamp_us><extension>` file name (e.g. "1628184886518266.bin");
// anything but 1..19 decimal digits before the extension is an error naming the file.
Result<int64_t> StampFromFileName(const std::filesystem::path& path, std::string_view extension);

// "<stamp_us><extension>".
std::string FileNameForStamp(int64_t stamp_us, std::string_view extension);

}  // namespace whiteout::boreas::internal
