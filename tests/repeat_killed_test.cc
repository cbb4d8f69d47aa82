// A whole `whiteout repeat --add-run` process killed (SIGKILL) while it saves the grown map,
// and at random moments before: the map is then either the previous one or the grown one,
// byte for byte, and always loadable; the next repeat saves over the leftovers.
// A small simulated radar drive keeps the process short (synthetic route, 60 m).
#include <doctest/doctest.h>
#include <fcntl.h>
#include <fmt/core.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/map/map_io.h"
#include "tests/support/shared_data.h"
#include "tests/support/test_dir.h"

extern char** environ;

namespace whiteout {
namespace {

namespace fs = std::filesystem;

fs::path WhiteoutBinary() {
  const char* srcdir = std::getenv("TEST_SRCDIR");
  REQUIRE_MESSAGE(srcdir != nullptr, "TEST_SRCDIR is not set: run under bazel test");
  const fs::path bin = fs::path(srcdir) / "whiteout" / "apps" / "whiteout";
  REQUIRE_MESSAGE(fs::exists(bin), (bin.string() + " is missing"));
  return bin;
}

// Starts `whiteout args...` with its output in `log`; returns the child's pid.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv_s = {WhiteoutBinary().string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE_MESSAGE(rc == 0, "posix_spawn failed");
  return pid;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `whiteout args...` to the end; its exit code (the log is printed on failure).
int Run(const std::vector<std::string>& args, const fs::path& log) {
  int status = 0;
  waitpid(Spawn(args, log), &status, 0);
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code != 0) fmt::print("whiteout {} exited {}:\n{}\n", args.front(), code, ReadText(log));
  return code;
}

// Every file of a map folder, by relative path: what "byte for byte" compares.
std::map<std::string, std::string> Files(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = ReadText(e.path());
  return out;
}

bool StagingExists(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec))
    if (e.path().filename().string().rfind("." + name + ".staging.", 0) == 0) return true;
  return false;
}

