// `whiteout <command> [options]`: dispatches to the subcommand table.
#include <fmt/core.h>

#include <span>
#include <string_view>

#include "apps/command.h"

namespace whiteout::apps {
std::span<const Command> AllCommands();
}

int main(int argc, char** argv) {
  using whiteout::apps::AllCommands;
  const std::string_view name = argc > 1 ? argv[1] : "help";
  if (name == "help" || name == "--help" || name == "-h") {
    fmt::print("usage: whiteout <command> [options]\n\ncommands:\n");
    for (const auto& c : AllCommands())
      fmt::print("  {:<10} {}{}\n", c.name, c.summary, c.run ? "" : " (not built yet)");
    return 0;
  }
  for (const auto& c : AllCommands()) {
    if (c.name != name) continue;
    if (c.run == nullptr) {
      fmt::print(stderr, "whiteout {}: not built yet; it needs {}.\n", c.name, c.pending);
      return 2;
    }
    return c.run(argc - 1, argv + 1);
  }
  fmt::print(stderr, "whiteout: unknown command '{}'; `whiteout help` lists them.\n", name);
  return 2;
}
