#pragma once
// Counter-based random numbers: a draw is a pure function of its keys (no generator state), so the k-th draw of a
// stream is the same whatever was drawn before, in whichever process, in whichever order. Used for the random
// uncertainty term, sweep samples and network links. splitmix64 is Steele, Lea & Flood (2014), the seeding
// generator of java.util.SplittableRandom; chaining it over the keys mixes every key into all 64 bits.
#include <cstdint>
#include <initializer_list>
#include <string_view>

namespace dobcsim::util {

constexpr std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// 64 random bits of (seed, keys...): splitmix64(… splitmix64(splitmix64(seed) ^ k₁) … ^ kₙ).
constexpr std::uint64_t draw_bits(std::uint64_t seed, std::initializer_list<std::uint64_t> keys) {
  std::uint64_t z = splitmix64(seed);
  for (const auto k : keys) z = splitmix64(z ^ k);
  return z;
}

/// The top 53 bits as a double in (0, 1): never 0 (for logarithms) nor 1.
constexpr double open_unit(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53; }

/// FNV-1a of a text: a stable key for a name (a sweep key path, a link), the same on every machine.
constexpr std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char ch : text) h = (h ^ static_cast<unsigned char>(ch)) * 0x100000001b3ULL;
  return h;
}

}  // namespace dobcsim::util
