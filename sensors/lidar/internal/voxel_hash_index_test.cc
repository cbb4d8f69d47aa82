#include "sensors/lidar/internal/voxel_hash_index.h"

#include <doctest/doctest.h>

#include <map>
#include <random>
#include <tuple>

namespace whiteout::lidar::internal {
namespace {

TEST_CASE("the hash index agrees with std::map over many keys, negative coordinates included") {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int32_t> c(-300, 300);
  VoxelHashIndex index;
  for (int round = 0; round < 2; ++round) {  // Reset makes the table reusable; it grows past its estimate
    index.Reset(500);
    std::map<std::tuple<int32_t, int32_t, int32_t>, int32_t> ref;
    for (int i = 0; i < 20000; ++i) {
      const int32_t x = c(rng), y = c(rng), z = c(rng) / 30;
      const int32_t next = static_cast<int32_t>(ref.size());
      const auto [it, inserted] = ref.try_emplace({x, y, z}, next);
      CHECK(index.FindOrInsert(PackVoxel(x, y, z), next) == it->second);
    }
    CHECK(index.size() == ref.size());
    for (const auto& [k, v] : ref) CHECK(index.Find(PackVoxel(std::get<0>(k), std::get<1>(k), std::get<2>(k))) == v);
    CHECK(index.Find(PackVoxel(1000, 1000, 1000)) == VoxelHashIndex::kMissing);
  }
  CHECK(PackVoxel(-1, 0, 0) != PackVoxel(1, 0, 0));
  CHECK(PackVoxel(0, -1, 0) != PackVoxel(0, 0, -1));
  CHECK(VoxelCoord(-0.01f, 1.0f / 0.3f) == -1);
}

}  // namespace
}  // namespace whiteout::lidar::internal
