#pragma once
// FNV-1a 64: a tiny stable hash for the domain library (app/store/stable_hash.h is
// faster but lives in the app). The same value on every machine and compiler.
// Incremental: hashing "ab" then "c" from the first result equals hashing "abc",
// which is what lets a prompt's hash continue from its cached context prefix.
#include <cstdint>
#include <string_view>

namespace gpm {

inline constexpr std::uint64_t kFnv1aOffset = 0xCBF29CE484222325ull;

inline std::uint64_t Fnv1a64(std::string_view bytes, std::uint64_t hash = kFnv1aOffset) {
    for (const unsigned char c : bytes) {
        hash ^= c;
        hash *= 0x100000001B3ull;
    }
    return hash;
}

}  // namespace gpm
