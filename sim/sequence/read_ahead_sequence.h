// A Sequence that renders the frames of another ahead of its reader, on worker threads,
// in the order WriteSequence reads them (every lidar frame, then every radar frame).
// While the reader writes frame i to disk, frames i+1 .. i+depth are being rendered: a
// simulated drive's sweeps then use every core end to end, not only inside one sweep.
// The inner sequence's Lidar()/Radar() must be thread-safe and each frame a function of
// its index alone (SimulatedSequence seeds every frame from its stamp), so what the
// reader gets does not depend on the thread count or on scheduling.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "sensors/sequence/sequence.h"

namespace whiteout::sim {

class ReadAheadSequence final : public sensors::Sequence {
 public:
  // threads: render threads (0: one per core); depth: frames rendered ahead of the reader
  // at most (0: two per thread). `inner` must outlive this.
  ReadAheadSequence(const sensors::Sequence& inner, int threads = 0, int depth = 0);
  ~ReadAheadSequence() override;
  ReadAheadSequence(const ReadAheadSequence&) = delete;
  ReadAheadSequence& operator=(const ReadAheadSequence&) = delete;

  std::string Name() const override { return inner_.Name(); }
  const boreas::Calibration& Calibration() const override { return inner_.Calibration(); }
  std::span<const int64_t> FrameTimes(sensors::Sensor sensor) const override {
    return inner_.FrameTimes(sensor);
  }
  std::span<const boreas::PoseRecord> GroundTruth(sensors::Sensor sensor) const override {
    return inner_.GroundTruth(sensor);
  }
  // Frame `index`: rendered ahead when read in order; out of order, rendered on the spot.
  Result<boreas::LidarScan> Lidar(size_t index) const override;
  Result<boreas::RadarScan> Radar(size_t index) const override;

  int threads() const { return int(workers_.size()); }

 private:
  // One frame of the read order (lidar 0..n-1, then radar 0..m-1): rendering or rendered.
  struct Slot {
    bool done = false;
    std::optional<Result<boreas::LidarScan>> lidar;
    std::optional<Result<boreas::RadarScan>> radar;
  };
  void Work();
  void Render(size_t position, Slot* slot) const;
  // The slot of `position` once rendered, or nullopt when it was not rendered ahead.
  std::optional<Slot> Take(size_t position) const;

  const sensors::Sequence& inner_;
  const size_t num_lidar_, num_total_, depth_;
  mutable std::mutex mu_;
  mutable std::condition_variable changed_;  // a slot finished, or the reader moved on
  mutable size_t next_job_ = 0;  // the next position a worker renders
  mutable size_t reader_ = 0;    // positions below this are read or skipped
  mutable std::map<size_t, Slot> slots_;
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace whiteout::sim
