#include "apps/thread_limit.h"

#include <doctest/doctest.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>

namespace whiteout::apps {
namespace {

// The distinct threads a parallel loop of slow iterations ran on.
size_t ThreadsUsed() {
  std::mutex m;
  std::set<std::thread::id> ids;
  tbb::parallel_for(0, 64, [&](int) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::lock_guard<std::mutex> lock(m);
    ids.insert(std::this_thread::get_id());
  });
  return ids.size();
}

TEST_CASE("--threads 1 runs TBB's loops on one thread while the limit lives") {
  auto limit = LimitThreads(std::string("1"));
  REQUIRE(limit.ok());
  REQUIRE(*limit != nullptr);
  CHECK(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism) == 1);
  CHECK(ThreadsUsed() == 1);
}

TEST_CASE("no --threads: no limit") {
  auto limit = LimitThreads(std::nullopt);
  REQUIRE(limit.ok());
  CHECK(*limit == nullptr);
  CHECK(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism) ==
        static_cast<size_t>(tbb::this_task_arena::max_concurrency()));
}

TEST_CASE("--threads must be an integer in [1, 256]") {
  for (const char* bad : {"0", "-2", "257", "two", "2.5", ""}) {
    auto limit = LimitThreads(std::string(bad));
    CHECK_FALSE(limit.ok());
    if (!limit.ok()) CHECK(limit.error().message.find("--threads") != std::string::npos);
  }
  CHECK(LimitThreads(std::string("256")).ok());
}

}  // namespace
}  // namespace whiteout::apps
