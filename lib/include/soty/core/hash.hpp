#pragma once
// Deterministic, platform-independent hashing and UUIDs. Seeded files (simulated logs,
// datasets, models) take name-based UUIDs so that the same inputs give the same bytes.
#include <bit>
#include <cstdint>
#include <type_traits>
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

/// The project's one hasher: incremental 64-bit FNV-1a over typed values, each written
/// little-endian at its own width (doubles through their IEEE-754 bits, strings with their
/// length first), so the same values give the same hash on every platform. Content UUIDs of
/// files, the golden content hashes of games and the configuration UUIDs of logs use it.
class Hasher {
 public:
  Hasher& Bytes(std::span<const unsigned char> bytes) {
    h_ = Fnv1a64(bytes, h_);
    return *this;
  }
  Hasher& U64(std::uint64_t v) { return Fixed(v, 8); }
  Hasher& I64(std::int64_t v) { return U64(static_cast<std::uint64_t>(v)); }
  Hasher& F64(double v) { return U64(std::bit_cast<std::uint64_t>(v)); }
  Hasher& Bool(bool v) { return Fixed(v ? 1u : 0u, 1); }
  /// The length (8 bytes) then the bytes.
  Hasher& Str(std::string_view s) {
    U64(s.size());
    return Bytes(std::span(reinterpret_cast<const unsigned char*>(s.data()), s.size()));
  }
  /// Each value at its own width (1, 2, 4 or 8 bytes; floating point through its bits).
  template <class T>
  Hasher& Values(std::span<const T> values) {
    static_assert(std::is_arithmetic_v<T> || std::is_enum_v<T>);
    for (const T& v : values) Value(v);
    return *this;
  }
  template <class T>
  Hasher& Value(const T& v) {
    if constexpr (std::is_enum_v<T>) {
      return Value(static_cast<std::underlying_type_t<T>>(v));
    } else if constexpr (std::is_same_v<T, double>) {
      return F64(v);
    } else if constexpr (std::is_same_v<T, float>) {
      return Fixed(std::bit_cast<std::uint32_t>(v), 4);
    } else if constexpr (std::is_same_v<T, bool>) {
      return Bool(v);
    } else {
      static_assert(std::is_integral_v<T>);
      return Fixed(static_cast<std::uint64_t>(static_cast<std::make_unsigned_t<T>>(v)),
                   sizeof(T));
    }
  }
  std::uint64_t value() const { return h_; }

 private:
  Hasher& Fixed(std::uint64_t v, std::size_t width) {
    unsigned char b[8];
    for (std::size_t i = 0; i < width; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
    return Bytes(std::span<const unsigned char>(b, width));
  }
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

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
