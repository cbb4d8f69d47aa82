#include "sim/sequence/read_ahead_sequence.h"

#include <algorithm>

namespace whiteout::sim {

ReadAheadSequence::ReadAheadSequence(const sensors::Sequence& inner, int threads, int depth)
    : inner_(inner),
      num_lidar_(inner.FrameTimes(sensors::Sensor::kLidar).size()),
      num_total_(num_lidar_ + inner.FrameTimes(sensors::Sensor::kRadar).size()),
      depth_(size_t(std::max(1, depth > 0 ? depth
                                          : 2 * (threads > 0 ? threads
                                                             : int(std::max(1u, std::thread::hardware_concurrency())))))) {
  const int n = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  for (int i = 0; i < n; ++i) workers_.emplace_back([this] { Work(); });
}

ReadAheadSequence::~ReadAheadSequence() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  changed_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ReadAheadSequence::Render(size_t position, Slot* slot) const {
  if (position < num_lidar_) slot->lidar = inner_.Lidar(position);
  else slot->radar = inner_.Radar(position - num_lidar_);
}

void ReadAheadSequence::Work() {
  std::unique_lock<std::mutex> lock(mu_);
  while (true) {
    changed_.wait(lock, [&] { return stop_ || (next_job_ < num_total_ && next_job_ < reader_ + depth_); });
    if (stop_) return;
    const size_t position = next_job_++;
    slots_[position];  // claimed: the reader waits for it rather than rendering it again
    lock.unlock();
    Slot rendered;
    Render(position, &rendered);
    rendered.done = true;
    lock.lock();
    if (position < reader_) {
      slots_.erase(position);  // the reader skipped it
    } else {
      slots_[position] = std::move(rendered);
    }
    changed_.notify_all();
  }
}

std::optional<ReadAheadSequence::Slot> ReadAheadSequence::Take(size_t position) const {
  std::unique_lock<std::mutex> lock(mu_);
  std::optional<Slot> out;
  auto it = slots_.find(position);
  if (it != slots_.end()) {
    changed_.wait(lock, [&] {
      const auto s = slots_.find(position);
      return s == slots_.end() || s->second.done;
    });
    it = slots_.find(position);
    if (it != slots_.end()) {
      out = std::move(it->second);
      slots_.erase(it);
    }
  }
  if (position >= reader_) {
    // In order (or skipping ahead): what lies before is dropped, the window moves on.
    reader_ = position + 1;
    next_job_ = std::max(next_job_, reader_);
    for (auto s = slots_.begin(); s != slots_.end() && s->first < reader_;)
      s = s->second.done ? slots_.erase(s) : std::next(s);
  }
  lock.unlock();
  changed_.notify_all();
  return out;
}

Result<boreas::LidarScan> ReadAheadSequence::Lidar(size_t index) const {
  if (index >= num_lidar_) return inner_.Lidar(index);  // the inner sequence's error
  if (auto slot = Take(index)) return std::move(*slot->lidar);
  return inner_.Lidar(index);
}

Result<boreas::RadarScan> ReadAheadSequence::Radar(size_t index) const {
  if (index >= num_total_ - num_lidar_) return inner_.Radar(index);
  if (auto slot = Take(num_lidar_ + index)) return std::move(*slot->radar);
  return inner_.Radar(index);
}

}  // namespace whiteout::sim
