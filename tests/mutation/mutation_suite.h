// Runs seeded mutations of the corpus through the readers and tallies the outcomes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tests/mutation/corpus.h"
#include "tests/mutation/file_checks.h"

namespace whiteout::mutation {

struct KindTally {
  int mutations = 0;
  int rejected = 0;          // clear error naming the file
  int accepted = 0;          // plausible result
  int unnamed_errors = 0;    // bad: an error without the file's name
  int garbage = 0;           // bad: exit-0 implausible values
  double max_read_ms = 0.0;  // slowest single read
  std::vector<std::string> failures;  // first few, with the mutation that caused them
};

struct SuiteOptions {
  int mutations_per_kind = 200;
  uint64_t seed = 1;
  // A single read slower than this is a hang: the suite prints it and aborts.
  double hang_seconds = 10.0;
};

// Writes the corpus under `work_dir`, then mutates each file options.mutations_per_kind
// times (restoring it after each), reading it in this process.
Result<std::map<FileKind, KindTally>> RunMutationSuite(const std::filesystem::path& work_dir,
                                                       const SuiteOptions& options);

}  // namespace whiteout::mutation
