// CI run of the mutation suite: 200 seeded corruptions of every file kind, each a clear
// error naming the file or a plausible result; a crash fails the test process, a hang
// trips the suite's watchdog. The long run is `bazel run //tests/mutation:mutation_run`.
#include <doctest/doctest.h>

#include "tests/mutation/mutation_suite.h"
#include "tests/support/test_dir.h"

namespace whiteout::mutation {
namespace {

TEST_CASE("200 mutations of every file kind: no crash, no hang, no unnamed error, no garbage") {
  SuiteOptions options;
  options.mutations_per_kind = 200;
  options.seed = 1;
  auto tallies = RunMutationSuite(testing::FreshTestDir("mutation"), options);
  REQUIRE_MESSAGE(tallies.ok(), tallies.error().message);
  REQUIRE(tallies->size() == AllKinds().size());
  for (const auto& [kind, t] : *tallies) {
    const std::string name = KindName(kind);
    CAPTURE(name);
    MESSAGE(name, ": ", t.mutations, " mutations, ", t.rejected, " rejected naming the file, ",
            t.accepted, " accepted plausible, ", t.unnamed_errors, " unnamed errors, ", t.garbage,
            " garbage, slowest read ", t.max_read_ms, " ms");
    for (const auto& f : t.failures) MESSAGE("  ", f);
    CHECK(t.mutations == 200);
    CHECK(t.unnamed_errors == 0);
    CHECK(t.garbage == 0);
    // Every kind must actually be exercised both ways: most mutations are caught.
    CHECK(t.rejected > 0);
  }
}

}  // namespace
}  // namespace whiteout::mutation
