// File plumbing shared by the Boreas readers and writers: every writer goes through
// WriteFileAtomically so that a crash never leaves a half-written file under the
// final name.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/base/result.h"

namespace whiteout::boreas::internal {

// The whole file as bytes; the error names the file.
Result<std::string> ReadFileBytes(const std::filesystem::path& path);

// Writes `bytes` to a hidden temp file beside `path`, then renames it over `path`.
// The temp name does not end in the target's extension, so folder listings skip it.
Status WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// Parses a `<timestamp_us><extension>` file name (e.g. "1628184886518266.bin");
// anything but 1..19 decimal digits before the extension is an error naming the file.
Result<int64_t> StampFromFileName(const std::filesystem::path& path, std::string_view extension);

// "<stamp_us><extension>".
std::string FileNameForStamp(int64_t stamp_us, std::string_view extension);

}  // namespace whiteout::boreas::internal
