// Results and maps are never left half-written: write a temporary file, then rename.
#pragma once

#include <filesystem>
#include <string_view>

#include "core/base/result.h"

namespace whiteout {

Status WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace whiteout
