// Small, fast, seedable random streams for the radar's per-bin draws.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace whiteout::sim::internal {

inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// xoshiro256** (Blackman & Vigna): one independent stream per (seed, salt).
class FastRandom {
 public:
  FastRandom(uint64_t seed, uint64_t salt) {
    uint64_t x = SplitMix64(seed ^ SplitMix64(salt));
    for (auto& v : s_) v = x = SplitMix64(x);
  }
  uint64_t Next() {
    const uint64_t r = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return r;
  }
  double Uniform() { return (Next() >> 11) * 0x1.0p-53; }
  double Normal() {  // Box-Muller; used a few times per azimuth only
    const double u1 = 1.0 - Uniform(), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::array<uint64_t, 4> s_;
};

// Exponential(1) variates by table lookup on 12 random bits (stratified quantiles),
// five per 64-bit draw: the per-bin noise and speckle cost a shift and a load.
class ExpTable {
 public:
  static constexpr int kBits = 12;
  static const ExpTable& Get() {
    static const ExpTable t;
    return t;
  }
  float operator[](uint32_t i) const { return v_[i]; }

 private:
  ExpTable() {
    for (int i = 0; i < (1 << kBits); ++i)
      v_[i] = static_cast<float>(-std::log((i + 0.5) / (1 << kBits)));
  }
  std::array<float, 1 << kBits> v_;
};

class ExpStream {
 public:
  explicit ExpStream(FastRandom* rng) : rng_(rng), table_(ExpTable::Get()) {}
  float Next() {
    if (left_ == 0) {
      bits_ = rng_->Next();
      left_ = 5;
    }
    const float v = table_[static_cast<uint32_t>(bits_ & ((1u << ExpTable::kBits) - 1))];
    bits_ >>= ExpTable::kBits;
    --left_;
    return v;
  }

 private:
  FastRandom* rng_;
  const ExpTable& table_;
  uint64_t bits_ = 0;
  int left_ = 0;
};

}  // namespace whiteout::sim::internal
