// Number formatting for error messages and the graph file.
#pragma once

#include <cstdio>
#include <string>

namespace whiteout::map::internal {

// Short form for messages ("1.5e-07").
inline std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// Shortest-enough form that reads back to the same double.
inline std::string Exact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace whiteout::map::internal