// Polls until the save of map `name` under `parent` has begun (its staging folder exists);
// false when the child exited first or the deadline passed.
bool WaitForSaveToBegin(pid_t child, const fs::path& parent, const std::string& name,
                        std::chrono::steady_clock::time_point deadline) {
  while (std::chrono::steady_clock::now() < deadline) {
    if (StagingExists(parent, name)) return true;
    int status = 0;
    if (waitpid(child, &status, WNOHANG) == child) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
  return false;
}

TEST_CASE("a repeat killed while it saves the grown map leaves the previous map or the new one") {
  const fs::path root = testing::FreshTestDir("repeat_killed");
  const std::string calib = testing::SharedDataPath("boreas-calib").string();
  // Teach drive and repeat drive: the same synthetic street, other sensor noise and 0.5 m right.
  REQUIRE(Run({"sim", "--route", "synthetic", "--length-m", "60", "--sensors", "radar",
               "--seed", "1", "--calib", calib, "--out", (root / "teach").string()},
              root / "sim_teach.log") == 0);
  REQUIRE(Run({"sim", "--route", "synthetic", "--length-m", "60", "--sensors", "radar",
               "--seed", "2", "--lateral-offset-m", "0.5", "--calib", calib, "--out",
               (root / "repeat").string()},
              root / "sim_repeat.log") == 0);
  const auto only_folder = [](const fs::path& p) {
    std::vector<fs::path> dirs;
    for (const auto& e : fs::directory_iterator(p))
      if (e.is_directory()) dirs.push_back(e.path());
    REQUIRE(dirs.size() == 1);
    return dirs.front();
  };
  const fs::path teach_seq = only_folder(root / "teach");
  const fs::path repeat_seq = only_folder(root / "repeat");
  REQUIRE(Run({"teach", "--sequence", teach_seq.string(), "--sensor", "radar", "--out",
               (root / "taught").string()},
              root / "teach.log") == 0);
  const auto taught = Files(root / "taught");

  const auto repeat_args = [&](const fs::path& map, const fs::path& out) {
    return std::vector<std::string>{"repeat", "--sequence", repeat_seq.string(), "--map",
                                    map.string(), "--sensor", "radar", "--out", out.string(),
                                    "--add-run"};
  };
  // The grown map, from a repeat left alone; how long the repeat takes, and its save (from
  // the staging folder's appearance to the process's exit).
  fs::copy(root / "taught", root / "grown", fs::copy_options::recursive);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t reference = Spawn(repeat_args(root / "grown", root / "loc_grown.txt"),
                                root / "grown.log");
  const bool saw_reference_save =
      WaitForSaveToBegin(reference, root, "grown", t0 + std::chrono::minutes(10));
  const auto save_begun = std::chrono::steady_clock::now();
  int reference_status = 0;
  waitpid(reference, &reference_status, 0);
  const auto t1 = std::chrono::steady_clock::now();
  REQUIRE(saw_reference_save);
  REQUIRE((WIFEXITED(reference_status) && WEXITSTATUS(reference_status) == 0));
  const auto run_us = std::chrono::duration_cast<std::chrono::microseconds>(t1 - t0).count();
  const auto save_us = std::max<int64_t>(
      1, std::chrono::duration_cast<std::chrono::microseconds>(t1 - save_begun).count());
  fmt::print("repeat {:.2f} s, of which saving the grown map {:.1f} ms\n", 1e-6 * run_us,
             1e-3 * save_us);
  const auto grown = Files(root / "grown");
  {
    const auto before = map::LoadMap(root / "taught");
    const auto after = map::LoadMap(root / "grown");
    REQUIRE_MESSAGE(after.ok(), after.error().message);
    REQUIRE(after->run_infos().size() == before->run_infos().size() + 1);
  }

  std::mt19937 rng(5);
  int killed_saving = 0, left_previous = 0, left_grown = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const std::string name = fmt::format("map{}", trial);
    const fs::path map = root / name;
    fs::copy(root / "taught", map, fs::copy_options::recursive);
    const pid_t child = Spawn(repeat_args(map, root / (name + ".txt")), root / (name + ".log"));
    // Even trials: killed once the save has begun, at a uniform moment of the first half of a
    // save's measured duration (which ends with the process's exit), so that the kill falls
    // inside writing, syncing or swapping. Odd trials: at a random moment of the whole run.
    const bool at_save = trial % 2 == 0;
    bool saw_staging = false;
    if (at_save) {
      saw_staging = WaitForSaveToBegin(
          child, root, name, std::chrono::steady_clock::now() + std::chrono::microseconds(run_us * 3));
      std::this_thread::sleep_for(
          std::chrono::microseconds(std::uniform_int_distribution<int64_t>(0, save_us / 2)(rng)));
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(
          std::uniform_int_distribution<int64_t>(0, run_us * 3 / 2)(rng)));
    }
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    killed_saving += saw_staging && WIFSIGNALED(status);
    const auto loaded = map::LoadMap(map);
    REQUIRE_MESSAGE(loaded.ok(), (name + ": " + loaded.error().message));
    const auto files = Files(map);
    const bool is_previous = files == taught, is_grown = files == grown;
    CHECK_MESSAGE((is_previous || is_grown), (name + " is neither the previous map nor the grown one"));
    left_previous += is_previous;
    left_grown += is_grown;
  }
  fmt::print("killed repeats: {} killed while saving; {} left the previous map, {} the grown one\n",
             killed_saving, left_previous, left_grown);
  CHECK(killed_saving >= 2);  // of the 6 trials killed at their save
  CHECK(left_previous >= 1);

  // A repeat after the killed ones saves over their leftovers: no work folder remains.
  REQUIRE(Run(repeat_args(root / "map0", root / "again.txt"), root / "again.log") == 0);
  for (const auto& e : fs::directory_iterator(root)) {
    const std::string n = e.path().filename().string();
    CHECK_MESSAGE((n.find(".staging.") == std::string::npos && n.find(".old.") == std::string::npos),
                  (std::string("left behind: ") + n));
  }
}

}  // namespace
}  // namespace whiteout
