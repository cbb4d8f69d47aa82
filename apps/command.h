// One subcommand of the `whiteout` program.
#pragma once

#include <string_view>

namespace whiteout::apps {

struct Command {
  std::string_view name;
  std::string_view summary;
  // nullptr while the subcommand has not been built; main() then says so.
  int (*run)(int argc, char** argv) = nullptr;
  // What the subcommand is waiting for, shown when run is nullptr.
  std::string_view pending = "";
};

}  // namespace whiteout::apps
