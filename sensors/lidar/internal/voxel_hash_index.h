// Open-addressing hash from a voxel's integer coordinates to a dense id. Faster than
// std::unordered_map for the few hundred thousand inserts a sweep needs, and reusable
// across sweeps without reallocating.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace whiteout::lidar::internal {

// Coordinates are packed 21 bits each (+-2^20 cells: +-300 km at 0.3 m), enough for any
// range-cropped scan.
inline uint64_t PackVoxel(int32_t ix, int32_t iy, int32_t iz) {
  constexpr int32_t kBias = 1 << 20;
  constexpr uint64_t kMask = (uint64_t{1} << 21) - 1;
  return (uint64_t(uint32_t(ix + kBias)) & kMask) | ((uint64_t(uint32_t(iy + kBias)) & kMask) << 21) |
         ((uint64_t(uint32_t(iz + kBias)) & kMask) << 42);
}

// floor(v * inv_size) without a libm call (no SSE4.1 round instruction at -O2): truncate,
// then step down for negative non-integers. Exact for |v * inv_size| < 2^31.
inline int32_t VoxelCoord(float v, float inv_size) {
  const float f = v * inv_size;
  const int32_t i = static_cast<int32_t>(f);
  return i - (f < static_cast<float>(i) ? 1 : 0);
}

class VoxelHashIndex {
 public:
  static constexpr int32_t kMissing = -1;

  // Empties the table and sizes it for about `expected` keys (load factor <= 0.5).
  void Reset(size_t expected) {
    size_t cap = 16;
    while (cap < 2 * expected) cap <<= 1;
    if (slots_.size() != cap) {
      slots_.assign(cap, Slot{});
    } else {
      std::fill(slots_.begin(), slots_.end(), Slot{});
    }
    mask_ = cap - 1;
    size_ = 0;
  }

  // The id stored for `key`; if absent, stores `id_if_new` and returns it.
  int32_t FindOrInsert(uint64_t key, int32_t id_if_new) {
    if (2 * (size_ + 1) > slots_.size()) Grow();
    size_t slot = Hash(key) & mask_;
    while (true) {
      Slot& e = slots_[slot];
      if (e.key == key) return e.value;
      if (e.key == kEmptyKey) {
        e.key = key;
        e.value = id_if_new;
        ++size_;
        return id_if_new;
      }
      slot = (slot + 1) & mask_;
    }
  }

  int32_t Find(uint64_t key) const {
    if (slots_.empty()) return kMissing;
    size_t slot = Hash(key) & mask_;
    while (true) {
      const Slot& e = slots_[slot];
      if (e.key == key) return e.value;
      if (e.key == kEmptyKey) return kMissing;
      slot = (slot + 1) & mask_;
    }
  }

  size_t size() const { return size_; }

 private:
  // Doubles the table when it would pass half full, so an underestimate stays correct.
  void Grow() {
    std::vector<Slot> old(std::max<size_t>(32, 2 * slots_.size()));
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    for (const Slot& e : old) {
      if (e.key == kEmptyKey) continue;
      size_t slot = Hash(e.key) & mask_;
      while (slots_[slot].key != kEmptyKey) slot = (slot + 1) & mask_;
      slots_[slot] = e;
    }
  }

  static constexpr uint64_t kEmptyKey = ~uint64_t{0};  // never produced by PackVoxel (bit 63 clear)
  // 2 x 2 x 2 blocks of neighbouring keys share one mixed hash and take 8 consecutive
  // slots (two cache lines), so the 27 lookups around a cell touch a few lines, not 27.
  static uint64_t Hash(uint64_t k) {
    constexpr uint64_t kLowBits = 1 | (uint64_t{1} << 21) | (uint64_t{1} << 42);
    const uint64_t low = (k & 1) | ((k >> 20) & 2) | ((k >> 40) & 4);
    uint64_t h = k & ~kLowBits;
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
    return (h << 3) | low;
  }
  // Key and value side by side: a probe touches one cache line, not two.
  struct Slot {
    uint64_t key = kEmptyKey;
    int32_t value = kMissing;
  };
  std::vector<Slot> slots_;
  uint64_t mask_ = 0;
  size_t size_ = 0;
};

}  // namespace whiteout::lidar::internal
