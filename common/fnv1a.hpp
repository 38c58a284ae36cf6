// The project's one byte hash: 64-bit FNV-1a with the standard offset basis and prime
// (0xcbf29ce484222325, 0x100000001b3). Snapshot and model-file checksums, the scene
// fingerprint, the engine's state hash, the goal seeds' task codes and the planner's seed
// names all use it. Header-only, the standard library only (engine, models, planners and
// plugins all include it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace decant {

inline constexpr std::uint64_t kFnv1a64OffsetBasis = 0xcbf29ce484222325ull;  // 14695981039346656037
inline constexpr std::uint64_t kFnv1a64Prime = 0x100000001b3ull;             // 1099511628211

// A running hash: add bytes in order, read value() at any time.
class Fnv1a64 {
 public:
  constexpr Fnv1a64& add(std::string_view bytes) {
    for (const char c : bytes) add_byte(static_cast<unsigned char>(c));
    return *this;
  }
  Fnv1a64& add(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) add_byte(p[i]);
    return *this;
  }
  constexpr void add_byte(unsigned char c) { hash_ = (hash_ ^ c) * kFnv1a64Prime; }
  constexpr std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = kFnv1a64OffsetBasis;
};

constexpr std::uint64_t fnv1a64(std::string_view bytes) { return Fnv1a64().add(bytes).value(); }

// The published FNV-1a 64 test vectors.
static_assert(fnv1a64("") == 0xcbf29ce484222325ull);
static_assert(fnv1a64("a") == 0xaf63dc4c8601ec8cull);
static_assert(fnv1a64("foobar") == 0x85944171f73967e8ull);

}  // namespace decant
