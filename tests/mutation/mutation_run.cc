// The long mutation run: `bazel run -c opt //tests/mutation:mutation_run -- [mutations per
// kind] [seed]` (defaults 5000, 1). Prints one row per file kind; exits 1 on any unnamed
// error or garbage.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tests/mutation/mutation_suite.h"

int main(int argc, char** argv) {
  using namespace whiteout::mutation;
  SuiteOptions options;
  options.mutations_per_kind = argc > 1 ? std::atoi(argv[1]) : 5000;
  options.seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  if (options.mutations_per_kind < 1) {
    std::fprintf(stderr, "usage: mutation_run [mutations per kind >= 1] [seed]\n");
    return 2;
  }
  const char* tmp = std::getenv("TMPDIR");
  const auto dir = std::filesystem::path(tmp ? tmp : "/tmp") /
                   ("whiteout-mutation-" + std::to_string(options.seed));
  std::filesystem::remove_all(dir);
  const auto t0 = std::chrono::steady_clock::now();
  auto tallies = RunMutationSuite(dir, options);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::filesystem::remove_all(dir);
  if (!tallies) {
    std::fprintf(stderr, "mutation_run: %s\n", tallies.error().message.c_str());
    return 1;
  }
  bool bad = false;
  int total = 0;
  std::printf("| file kind | mutations | rejected (named) | accepted (plausible) | unnamed errors | garbage | slowest read ms |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [kind, t] : *tallies) {
    total += t.mutations;
    std::printf("| %s | %d | %d | %d | %d | %d | %.1f |\n", KindName(kind), t.mutations,
                t.rejected, t.accepted, t.unnamed_errors, t.garbage, t.max_read_ms);
    bad |= t.unnamed_errors > 0 || t.garbage > 0;
    for (const auto& f : t.failures) std::printf("    %s: %s\n", KindName(kind), f.c_str());
  }
  std::printf("%d mutations in %.1f s (seed %llu), 0 crashes, 0 hangs\n", total, s,
              static_cast<unsigned long long>(options.seed));
  return bad ? 1 : 0;
}
