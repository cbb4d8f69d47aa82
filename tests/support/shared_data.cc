#include "tests/support/shared_data.h"

#include <cstdlib>

namespace whiteout::testing {

std::filesystem::path SharedDataPath(std::string_view relative) {
  const char* srcdir = std::getenv("TEST_SRCDIR");
  std::filesystem::path root = srcdir ? std::filesystem::path(srcdir) / "shared_data"
                                      : std::filesystem::path("../shared/data");
  return root / relative;
}

}  // namespace whiteout::testing
