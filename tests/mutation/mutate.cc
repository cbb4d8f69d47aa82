#include "tests/mutation/mutate.h"

#include <array>
#include <cstring>
#include <limits>
#include <vector>

namespace whiteout::mutation {

namespace {

size_t Pick(std::mt19937_64& rng, size_t n) {
  return n == 0 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng);
}

// Tokens a corrupted or hostile text file tends to hold.
constexpr std::array<const char*, 20> kTokens = {
    "0",    "-1",     "1e308",  "-1e308", "nan", "inf",   "-inf", "1e-320", "99999999999999999999",
    "",     "x",      "0.5",    "-0",     "1e6", "1e300", "3",    "-5600",  "2147483648",
    "0x10", "1,2"};

// Byte ranges of whitespace/comma-separated tokens.
std::vector<std::pair<size_t, size_t>> Tokens(const std::string& s) {
  std::vector<std::pair<size_t, size_t>> out;
  size_t i = 0;
  auto sep = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == ','; };
  while (i < s.size()) {
    while (i < s.size() && sep(s[i])) ++i;
    const size_t b = i;
    while (i < s.size() && !sep(s[i])) ++i;
    if (i > b) out.push_back({b, i});
  }
  return out;
}

std::vector<std::pair<size_t, size_t>> Lines(const std::string& s) {
  std::vector<std::pair<size_t, size_t>> out;
  size_t b = 0;
  while (b < s.size()) {
    size_t e = s.find('\n', b);
    e = e == std::string::npos ? s.size() : e + 1;
    out.push_back({b, e});
    b = e;
  }
  return out;
}

}  // namespace

Mutation Mutate(const std::string& original, bool text, std::mt19937_64& rng) {
  Mutation m{original, ""};
  std::string& s = m.bytes;
  const int ops = text ? 9 : 7;
  const int op = static_cast<int>(Pick(rng, ops));
  auto at = [&](size_t n) { return std::to_string(n); };
  switch (op) {
    case 0: {  // truncate
      const size_t n = Pick(rng, s.size());
      s.resize(n);
      m.description = "truncated to " + at(n) + " bytes";
      break;
    }
    case 1: {  // flip 1-4 bits
      const int k = 1 + static_cast<int>(Pick(rng, 4));
      m.description = "flipped bits at";
      for (int i = 0; i < k && !s.empty(); ++i) {
        const size_t p = Pick(rng, s.size());
        s[p] = static_cast<char>(s[p] ^ (1 << Pick(rng, 8)));
        m.description += " " + at(p);
      }
      break;
    }
    case 2: {  // overwrite 1-8 bytes with random values
      const size_t p = Pick(rng, s.size());
      const size_t k = 1 + Pick(rng, 8);
      for (size_t i = p; i < std::min(s.size(), p + k); ++i) s[i] = static_cast<char>(Pick(rng, 256));
      m.description = "overwrote " + at(k) + " bytes at " + at(p);
      break;
    }
    case 3: {  // insert 1-16 random bytes
      const size_t p = Pick(rng, s.size() + 1);
      const size_t k = 1 + Pick(rng, 16);
      std::string ins;
      for (size_t i = 0; i < k; ++i) ins.push_back(static_cast<char>(Pick(rng, 256)));
      s.insert(p, ins);
      m.description = "inserted " + at(k) + " bytes at " + at(p);
      break;
    }
    case 4: {  // delete a range
      const size_t p = Pick(rng, s.size());
      const size_t k = 1 + Pick(rng, 64);
      s.erase(p, k);
      m.description = "deleted up to " + at(k) + " bytes at " + at(p);
      break;
    }
    case 5: {  // an aligned 4-byte word set to a special float (binary) or digit run (text)
      const size_t p = Pick(rng, s.size() / 4) * 4;
      const std::array<float, 6> special = {std::numeric_limits<float>::quiet_NaN(),
                                            std::numeric_limits<float>::infinity(), 1e30f,
                                            -1e30f, -0.0f, 3e-45f};
      const float f = special[Pick(rng, special.size())];
      if (p + 4 <= s.size()) std::memcpy(&s[p], &f, 4);
      m.description = "word at " + at(p) + " set to float " + std::to_string(f);
      break;
    }
    case 6: {  // duplicate a chunk
      const size_t p = Pick(rng, s.size());
      const size_t k = 1 + Pick(rng, 48);
      s.insert(p, s.substr(p, k));
      m.description = "duplicated up to " + at(k) + " bytes at " + at(p);
      break;
    }
    case 7: {  // edit one token
      const auto t = Tokens(s);
      if (t.empty()) break;
      const auto [b, e] = t[Pick(rng, t.size())];
      const std::string token = kTokens[Pick(rng, kTokens.size())];
      m.description = "token '" + s.substr(b, e - b) + "' at " + at(b) + " -> '" + token + "'";
      s.replace(b, e - b, token);
      break;
    }
    case 8: {  // duplicate, drop or swap lines
      const auto l = Lines(s);
      if (l.empty()) break;
      const auto [b, e] = l[Pick(rng, l.size())];
      const std::string line = s.substr(b, e - b);
      switch (Pick(rng, 3)) {
        case 0:
          s.insert(e, line);
          m.description = "duplicated line at " + at(b);
          break;
        case 1:
          s.erase(b, e - b);
          m.description = "dropped line at " + at(b);
          break;
        default: {
          const auto [b2, e2] = l[Pick(rng, l.size())];
          if (b2 <= b) break;
          const std::string line2 = s.substr(b2, e2 - b2);
          s.replace(b2, e2 - b2, line);
          s.replace(b, e - b, line2);
          m.description = "swapped lines at " + at(b) + " and " + at(b2);
        }
      }
      break;
    }
  }
  if (m.description.empty()) m.description = "no change";
  return m;
}

}  // namespace whiteout::mutation
