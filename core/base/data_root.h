// Where a benchmark finds the small real data (../shared/data): the first argument if
// given, else $WHITEOUT_DATA, else ../shared/data from the working directory
// (`./whiteout bench` runs at the repository root).
#pragma once

#include <cstdlib>
#include <filesystem>

namespace whiteout {

inline std::filesystem::path BenchDataRoot(int argc, char** argv) {
  if (argc > 1) return argv[1];
  if (const char* env = std::getenv("WHITEOUT_DATA")) return env;
  return "../shared/data";
}

}  // namespace whiteout
