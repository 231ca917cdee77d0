#pragma once
// Deterministic, platform-independent hashing and UUIDs. Seeded files (simulated logs,
// datasets, models) take name-based UUIDs so that the same inputs give the same bytes.
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <string_view>

namespace soty {

// 64-bit FNV-1a over bytes; chainable through `seed`.
inline std::uint64_t Fnv1a64(std::span<const unsigned char> bytes,
                             std::uint64_t seed = 0xcbf29ce484222325ULL) {
  std::uint64_t h = seed;
  for (unsigned char b : bytes) {
    h ^= b;
    h *= 0x100000001b3ULL;
  }
  return h;
}
inline std::uint64_t Fnv1a64(std::string_view s, std::uint64_t seed = 0xcbf29ce484222325ULL) {
  return Fnv1a64(std::span(reinterpret_cast<const unsigned char*>(s.data()), s.size()), seed);
}

// splitmix64 finaliser: a good 64-bit mixer.
inline std::uint64_t Mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Formats 128 bits as an RFC 9562 version-8 UUID string (8-4-4-4-12 lower-case hex).
inline std::string FormatUuid(std::uint64_t hi, std::uint64_t lo) {
  hi = (hi & ~0xF000ULL) | 0x8000ULL;                          // version 8
  lo = (lo & 0x3FFFFFFFFFFFFFFFULL) | 0x8000000000000000ULL;  // variant 10
  static const char* kHex = "0123456789abcdef";
  std::string s;
  s.reserve(36);
  auto put = [&](std::uint64_t v, int nibbles) {
    for (int i = nibbles - 1; i >= 0; --i) s.push_back(kHex[(v >> (4 * i)) & 0xF]);
  };
  put(hi >> 32, 8);
  s.push_back('-');
  put((hi >> 16) & 0xFFFF, 4);
  s.push_back('-');
  put(hi & 0xFFFF, 4);
  s.push_back('-');
  put(lo >> 48, 4);
  s.push_back('-');
  put(lo & 0xFFFFFFFFFFFFULL, 12);
  return s;
}

// A UUID derived from a name (e.g. "sim/seed=7/game=3/..."): same name, same UUID.
inline std::string NameUuid(std::string_view name) {
  std::uint64_t a = Fnv1a64(name);
  std::uint64_t b = Fnv1a64(name, Mix64(a));
  return FormatUuid(Mix64(a), Mix64(b ^ 0x5bd1e995ULL));
}

// A random UUID for files that are not seeded (labels, hand-made edits).
inline std::string RandomUuid() {
  std::random_device rd;
  auto r64 = [&] { return (static_cast<std::uint64_t>(rd()) << 32) ^ rd(); };
  return FormatUuid(r64(), r64());
}

}  // namespace soty
