#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace whiteout::testing {

// An empty folder `name` inside the test's private temporary directory.
std::filesystem::path FreshTestDir(std::string_view name);

inline bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace whiteout::testing
