// Seeded random corruptions of a file's bytes: truncation, bit flips, overwritten,
// inserted and deleted bytes, and for text files edited tokens and lines (extreme
// numbers, nan, a duplicated or dropped line).
#pragma once

#include <random>
#include <string>

namespace whiteout::mutation {

struct Mutation {
  std::string bytes;        // the corrupted file
  std::string description;  // what was done, for a failure message
};

Mutation Mutate(const std::string& original, bool text, std::mt19937_64& rng);

}  // namespace whiteout::mutation
