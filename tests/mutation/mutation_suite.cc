#include "tests/mutation/mutation_suite.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/base/atomic_file.h"
#include "tests/mutation/mutate.h"

namespace whiteout::mutation {

namespace fs = std::filesystem;

namespace {

Result<std::string> ReadAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return Error{p.string() + ": cannot open"};
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Aborts the process when one read runs past the deadline, naming the mutation.
class HangWatchdog {
 public:
  explicit HangWatchdog(double seconds) : limit_(seconds), thread_([this] { Watch(); }) {}
  ~HangWatchdog() {
    stop_ = true;
    thread_.join();
  }
  void Start(std::string what) {
    std::lock_guard<std::mutex> lock(mu_);
    what_ = std::move(what);
    start_ = std::chrono::steady_clock::now();
    busy_ = true;
  }
  void Stop() { busy_ = false; }

 private:
  void Watch() {
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (!busy_) continue;
      std::lock_guard<std::mutex> lock(mu_);
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      if (busy_ && s > limit_) {
        std::fprintf(stderr, "mutation suite: HANG (> %.0f s) reading %s\n", limit_, what_.c_str());
        std::fflush(stderr);
        std::_Exit(3);
      }
    }
  }
  double limit_;
  std::atomic<bool> stop_{false}, busy_{false};
  std::mutex mu_;
  std::string what_;
  std::chrono::steady_clock::time_point start_;
  std::thread thread_;
};

// A PNG's CRC and zlib stream reject almost every byte-level change, so half of the radar
// mutations edit the decoded image and re-encode it: pixels (often in the Boreas metadata
// columns: azimuth time, encoder, valid flag) or a dropped azimuth row.
bool IsPng(FileKind k) { return k == FileKind::kRadarPng || k == FileKind::kRadiatePng; }

Mutation MutatePixels(const std::string& png, std::mt19937_64& rng) {
  Mutation m{png, "no change"};
  cv::Mat img = cv::imdecode(cv::Mat(1, static_cast<int>(png.size()), CV_8UC1,
                                     const_cast<char*>(png.data())),
                             cv::IMREAD_UNCHANGED);
  if (img.empty() || img.rows < 2) return m;
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  if (pick(4) == 0) {
    const int r = pick(img.rows);
    cv::Mat out;
    if (r > 0) out.push_back(img.rowRange(0, r));
    if (r + 1 < img.rows) out.push_back(img.rowRange(r + 1, img.rows));
    img = out;
    m.description = "decoded image: dropped row " + std::to_string(r);
  } else {
    const int n = 1 + pick(8);
    const bool meta = pick(2) == 0;
    m.description = "decoded image: set " + std::to_string(n) + " pixels";
    for (int i = 0; i < n; ++i) {
      const int r = pick(img.rows), c = meta ? pick(std::min(11, img.cols)) : pick(img.cols);
      img.at<uint8_t>(r, c) = static_cast<uint8_t>(pick(256));
      m.description += " (" + std::to_string(r) + "," + std::to_string(c) + ")";
    }
  }
  std::vector<uint8_t> buf;
  if (cv::imencode(".png", img, buf)) m.bytes.assign(buf.begin(), buf.end());
  return m;
}

}  // namespace

Result<std::map<FileKind, KindTally>> RunMutationSuite(const fs::path& work_dir,
                                                       const SuiteOptions& options) {
  auto corpus = WriteCorpus(work_dir);
  if (!corpus) return Error{"corpus: " + corpus.error().message};
  std::map<FileKind, KindTally> tallies;
  HangWatchdog watchdog(options.hang_seconds);
  for (const CorpusFile& file : *corpus) {
    KindTally& t = tallies[file.kind];
    auto original = ReadAll(file.path);
    if (!original) return original.error();
    // The unmutated file must read and be plausible, or the suite tests nothing.
    const Verdict clean = ReadAndJudge(file);
    if (clean.outcome != Outcome::kAccepted)
      return Error{file.path.string() + ": the valid corpus file is not accepted: " + clean.detail};
    std::mt19937_64 rng(options.seed * 1000003u + static_cast<uint64_t>(file.kind));
    for (int i = 0; i < options.mutations_per_kind; ++i) {
      const Mutation m = IsPng(file.kind) && i % 2 == 1 ? MutatePixels(*original, rng)
                                                        : Mutate(*original, IsText(file.kind), rng);
      if (Status s = WriteFileDurably(file.path, m.bytes); !s) return s.error();
      watchdog.Start(std::string(KindName(file.kind)) + " " + file.path.string() + " (" +
                     m.description + ")");
      const auto t0 = std::chrono::steady_clock::now();
      const Verdict v = ReadAndJudge(file);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      watchdog.Stop();
      t.max_read_ms = std::max(t.max_read_ms, ms);
      ++t.mutations;
      switch (v.outcome) {
        case Outcome::kRejected: ++t.rejected; break;
        case Outcome::kAccepted: ++t.accepted; break;
        case Outcome::kUnnamedError: ++t.unnamed_errors; break;
        case Outcome::kAcceptedGarbage: ++t.garbage; break;
      }
      if ((v.outcome == Outcome::kUnnamedError || v.outcome == Outcome::kAcceptedGarbage) &&
          t.failures.size() < 5) {
        t.failures.push_back(std::string(v.outcome == Outcome::kUnnamedError ? "unnamed error: "
                                                                             : "garbage: ") +
                             v.detail + " [mutation " + std::to_string(i) + ": " + m.description + "]");
      }
    }
    if (Status s = WriteFileDurably(file.path, *original); !s) return s.error();
  }
  return tallies;
}

}  // namespace whiteout::mutation
